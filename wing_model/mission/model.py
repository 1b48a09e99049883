# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Mission YAML schema, loader, validation and phase expansion.

A mission file (``config/missions/<name>.yaml``) looks like::

    mission:
      name: guillemot
      description: ...
      vehicle: {mass: 0.979}          # optional overrides of vehicle/model parameters
      phases:
        - {name: cruise_out, medium: air, speed: 19.1, distance: 30000.0}
        - repeat: 6
          phases:
            - {name: dive, medium: water, speed: 1.5, duration: 62.9, depth: 40.0}
            - {name: surface_rest, medium: water, speed: 0.0, duration: 30.0,
               gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}}

Every mistake raises :class:`wing_model.errors.ConfigError` with one line naming the file, the
phase and the key. Values are SI inside (radians for angles); ``*_deg`` keys only in YAML.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
import math
from pathlib import Path
from types import MappingProxyType

from wing_model.bounded_yaml import load_bounded
from wing_model.config import CHOICES, Limit, LIMITS, require_choice
from wing_model.errors import ConfigError
from wing_model.gait import GaitTarget
from wing_model.paths import config_file

MEDIA = ('air', 'water')
GAIT_KEYS = (
    'frequency',
    'roll_amplitude_deg',
    'pitch_amplitude_deg',
    'phase_deg',
    'retraction_deg',
)
# Vehicle / model parameters a mission may override (config/guillemot.yaml groups).
VEHICLE_KEYS = ('mass', 'semi_span', 'chord', 'hull_diameter', 'wing_thickness', 'wing_density')
MODEL_KEYS = (
    'cl_max',
    'cd_max',
    'n_elements',
    'n_steps',
    'cd_profile',
    'cd_body',
    'k_induced',
    'power_mode',
    'retraction_model',
    'hydro_model',
    'profile_power',
)
PHASE_KEYS = ('name', 'medium', 'speed', 'duration', 'distance', 'gait', 'depth')
MAX_REPEAT = 10000
#: phases after every repeat block is expanded (product over nested repeats): a mission of 10⁸
#: phases would take minutes and gigabytes before anything could say it is wrong
MAX_PHASES = 100_000
# Bounds not in wing_model.config.LIMITS (those are shared with the CLI and the nodes).
_WATER_SPEED = Limit(0.0, 100.0, unit='m/s')  # a water phase may rest on the surface (speed 0)
_DURATION = Limit(0.0, 1e7, lo_open=True, unit='s')
_DISTANCE = Limit(0.0, 1e8, lo_open=True, unit='m')
_DEPTH = Limit(0.0, 11000.0, unit='m')
_GAIT_LIMITS = {k: LIMITS[k] for k in GAIT_KEYS}
_GAIT_LIMITS['frequency'] = Limit(0.0, 100.0, unit='Hz')  # 0 Hz: wings held still


#: The gait of a phase (SI: Hz, rad): the kinematics generator's own gait type, one definition for
#: both.
Gait = GaitTarget


@dataclass(frozen=True)
class Phase:
    """
    One expanded mission phase.

    Speed in m/s, duration in s, distance in m, depth in m or None.
    """

    name: str
    medium: str
    speed: float
    duration: float
    distance: float
    gait: Gait
    depth: float | None = None

    @property
    def is_swimming(self) -> bool:
        """Return a water phase with forward speed: its gait is the one the optimiser designs."""
        return self.medium == 'water' and self.speed > 0.0


@dataclass(frozen=True)
class Mission:
    """A loaded mission: ``vehicle`` holds validated overrides of vehicle/model parameters."""

    name: str
    description: str
    source: str
    phases: tuple[Phase, ...]
    vehicle: Mapping[str, float | str] = field(default_factory=lambda: MappingProxyType({}))

    @property
    def total_duration(self) -> float:
        """Sum of phase durations (s)."""
        return math.fsum(p.duration for p in self.phases)


def shipped_missions() -> list[str]:
    """Names of the missions shipped in ``config/missions/`` (sorted)."""
    return sorted(p.stem for p in config_file('missions').glob('*.yaml'))


