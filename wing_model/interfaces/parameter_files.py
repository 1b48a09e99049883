# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

r"""
ROS 2 parameter files (YAML) read the way rcl reads them: which entries apply to a node, in order.

A parameter file maps node keys to ``{ros__parameters: {...}}``. Nested parameter maps become
dotted names (``vehicle: {mass: 1}`` is ``vehicle.mass``); nested node-key maps become namespaces
(``ns: {gen: {ros__parameters: ...}}`` is the key ``ns/gen``), as rcl_yaml_param_parser
(``parse.c``: ``parse_key``, ``add_name_to_ns``) builds them.

Matching a node's fully qualified name ``/ns/name`` (rclpy ``src/rclpy/node.cpp``
``_populate_node_parameters_from_rcl_params``, rclcpp ``parameter_map.cpp``
``is_node_name_matched``):

* a key without a leading ``/`` is made absolute (``gen`` is ``/gen``: the root namespace only);
* every ``/*`` in the key becomes the regular expression ``(/\w+)``, so a ``*`` segment is exactly
  one name and ``/**`` any number of them (zero included), and the key must match the whole name:
  ``/**`` matches every node, ``/**/gen`` any ``gen``, ``/*/gen`` a ``gen`` one namespace deep,
  ``/ns/*`` any node directly in ``/ns`` and ``/ns/**`` any node under ``/ns`` and the node ``/ns``
  itself.

Precedence (rcl ``arguments.c`` parses every ``--params-file`` into one ``rcl_params_t``;
``find_node`` in ``parse.c`` appends a key the first time it appears and reuses it afterwards;
rclpy and rclcpp then apply every matching key in that order, a later one overwriting an earlier
one's values):

* keys apply in the order they FIRST appear across the files, in file order; specificity does not
  count. With ``guillemot.yaml`` (``/**``) before ``graph.yaml`` (``/**/kinematics_generator``), a
  ``/**`` value in a later file does not beat the generator's entry, and a file listing ``/**/gen``
  before ``/**`` lets ``/**`` win for ``gen``;
* the same key in a later file overwrites that key's values (only the names it sets);
* ``gen`` and ``/gen`` are two keys (rcl stores the text as written).

These rules were checked against rclpy 9.1.2 / rcl 10.1.3 (the venv's ROS) with real nodes, test
cases in ``test/unit/test_parameter_files.py``. Not modelled: ``-p name:=value`` (rcl adds it to
the key ``/**``), value typing (PyYAML's safe loader types scalars; rcl types them itself, e.g.
``1e3`` is a string here and a double in rcl; the nodes' declarations check the types).

Errors are :class:`ParameterFileError` subclasses (one line, naming the file): catch the type,
never the text. Nothing here imports ROS.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
import functools
from pathlib import Path
import re

from wing_model.errors import ConfigError
import yaml

PARAMS_KEY = 'ros__parameters'
_NAME = r'[A-Za-z_][A-Za-z0-9_]*'
#: A node key: segments that are names or the wildcards * and **, optionally absolute (rcl
#: ``_validate_name``).
_NODE_KEY = re.compile(rf'/?(?:\*\*?|{_NAME})(?:/(?:\*\*?|{_NAME}))*')
_FQN = re.compile(rf'(?:/{_NAME})+')
NODE_KEYS_ALLOWED = (
    '/**, /**/<node>, /<namespace>/<node> or <node> (names of letters, digits and _, '
    'not starting with a digit; * and ** as whole segments)'
)


# ------------------------------------------------------------------------------------------ errors


class ParameterFileError(ConfigError):
    """A parameter file cannot be used. ``str()`` is one line ``"<file>: <what is wrong>"``."""

    def __init__(self, path, detail: str):
        super().__init__(f'{path}: {detail}')
        self.path, self.detail = path, detail


class ParameterFileMissing(ParameterFileError):
    """The file does not exist."""


class ParameterFileUnreadable(ParameterFileError):
    """The file exists but cannot be read (permissions, a directory, not UTF-8)."""


class ParameterFileSyntaxError(ParameterFileError):
    """
    The file is not valid YAML, or uses YAML that rcl refuses (aliases).

    The detail names the line.
    """


class ParameterFileStructureError(ParameterFileError):
    """Valid YAML, but not ``<node key>: {ros__parameters: {<name>: <value>}}``."""


class NoEntryForNode(ParameterFileError):
    """
    No entry of the file(s) applies to the node asked for.

    (``node`` holds its name as given; ``'/**'`` when the file's every-node entry was asked for).
    """

    def __init__(self, path, node: str, keys: Iterable[str]):
        shown = ', '.join(keys) or 'none'
        if node == '/**':
            detail = f"no '/**' entry; choose one of {shown}"
        else:
            detail = f"no entry for node {node!r} (keys: {shown}; '/**' would match every node)"
        super().__init__(path, detail)
        self.node = node


# ----------------------------------------------------------------------------------------- reading


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing aliases as rcl does ("Will not support aliasing")."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            raise yaml.composer.ComposerError(
                None,
                None,
                'aliases are not supported in ROS 2 parameter files',
                self.peek_event().start_mark,
            )
        return super().compose_node(parent, index)


@dataclass(frozen=True)
class Entry:
    """One node key of a file and its parameters (dotted names, file order)."""

    #: as rcl stores it: the node-key segments joined by '/', e.g. '/**', '/**/gen', 'ns/gen'
    key: str
    parameters: dict = field(default_factory=dict)

    def matches(self, node: str) -> bool:
        """
        Whether this entry applies to the node ``node``.

        (fully qualified, or a plain root-namespace name).
        """
        return key_matches(self.key, node)


@dataclass(frozen=True)
class ParameterFile:
    """A parsed parameter file: its entries in file order."""

    path: Path
    entries: tuple[Entry, ...]

    @property
    def keys(self) -> list[str]:
        return [e.key for e in self.entries]

    def wildcard_parameters(self) -> dict:
        """
        Return the ``/**`` entry's parameters, or the only entry's.

        NoEntryForNode when neither exists.
        """
        for entry in self.entries:
            if entry.key == '/**':
                return dict(entry.parameters)
        if len(self.entries) == 1:
            return dict(self.entries[0].parameters)
        raise NoEntryForNode(self.path, '/**', self.keys)


def read_parameter_file(path) -> ParameterFile:
    """Parse and check a ROS 2 parameter file; raises a ParameterFileError subclass (one line)."""
    path = Path(path)
    try:
        text = path.read_text(encoding='utf-8')
    except FileNotFoundError:
        raise ParameterFileMissing(path, 'file not found') from None
    except UnicodeDecodeError:
        raise ParameterFileUnreadable(path, 'cannot read (not UTF-8 text)') from None
    except OSError as exc:
        raise ParameterFileUnreadable(path, f'cannot read ({exc.strerror or exc})') from None
    loader = _Loader(text)
    try:
        try:
            root = loader.get_single_node()
        except yaml.YAMLError as exc:
            mark = getattr(exc, 'problem_mark', None)
            where = f' at line {mark.line + 1}' if mark is not None else ''
            problem = getattr(exc, 'problem', None) or 'invalid YAML'
            raise ParameterFileSyntaxError(path, f'invalid YAML{where}: {problem}') from None
        if not isinstance(root, yaml.MappingNode) or not root.value:
            got = 'an empty file' if root is None else _kind(root)
            raise ParameterFileStructureError(
                path, f"expected a mapping of node names to '{PARAMS_KEY}', got {got}"
            )
        entries: dict[str, dict] = {}
        _node_level(path, root, '', entries, loader)
    finally:
        loader.dispose()
    return ParameterFile(path, tuple(Entry(key, params) for key, params in entries.items()))


def _kind(node) -> str:
    if isinstance(node, yaml.MappingNode):
        return 'a mapping'
    if isinstance(node, yaml.SequenceNode):
        return 'a list'
    return 'null' if node.tag.endswith(':null') else f'{node.value!r}'


def _line(node) -> str:
    return f' (line {node.start_mark.line + 1})'


def _node_level(path: Path, mapping: yaml.MappingNode, prefix: str, entries: dict, loader) -> int:
    """Walk node-key maps down to ``ros__parameters``; returns how many entries the map held."""
    found = 0
    for key_node, value in mapping.value:
        key = _scalar_key(path, key_node, prefix)
        if key == PARAMS_KEY:
            if not prefix:
                raise ParameterFileStructureError(
                    path, f"'{PARAMS_KEY}' needs a node key above it{_line(key_node)}"
                )
            if not isinstance(value, yaml.MappingNode):
                raise ParameterFileStructureError(
                    path,
                    f"entry {prefix!r}: '{PARAMS_KEY}' must be a mapping of "
                    'parameter names to values, '
                    f'got {_kind(value)}{_line(value)}',
                )
            if not _NODE_KEY.fullmatch(prefix):
                raise ParameterFileStructureError(
                    path,
                    f'entry {prefix!r} is not a node key{_line(key_node)}: '
                    f'use {NODE_KEYS_ALLOWED}',
                )
            params = entries.setdefault(prefix, {})
            _params_level(path, prefix, value, '', params, loader)
            found += 1
            continue
        name = f'{prefix}/{key}' if prefix else key
        held = (
            _node_level(path, value, name, entries, loader)
            if isinstance(value, yaml.MappingNode)
            else -1
        )
        # a value above ros__parameters, or a key leading nowhere
        if held < 0 or (held == 0 and not prefix):
            raise ParameterFileStructureError(
                path,
                f"entry {name!r} must be a mapping with a '{PARAMS_KEY}' mapping{_line(key_node)}",
            )
        found += held
    return found


def _scalar_key(path: Path, key_node, entry: str) -> str:
    if not isinstance(key_node, yaml.ScalarNode) or not key_node.value:
        where = f'entry {entry!r}: ' if entry else ''
        raise ParameterFileStructureError(
            path, f'{where}keys must be non-empty names{_line(key_node)}'
        )
    return key_node.value  # the text as written, as rcl reads it (PyYAML would make `on:` a bool)


def _params_level(
    path: Path, entry: str, mapping: yaml.MappingNode, prefix: str, out: dict, loader
) -> None:
    for key_node, value in mapping.value:
        name = prefix + _scalar_key(path, key_node, entry)
        if isinstance(value, yaml.MappingNode):
            _params_level(path, entry, value, name + '.', out, loader)
            continue
        if isinstance(value, yaml.SequenceNode) and not all(
            isinstance(v, yaml.ScalarNode) for v in value.value
        ):
            raise ParameterFileStructureError(
                path,
                f'entry {entry!r}: parameter {name!r} must be a value or a '
                f'list of values{_line(value)}',
            )
        out[name] = loader.construct_object(value, deep=True)


# ---------------------------------------------------------------------------------------- matching


@functools.lru_cache(maxsize=256)
def _key_pattern(key: str) -> re.Pattern:
    absolute = key if key.startswith('/') else '/' + key
    return re.compile(absolute.replace('/*', r'(/\w+)'), re.ASCII)


def fully_qualified_name(name: str, namespace: str = '/') -> str:
    """
    ``/ns/name`` for a node ``name`` in ``namespace`` ('' or '/' = root).

    An absolute ``name`` is kept.
    """
    if name.startswith('/'):
        return name
    ns = '/' + namespace.strip('/') if namespace.strip('/') else ''
    return f'{ns}/{name}'


def key_matches(key: str, node: str) -> bool:
    """
    Whether the entry ``key`` applies to the node ``node``.

    (``/ns/name``; a plain name is in the root).
    """
    fqn = fully_qualified_name(node)
    if not _FQN.fullmatch(fqn):
        raise ValueError(
            f'{node!r} is not a node name: use /<namespace>/<name> (letters, digits and _)'
        )
    return _key_pattern(key).fullmatch(fqn) is not None


def parameters_for(files: Sequence, node: str, *, required: bool = False) -> dict:
    """
    Return the parameters (dotted names) ``files`` give ``node``, as rcl/rclpy resolve them.

    Parameters
    ----------
    files
        paths or :class:`ParameterFile` objects, in ``--params-file`` order (later files
        win).
    node
        fully qualified name ``/ns/name``, or a plain name (root namespace).
    required
        raise :class:`NoEntryForNode` when no entry applies (otherwise: ``{}``, as ROS
        does).

    """
    parsed = [f if isinstance(f, ParameterFile) else read_parameter_file(f) for f in files]
    merged: dict[
        str, dict
    ] = {}  # key -> parameters, keys in order of first appearance (rcl find_node)
    for pf in parsed:
        for entry in pf.entries:
            merged.setdefault(entry.key, {}).update(entry.parameters)
    values: dict = {}
    matched = False
    for key, params in merged.items():
        if key_matches(key, node):
            matched = True
            values.update(params)
    if required and not matched:
        raise NoEntryForNode(', '.join(str(pf.path) for pf in parsed), node, merged)
    return values


def params_files_in(argv: Sequence[str]) -> list[str]:
    """
    Return the ``--params-file F`` paths of a command line, in order.

    (only inside ``--ros-args ... --``).
    """
    files, ros, i = [], False, 0
    while i < len(argv):
        arg = argv[i]
        if arg == '--ros-args':
            ros = True
        elif arg == '--':
            ros = False
        elif ros and arg == '--params-file' and i + 1 < len(argv):
            files.append(argv[i + 1])
            i += 1
        i += 1
    return files


# ------------------------------------------------------------------------------------------ shapes


def flatten_parameters(params: Mapping, prefix: str = '') -> dict:
    """
    Nested parameters to ROS dotted names.

    ``{"vehicle": {"mass": 1}}`` -> ``{"vehicle.mass": 1}``.
    """
    flat: dict = {}
    for key, value in params.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            flat.update(flatten_parameters(value, name + '.'))
        else:
            flat[name] = value
    return flat


def nest_parameters(flat: Mapping) -> dict:
    """
    Dotted names back to nested maps.

    ``{"vehicle.mass": 1}`` -> ``{"vehicle": {"mass": 1}}``.
    """
    out: dict = {}
    for name, value in flat.items():
        *parents, leaf = str(name).split('.')
        node = out
        for part in parents:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]
        node[leaf] = value
    return out
