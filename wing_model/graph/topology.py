# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The node graph, declared once.

Which nodes, their parameter files, remaps, start order, readiness and which options include them
(no ROS import).

:data:`GRAPH` is the one node list. ``wing-model launch`` (:func:`launch_specs`), ``wing-model
mission`` (:mod:`wing_model.graph.mission_run`, through :func:`process_specs`), the ROS 2 launch
file (launch_scripts/wing_model.launch.py) and the benchmarks build their processes from it; the
supervisor (:mod:`wing_model.graph.supervisor`) starts whatever list it is given.

Parameter files of a node, in order (later files win, rcl's rules): the shared model configuration
(config/guillemot.yaml, config/graph.yaml), the node's own config files, the command's settings
files (``wing-model mission``'s mission settings), the user's ``--params`` files, then the
command's flag files (``--speed``: an explicit flag beats a file). A node without ``model_config``
(the recorder) reads only the user's files. ``parameters`` of a
:class:`~wing_model.graph.supervisor.ProcessSpec` go through a generated file after all of them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
import re
from types import MappingProxyType

from wing_model.graph.supervisor import ProcessSpec
from wing_model.interfaces import node_files

#: Topics an observer (recorder, Rerun bridge) must have subscribed before the first chunk, so that
#: a bag or a view holds the whole run.
OBSERVED_TOPICS = (
    '/setpoints',
    '/estimated_torques',
    '/joint_power',
    '/odom',
    '/battery',
    '/mission_state',
)
#: Options a node can depend on (:attr:`NodeSpec.when`), the fields of :class:`Options`.
OPTIONS = ('mission', 'mock_hardware', 'record', 'rerun')


@dataclass(frozen=True)
class Options:
    """
    What a run includes: the mission planner (``wing-model mission``), mock hardware.

    (``--mock-hardware``), a recorder (``--record``), a Rerun bridge (``--rerun``).
    """

    mission: bool = False
    mock_hardware: bool = False
    record: bool = False
    rerun: bool = False


@dataclass(frozen=True)
class Readiness:
    """
    When a started node counts as ready for the run.

    It has subscribed to every topic of ``subscribed`` (with ``selection``: only to those its own
    topic selection records, the recorder's ``topics`` / ``regex`` / ``exclude`` parameters) and
    offers every service of ``services`` (relative to the node).
    """

    subscribed: tuple[str, ...] = ()
    services: tuple[str, ...] = ()
    selection: bool = False

    def topics(self, params_files: Sequence[Path | str] = (), node: str = '') -> set[str]:
        """Return the topics of ``subscribed`` that ``node`` must see, per its parameter files."""
        if not self.selection:
            return set(self.subscribed)
        return selected_topics(self.subscribed, params_files, node)


def _frozen(mapping: Mapping | None = None) -> Mapping:
    return MappingProxyType(dict(mapping or {}))


@dataclass(frozen=True)
class NodeSpec:
    """
    One node of the graph.

    name: node name (and output prefix). module: ``wing_model.nodes.<module>``, also the
    console-script executable. config: the node's own files in config/, after the shared ones.
    model_config: reads the shared model configuration, the command's settings and flag files
    (False: only the user's files). remaps: topic remappings. when: the :class:`Options` field that
    includes the node (None: always). with_options: parameters set when an option is on (``{option:
    {key: value}}``). ready: :class:`Readiness`. ends_run: ``wing-model launch`` (and the launch
    file) ends when this node exits 0.
    """

    name: str
    module: str
    config: tuple[str, ...] = ()
    model_config: bool = True
    remaps: Mapping[str, str] = field(default_factory=_frozen)
    when: str | None = None
    with_options: Mapping[str, Mapping] = field(default_factory=_frozen)
    ready: Readiness = Readiness()
    ends_run: bool = False

    def included(self, options: Options) -> bool:
        return self.when is None or bool(getattr(options, self.when))


@dataclass(frozen=True)
class GraphSpec:
    """
    The graph: ``shared`` config files every model node reads first.

    ``nodes`` in start order.
    """

    shared: tuple[str, ...]
    nodes: tuple[NodeSpec, ...]

    def __post_init__(self):
        names = [n.name for n in self.nodes]
        if len(set(names)) != len(names):
            raise ValueError(f'node names must be unique, got {names}')
        bad = [n.name for n in self.nodes if n.when is not None and n.when not in OPTIONS]
        if bad or sum(n.ends_run for n in self.nodes) != 1:
            raise ValueError(f'unknown option on {bad} or not exactly one ends_run node')

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(n.name for n in self.nodes)

    def node(self, name: str) -> NodeSpec:
        for n in self.nodes:
            if n.name == name:
                return n
        raise KeyError(f'no node {name!r} in the graph ({", ".join(self.names)})')

    def select(self, options: Options) -> list[NodeSpec]:
        """Return the nodes a run with ``options`` starts, in start order."""
        return [n for n in self.nodes if n.included(options)]

    @property
    def ends_run(self) -> str:
        return next(n.name for n in self.nodes if n.ends_run)

    def option_parameters(self, options: Options) -> dict[str, dict]:
        """
        ``{node: {key: value}}`` that the options on set (``with_options``).

        For the included nodes.
        """
        out: dict[str, dict] = {}
        for n in self.select(options):
            for option, values in n.with_options.items():
                if getattr(options, option):
                    out.setdefault(n.name, {}).update(values)
        return out


GENERATOR = 'kinematics_generator'
PLANNER = 'mission_planner'
_OBSERVER = Readiness(subscribed=OBSERVED_TOPICS)

#: The graph. Start order: the observers first (subscribed before the first chunk), the mock
#: actuator (following ``estimated_torques``: setpoints with feed-forward effort), the chain from
#: its end (power monitor, force estimator) to the generator, the planner last.
GRAPH = GraphSpec(
    shared=node_files.SHARED,
    nodes=(
        NodeSpec(
            'recorder',
            'recorder',
            model_config=node_files.reads_model_config('recorder'),
            when='record',
            ready=Readiness(subscribed=OBSERVED_TOPICS, selection=True),
        ),
        NodeSpec('rerun_bridge', 'rerun_bridge', when='rerun', ready=_OBSERVER),
        NodeSpec(
            'mock_actuator',
            'mock_actuator',
            node_files.OWN['mock_actuator'],
            when='mock_hardware',
            remaps=_frozen({'setpoints': 'estimated_torques'}),
        ),
        # with mock hardware the power comes from the mock's measured joint_states
        NodeSpec(
            'power_monitor',
            'power_monitor',
            with_options=_frozen({'mock_hardware': _frozen({'power_source': 'measured'})}),
        ),
        NodeSpec('force_estimator', 'force_estimator'),
        NodeSpec(
            GENERATOR, GENERATOR, ready=Readiness(services=('set_parameters',)), ends_run=True
        ),
        NodeSpec(
            PLANNER,
            PLANNER,
            node_files.OWN[PLANNER],
            when='mission',
            ready=Readiness(services=('start', 'abort')),
        ),
    ),
)


def shared_files(graph: GraphSpec = GRAPH) -> list[Path]:
    from wing_model.paths import config_file

    return [config_file(name) for name in graph.shared]


def params_files(
    node: NodeSpec,
    *,
    settings: Sequence[Path | str] = (),
    user: Sequence[Path | str] = (),
    flags: Sequence[Path | str] = (),
    shared: Sequence[Path | str] | None = None,
    graph: GraphSpec = GRAPH,
) -> list[Path | str]:
    """
    Return the parameter files of ``node`` in order (module docstring).

    ``shared`` replaces the shared files.
    """
    from wing_model.paths import config_file

    if not node.model_config:
        return list(user)
    first = shared_files(graph) if shared is None else list(shared)
    return [*first, *(config_file(name) for name in node.config), *settings, *user, *flags]


def process_specs(
    options: Options,
    *,
    settings: Sequence[Path | str] = (),
    user: Sequence[Path | str] = (),
    flags: Sequence[Path | str] = (),
    parameters: Mapping[str, Mapping] | None = None,
    shared: Sequence[Path | str] | None = None,
    graph: GraphSpec = GRAPH,
) -> list[ProcessSpec]:
    """
    Return the processes of a run with ``options``, in start order; ``parameters``.

    ``{node: {key: value}}`` applied after every file.
    """
    parameters = parameters or {}
    return [
        ProcessSpec(
            n.name,
            n.module,
            params_files(n, settings=settings, user=user, flags=flags, shared=shared, graph=graph),
            dict(parameters.get(n.name, {})),
            dict(n.remaps),
        )
        for n in graph.select(options)
    ]


def launch_specs(
    user: Sequence[Path | str] = (),
    generator: Mapping | None = None,
    mock_hardware: bool = False,
    shared: Sequence[Path | str] | None = None,
) -> list[ProcessSpec]:
    """
    ``wing-model launch``: the chain (+ mock_actuator with ``mock_hardware``).

    ``generator``: flag values of the generator (``--duration``, ``--speed``); flags beat files, so
    they and the options' parameters (``power_source: measured``) go last.
    """
    options = Options(mock_hardware=mock_hardware)
    parameters = GRAPH.option_parameters(options)
    if generator:
        parameters.setdefault(GENERATOR, {}).update(generator)
    return process_specs(options, user=user, parameters=parameters, shared=shared)


def selected_topics(
    topics: Sequence[str], params_files: Sequence[Path | str], node: str = ''
) -> set[str]:
    """
    Those of ``topics`` the recorder.

    (``/<node>``, default ``/recorder``) records under the selection its parameter files give it
    (matched and merged as rcl does).
    """
    from wing_model.bag.selection import topic_selected
    from wing_model.interfaces.parameter_files import parameters_for

    values = parameters_for(list(params_files), '/' + (node or 'recorder'))
    try:
        regex, exclude = (
            re.compile(values[k]) if values.get(k) else None for k in ('regex', 'exclude')
        )
    except re.error:
        return set()  # the recorder itself refuses the pattern with a one-line error
    chosen = {str(t) for t in values.get('topics') or [] if t}
    return {t for t in topics if topic_selected(t, chosen, regex, exclude)}


def recorded_topics(files: Sequence[Path | str]) -> set[str]:
    """Return the :data:`OBSERVED_TOPICS` the recorder records with these parameter files."""
    return GRAPH.node('recorder').ready.topics(files, 'recorder')


def readiness(
    specs: Sequence[ProcessSpec], graph: GraphSpec = GRAPH
) -> tuple[dict[str, set[str]], list[str]]:
    """
    For the started ``specs``.

    ``{node: topics it must have subscribed}`` (only nodes with any) and the services
    (``<node>/<service>``) that must be up.
    """
    subscribers: dict[str, set[str]] = {}
    services: list[str] = []
    for spec in specs:
        ready = graph.node(spec.name).ready
        if ready.subscribed:
            subscribers[spec.name] = ready.topics(spec.params_files, spec.name)
        services += [f'{spec.name}/{s}' for s in ready.services]
    return subscribers, services