def resolve_mission_path(name_or_path: str | Path) -> Path:
    """Return a shipped mission name (``guillemot``) or a path to a YAML file -> existing path."""
    text = str(name_or_path)
    candidate = Path(text)
    if candidate.suffix in ('.yaml', '.yml') or candidate.is_file():
        if not candidate.is_file():
            raise ConfigError(f'mission file {text!r} does not exist')
        return candidate
    shipped = config_file(f'missions/{text}.yaml')
    if shipped.is_file():
        return shipped
    names = ', '.join(shipped_missions()) or 'none'
    raise ConfigError(f'mission {text!r} is neither a shipped mission ({names}) nor a YAML file')


def load_mission(name_or_path: str | Path, *, defaults: object | None = None) -> Mission:
    """
    Load, validate and expand a mission.

    Parameters
    ----------
    name_or_path
        shipped mission name or YAML path.
    defaults
        a :class:`wing_model.config.Defaults` (its ``gait_air`` / ``gait_water`` fill
        omitted gait keys); ``None`` reads the package defaults (``config/guillemot.yaml``).

    """
    path = resolve_mission_path(name_or_path)
    data = load_bounded(path, what='mission file')
    if defaults is None:
        from wing_model.config import guillemot_defaults

        defaults = guillemot_defaults()
    return parse_mission(data, source=str(path), defaults=defaults)


def parse_mission(data: object, *, source: str, defaults: object) -> Mission:
    """Validate an already-parsed mission document (see :func:`load_mission`)."""
    if not isinstance(data, Mapping) or 'mission' not in data:
        raise ConfigError(f"{source}: top-level key 'mission' is missing")
    extra = set(data) - {'mission'}
    if extra:
        raise ConfigError(
            f"{source}: unknown top-level key {sorted(extra)[0]!r}; allowed 'mission'"
        )
    doc = data['mission']
    if not isinstance(doc, Mapping):
        raise ConfigError(f"{source}: 'mission' must be a mapping with name, description, phases")
    _check_keys(doc, ('name', 'description', 'vehicle', 'phases'), f'{source}: mission')
    for key in ('name', 'phases'):
        if key not in doc:
            raise ConfigError(f'{source}: mission: key {key!r} is missing')
    name = doc['name']
    if not isinstance(name, str) or not name:
        raise ConfigError(
            f"{source}: mission: key 'name': {name!r} has the wrong type; "
            'allowed a non-empty string'
        )
    _check_printable(name, f"{source}: mission: key 'name'")
    description = doc.get('description', '')
    if not isinstance(description, str):
        raise ConfigError(
            f"{source}: mission: key 'description': {description!r} has "
            'the wrong type; allowed a string'
        )
    _check_printable(
        description.replace('\n', ' ').replace('\t', ' '), f"{source}: mission: key 'description'"
    )
    vehicle = _parse_vehicle(doc.get('vehicle') or {}, source)
    gait_defaults = {medium: _gait_defaults(defaults, medium, source) for medium in MEDIA}
    count = _phase_count(doc['phases'], MAX_PHASES)
    if count > MAX_PHASES:
        raise ConfigError(
            f"{source}: mission: key 'phases': more than {MAX_PHASES:,} phases once the repeat "
            f'blocks are expanded (product over nested repeats); allowed at most {MAX_PHASES:,}'
        )
    phases = _expand(doc['phases'], source, gait_defaults, prefix='')
    if not phases:
        raise ConfigError(
            f"{source}: mission: key 'phases': the list is empty; allowed at least one phase"
        )
    seen: set[str] = set()
    for phase in phases:
        if phase.name in seen:
            raise ConfigError(
                f'{source}: phase name {phase.name!r} appears twice after '
                'expansion; names must be unique'
            )
        seen.add(phase.name)
    return Mission(
        name=name,
        description=description.strip(),
        source=source,
        phases=tuple(phases),
        vehicle=MappingProxyType(vehicle),
    )


