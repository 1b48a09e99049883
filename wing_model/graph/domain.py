# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Which ROS domain a run uses, and whether another wing_model graph already lives there.

(no ROS import at module level).

A Fast DDS participant on domain ``d`` binds UDP ports in ``7400 + 250 d + [0, 250)`` (the RTPS
port mapping of the ROS 2 "About domain ID" page: offsets 0 and 1 multicast, 10 + 2 i and 11 + 2 i
unicast for participant ``i``), so ``/proc/net/udp`` and ``/proc/net/udp6`` tell without DDS which
domains this host uses. Offsets 2 to 9 are never used by DDS; wing_model takes two of them as
claims:

* :data:`RUN_CLAIM` (``7402 + 250 d`` on 127.0.0.1): held by a ``wing-model launch`` / ``mission``
  run for its whole life (:func:`run_domain`). ``bind`` is atomic, so two runs started at the same
  instant never pick the same domain, and a second run on that domain knows at once that another
  run holds it;
* :data:`RESERVE_CLAIM` (``7403 + 250 d``): a test harness's reservation (test/conftest.py), which
  makes the domain look used to every probe without marking it as a run's.

:func:`run_domain` is what the commands call: with ``ROS_DOMAIN_ID`` unset it picks the lowest
domain of :data:`DEFAULT_RANGE` (or ``WING_MODEL_DOMAIN_RANGE``) on which no socket is bound and
claims it; with it set it refuses (one line, :class:`~wing_model.errors.UserError`) when another
run holds the claim or, if DDS ports of the domain are bound, a short rclpy look-up in a private
context finds nodes of the graph (:data:`GRAPH_NODES`) there; ``share=True`` (``--share-domain``)
skips the look-up and the refusal.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
import os
from pathlib import Path
import socket
import time

from wing_model.errors import UserError

PORT_BASE, DOMAIN_GAIN, DOMAIN_PORTS = 7400, 250, 250
#: Offsets of a domain's port block that DDS never binds (between multicast 0/1 and unicast 10+).
CLAIM_OFFSETS = range(2, 10)
RUN_CLAIM, RESERVE_CLAIM = 2, 3
#: Fast DDS's largest domain id (the port block must stay below 65536 for the participants' ports).
MAX_DOMAIN = 232
#: The ROS 2 docs' safe ids on Linux (above 101 the blocks meet the kernel's ephemeral ports).
DEFAULT_RANGE = (0, 101)
RANGE_VARIABLE = 'WING_MODEL_DOMAIN_RANGE'
#: Nodes that make a graph on a domain a wing_model graph (the observers, recorder and
#: rerun_bridge, may
#: share a domain with a run: that is what they are for).
GRAPH_NODES = (
    'kinematics_generator',
    'force_estimator',
    'power_monitor',
    'mock_actuator',
    'mission_planner',
)
#: Seconds the look-up waits for a node of the graph on a domain whose DDS ports are bound (it ends
#: sooner
#: once it has seen as many nodes as the domain has other participants: one node per process is the
#: rule).
LOOKUP_TIMEOUT = 5.0
PROC_NET = (Path('/proc/net/udp'), Path('/proc/net/udp6'))


def port_of(domain: int, offset: int) -> int:
    return PORT_BASE + DOMAIN_GAIN * domain + offset


def bound_udp_ports(files: Iterable[Path] = PROC_NET) -> dict[int, int]:
    """
    ``{local port: socket inode}`` of every UDP socket of this network namespace.

    (every user's).
    """
    ports: dict[int, int] = {}
    for path in files:
        try:
            lines = path.read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            if len(fields) < 10:
                continue
            try:
                ports[int(fields[1].rsplit(':', 1)[1], 16)] = int(fields[9])
            except (IndexError, ValueError):
                continue
    return ports


def used_offsets(domain: int, ports: Iterable[int] | None = None) -> set[int]:
    """Offsets (0..249) of ``domain``'s port block that are bound."""
    first = port_of(domain, 0)
    ports = bound_udp_ports() if ports is None else ports
    return {p - first for p in ports if first <= p < first + DOMAIN_PORTS}