def _check_printable(text: str, where: str) -> None:
    """Names reach terminals and logs: control characters (ANSI escapes, NUL, ...) are refused."""
    bad = next((ch for ch in text if not ch.isprintable()), None)
    if bad is not None:
        raise ConfigError(
            f'{where}: contains the control character {bad!r}; allowed printable text'
        )


def _phase_count(items: object, cap: int) -> int:
    """
    Phases of a ``phases`` list once expanded (malformed entries count 1).

    Stopping just past ``cap``.
    """
    if not isinstance(items, list):
        return 0
    total = 0
    for item in items:
        if isinstance(item, Mapping) and 'repeat' in item:
            count = item['repeat']
            inner = _phase_count(item.get('phases'), cap)
            valid = (
                isinstance(count, int) and not isinstance(count, bool) and 1 <= count <= MAX_REPEAT
            )
            total += inner * count if valid else inner
        else:
            total += 1
        if total > cap:
            return total
    return total


def _check_keys(mapping: Mapping, allowed: tuple[str, ...], where: str) -> None:
    for key in mapping:
        if key not in allowed:
            raise ConfigError(f'{where}: unknown key {key!r}; allowed {", ".join(allowed)}')


def _checked(limit: Limit, value: object, where: str, key: str) -> float:
    """
    Apply ``limit.check`` with a one-line message.

    The message reads ``"<where>: key '<key>': <value> ...; allowed ..."``.
    """
    if isinstance(value, bool):  # YAML true/false is not a number (and would print as 1/0)
        raise ConfigError(
            f'{where}: key {key!r}: {value!r} is not a number; allowed {limit.describe()}'
        )
    return limit.check(f'{where}: key {key!r}', value, error=ConfigError)


def _parse_vehicle(raw: object, source: str) -> dict:
    where = f'{source}: mission: vehicle'
    if not isinstance(raw, Mapping):
        raise ConfigError(
            f'{where}: {raw!r} has the wrong type; allowed a mapping of vehicle/model keys'
        )
    _check_keys(raw, VEHICLE_KEYS + MODEL_KEYS, where)
    out: dict = {}
    for key, value in raw.items():
        if key in CHOICES:
            out[key] = require_choice(
                f'{where}: key {key!r}', value, CHOICES[key], error=ConfigError
            )
        else:
            out[key] = _checked(LIMITS[key], value, where, key)
    return out


def _gait_defaults(defaults: object, medium: str, source: str) -> Gait:
    group = getattr(defaults, f'gait_{medium}', None)
    if group is None:
        raise ConfigError(
            f"{source}: default parameters have no 'gait_{medium}' group for omitted gait keys"
        )
    return Gait(
        frequency=float(group.frequency),
        roll_amplitude=float(group.roll_amplitude),
        pitch_amplitude=float(group.pitch_amplitude),
        phase=float(group.phase),
        retraction=float(group.retraction),
    )


def _expand(
    items: object, source: str, gait_defaults: dict, prefix: str, suffix: str = ''
) -> list[Phase]:
    if not isinstance(items, list):
        where = f'{source}: phase {prefix.rstrip(".")}' if prefix else f'{source}: mission'
        raise ConfigError(
            f"{where}: key 'phases': {type(items).__name__} has the wrong "
            'type; allowed a list of phases'
        )
    out: list[Phase] = []
    for index, item in enumerate(items, start=1):
        label = f'{prefix}{index}'
        if isinstance(item, Mapping) and 'repeat' in item:
            out.extend(_expand_repeat(item, source, gait_defaults, label, suffix))
        else:
            out.append(_parse_phase(item, source, gait_defaults, label, suffix))
    return out