def participants(domain: int, ports: Iterable[int] | None = None) -> int:
    """
    How many DDS participants have bound unicast ports of ``domain``.

    (offsets 10 + 2 i and 11 + 2 i).
    """
    return len({(offset - 10) // 2 for offset in used_offsets(domain, ports) if offset >= 10})


def dds_in_use(domain: int, ports: Iterable[int] | None = None) -> bool:
    """Tell whether a DDS participant has bound ports of ``domain`` (the claims do not count)."""
    return bool(used_offsets(domain, ports) - set(CLAIM_OFFSETS))


class Claim:
    """
    A UDP socket bound to ``127.0.0.1:7400 + 250 domain + offset``.

    The claim lasts while it is open (the kernel releases it however the process ends). Not
    inherited by child processes.
    """

    def __init__(self, domain: int, offset: int, sock: socket.socket):
        self.domain, self.offset, self._sock = domain, offset, sock

    def close(self) -> None:
        self._sock.close()

    def __enter__(self) -> Claim:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()


def claim(domain: int, offset: int = RUN_CLAIM) -> Claim | None:
    """
    Bind the claim port of ``domain`` (no SO_REUSEADDR: bind is the atomic test).

    None if taken.
    """
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.bind(('127.0.0.1', port_of(domain, offset)))
    except OSError:
        sock.close()
        return None
    return Claim(domain, offset, sock)


def domain_range(env: dict | None = None) -> tuple[int, int]:
    """
    ``WING_MODEL_DOMAIN_RANGE`` ("LO-HI", within 0-232) or :data:`DEFAULT_RANGE`.

    UserError if malformed.
    """
    text = (os.environ if env is None else env).get(RANGE_VARIABLE, '').strip()
    if not text:
        return DEFAULT_RANGE
    try:
        lo, hi = (int(x) for x in text.split('-'))
    except ValueError:
        lo, hi = -1, -1
    if not 0 <= lo <= hi <= MAX_DOMAIN:
        raise UserError(
            f'{RANGE_VARIABLE}={text!r} is invalid: use LO-HI with 0 <= LO <= HI <= {MAX_DOMAIN} '
            f'(e.g. 1-101)'
        )
    return lo, hi


def free_domain(
    lo: int, hi: int, offset: int = RUN_CLAIM, first: int | None = None
) -> Claim | None:
    """
    Claim (``offset``) a domain of [lo, hi] on which no socket is bound.

    Scanning up from ``first`` (default ``lo``) and wrapping; None if every one is used.
    """
    count = hi - lo + 1
    start = lo if first is None else lo + (first - lo) % count
    ports = bound_udp_ports()
    for i in range(count):
        domain = lo + (start - lo + i) % count
        if used_offsets(domain, ports):
            continue
        taken = claim(domain, offset)
        if taken is not None:
            return taken
    return None


def parse_domain_id(text: str) -> int:
    """``ROS_DOMAIN_ID``'s value as a domain id (0..232), or a one-line UserError."""
    try:
        value = int(text.strip())
    except ValueError:
        value = -1
    if not 0 <= value <= MAX_DOMAIN:
        raise UserError(
            f'ROS_DOMAIN_ID={text!r} is invalid: use an integer 0-{MAX_DOMAIN} (0-101 avoid the '
            f"kernel's ephemeral ports), or unset it to run on a free domain"
        )
    return value


def socket_owner(inode: int) -> str | None:
    """
    ``"<command line> (pid N)"`` of a visible process holding the socket ``inode``.

    Else None.
    """
    target = f'socket:[{inode}]'
    for proc in Path('/proc').iterdir():
        if not proc.name.isdigit():
            continue
        try:
            for fd in (proc / 'fd').iterdir():
                if os.readlink(fd) == target:
                    argv = (proc / 'cmdline').read_bytes().split(b'\0')
                    words = [a.decode(errors='replace') for a in argv if a]
                    return f'{_short_command(words)} (pid {proc.name})'
        except OSError:
            continue
    return None


def _short_command(words: list[str]) -> str:
    """Shorten ``python .../wing-model mission guillemot --speed max`` to its subcommand."""
    for i, word in enumerate(words):
        if word.endswith(('wing-model', 'wing_model.cli.main')):
            rest = [w for w in words[i + 1:] if not w.startswith('-')][:2]
            return ' '.join(['wing-model', *rest])
    return ' '.join(words[:3])


def live_graph_nodes(
    domain: int, timeout: float = LOOKUP_TIMEOUT, names: Iterable[str] = GRAPH_NODES
) -> list[str]:
    """
    Fully qualified names of the graph's nodes (:data:`GRAPH_NODES`) live on ``domain``.

    An rclpy node in a private context (no signal handlers) watches the ROS graph until it finds
    one, until it has seen as many other nodes as the domain had participants, or for ``timeout``
    s.
    """
    from wing_model.ros_env import ensure_ros_environment

    ensure_ros_environment()
    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    wanted = set(names)
    others = participants(domain)
    context = Context()
    rclpy.init(
        args=[], context=context, domain_id=domain, signal_handler_options=SignalHandlerOptions.NO
    )
    try:
        node = rclpy.create_node(
            'wing_model_domain_probe',
            context=context,
            start_parameter_services=False,
            enable_rosout=False,
        )
        deadline = time.monotonic() + timeout
        while True:
            seen = [
                (name, ns)
                for name, ns in node.get_node_names_and_namespaces()
                if (name, ns) != ('wing_model_domain_probe', '/')
            ]
            found = sorted(f'{ns.rstrip("/")}/{name}' for name, ns in seen if name in wanted)
            if found or len(set(seen)) >= max(others, 1) or time.monotonic() > deadline:
                break
            time.sleep(0.02)  # polling the graph cache DDS discovery fills
        node.destroy_node()
    finally:
        context.shutdown()
    return found


@dataclass
class DomainChoice:
    """
    The domain of a run. picked: chosen here (``ROS_DOMAIN_ID`` was unset). claim.

    The run's claim (None when sharing a domain another run holds). shared: what else lives there
    (``--share-domain``).
    """

    domain: int
    picked: bool
    claim: Claim | None
    shared: str = ''

    def describe(self) -> str:
        if self.picked:
            return (
                f'ROS_DOMAIN_ID unset: running on free domain {self.domain} '
                f'(set ROS_DOMAIN_ID={self.domain} '
                f'to reach this run from another shell)'
            )
        if self.shared:
            return f'ROS domain {self.domain}, shared on purpose (--share-domain): {self.shared}'
        return f'ROS domain {self.domain}'

    def close(self) -> None:
        if self.claim is not None:
            self.claim.close()

    def __enter__(self) -> DomainChoice:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()


def run_domain(
    env: dict, share: bool = False, lookup_timeout: float = LOOKUP_TIMEOUT
) -> DomainChoice:
    """
    Return the domain of a ``wing-model launch`` / ``mission`` run, claimed for the run.

    Sets ``env["ROS_DOMAIN_ID"]`` when it picked one. UserError (one line) when ``ROS_DOMAIN_ID``
    is invalid, no domain of the range is free, or (unless ``share``) another wing_model run or
    graph lives on the domain.
    """
    text = env.get('ROS_DOMAIN_ID', '').strip()
    if not text:
        lo, hi = domain_range(env)
        taken = free_domain(lo, hi)
        if taken is None:
            raise UserError(
                f'ROS_DOMAIN_ID unset and every domain {lo}-{hi} is in use on this host; set '
                f'ROS_DOMAIN_ID (or {RANGE_VARIABLE}=LO-HI) to choose one'
            )
        env['ROS_DOMAIN_ID'] = str(taken.domain)
        return DomainChoice(taken.domain, True, taken)
    domain = parse_domain_id(text)
    held = claim(domain)
    other = ''
    if held is None:
        inode = bound_udp_ports().get(port_of(domain, RUN_CLAIM))
        owner = socket_owner(inode) if inode is not None else None
        other = f'another run, {owner}, holds it' if owner else 'another wing-model run holds it'
    elif share:  # no look-up: sharing whatever is there is the point
        count = participants(domain)
        other = f'{count} DDS participant(s) live on it' if count else ''
    elif dds_in_use(domain):
        nodes = live_graph_nodes(domain, lookup_timeout)
        if nodes:
            other = 'a wing_model graph is live on it (' + ', '.join(nodes) + ')'
    if other and not share:
        if held is not None:
            held.close()
        raise UserError(
            f'ROS_DOMAIN_ID={domain} is taken: {other}; unset '
            'ROS_DOMAIN_ID to run on a free domain, '
            f'choose another, or pass --share-domain to share it on purpose'
        )
    return DomainChoice(domain, False, held, other)