def _expand_repeat(
    item: Mapping, source: str, gait_defaults: dict, label: str, suffix: str
) -> list[Phase]:
    where = f'{source}: phase {label} (repeat block)'
    _check_keys(item, ('repeat', 'phases'), where)
    count = item['repeat']
    if isinstance(count, bool) or not isinstance(count, int):
        raise ConfigError(
            f"{where}: key 'repeat': {count!r} has the wrong type; allowed an integer"
        )
    if not 1 <= count <= MAX_REPEAT:
        raise ConfigError(
            f"{where}: key 'repeat': {count} is out of range; allowed >= 1 and <= {MAX_REPEAT}"
        )
    if 'phases' not in item:
        raise ConfigError(f"{where}: key 'phases' is missing")
    out: list[Phase] = []
    for k in range(1, count + 1):
        out.extend(
            _expand(
                item['phases'], source, gait_defaults, prefix=f'{label}.', suffix=f'{suffix}_{k}'
            )
        )
    return out


def _parse_phase(item: object, source: str, gait_defaults: dict, label: str, suffix: str) -> Phase:
    if not isinstance(item, Mapping):
        raise ConfigError(
            f'{source}: phase {label}: {item!r} has the wrong type; allowed a mapping'
        )
    raw_name = item.get('name')
    if raw_name is None:
        raise ConfigError(f"{source}: phase {label}: key 'name' is missing")
    if not isinstance(raw_name, str) or not raw_name:
        raise ConfigError(
            f"{source}: phase {label}: key 'name': {raw_name!r} has the "
            'wrong type; allowed a non-empty string'
        )
    _check_printable(raw_name, f"{source}: phase {label}: key 'name'")
    where = f'{source}: phase {label} {raw_name!r}'
    _check_keys(item, PHASE_KEYS, where)
    for key in ('medium', 'speed'):
        if key not in item:
            raise ConfigError(f'{where}: key {key!r} is missing')
    medium = item['medium']
    if medium not in MEDIA:
        raise ConfigError(f"{where}: key 'medium': {medium!r} is not allowed; allowed air, water")
    speed = _checked(
        _WATER_SPEED if medium == 'water' else LIMITS['speed'], item['speed'], where, 'speed'
    )
    has_duration, has_distance = 'duration' in item, 'distance' in item
    if has_duration == has_distance:
        raise ConfigError(f"{where}: give exactly one of keys 'duration' (s) and 'distance' (m)")
    if has_duration:
        duration = _checked(_DURATION, item['duration'], where, 'duration')
        distance = speed * duration
    else:
        distance = _checked(_DISTANCE, item['distance'], where, 'distance')
        if speed <= 0.0:
            raise ConfigError(
                f"{where}: key 'distance' needs speed > 0 m/s; use 'duration' for a phase at rest"
            )
        duration = distance / speed
    depth = None
    if item.get('depth') is not None:
        depth = _checked(_DEPTH, item['depth'], where, 'depth')
    gait = _parse_gait(item.get('gait') or {}, where, gait_defaults[medium])
    return Phase(
        name=f'{raw_name}{suffix}',
        medium=medium,
        speed=speed,
        duration=duration,
        distance=distance,
        gait=gait,
        depth=depth,
    )


def _parse_gait(raw: object, where: str, default: Gait) -> Gait:
    """Gait keys given in the phase (degrees in ``*_deg``) over the medium's default gait (SI)."""
    if not isinstance(raw, Mapping):
        raise ConfigError(
            f"{where}: key 'gait': {raw!r} has the wrong type; allowed a "
            f'mapping of {", ".join(GAIT_KEYS)}'
        )
    _check_keys(raw, GAIT_KEYS, f'{where}: gait')
    values = {key: _checked(_GAIT_LIMITS[key], raw[key], f'{where}: gait', key) for key in raw}
    return Gait(
        frequency=values.get('frequency', default.frequency),
        roll_amplitude=_rad(values, 'roll_amplitude_deg', default.roll_amplitude),
        pitch_amplitude=_rad(values, 'pitch_amplitude_deg', default.pitch_amplitude),
        phase=_rad(values, 'phase_deg', default.phase),
        retraction=_rad(values, 'retraction_deg', default.retraction),
    )


def _rad(values: dict, key: str, default: float) -> float:
    return math.radians(values[key]) if key in values else default
