# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Parameter files (ROS 2 YAML format), the guillemot defaults and reusable input validators.

Validators raise :class:`wing_model.errors.UserError` (or the class passed as ``error``, e.g.
:class:`ConfigError`) with ONE line: ``"<name>: <value> is out of range; allowed (0, 5] m"``.
``name`` is whatever the caller shows the user: a CLI flag, a ROS parameter, ``file: key``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
import math
import numbers
from pathlib import Path

from wing_model.errors import ConfigError, UserError

# flatten_parameters: re-exported
from wing_model.interfaces.parameter_files import (  # noqa: F401
    flatten_parameters,
    nest_parameters,
    parameters_for,
    read_parameter_file,
)
from wing_model.paths import config_file
from wing_model.physics.aerial import PROFILE_POWER_MODELS
from wing_model.physics.performance import POWER_MODES
from wing_model.physics.wing import HYDRO_MODELS, RETRACTION_MODELS

DEFAULTS_FILE = 'guillemot.yaml'
#: Model keys whose value is one word out of a fixed set (the physics layer defines each set once).
CHOICES: dict[str, tuple[str, ...]] = {
    'power_mode': POWER_MODES,
    'retraction_model': RETRACTION_MODELS,
    'hydro_model': HYDRO_MODELS,
    'profile_power': PROFILE_POWER_MODELS,
}


# --------------------------------------------------------------------------- validators


def _fmt_bound(x: float) -> str:
    return f'{x:g}'


def describe_range(lo=-math.inf, hi=math.inf, *, lo_open=False, hi_open=False, unit='') -> str:
    """Interval text such as ``(0, 5] m``; infinite ends are always shown open."""
    left = '(' if lo_open or math.isinf(lo) else '['
    right = ')' if hi_open or math.isinf(hi) else ']'
    text = f'{left}{_fmt_bound(lo)}, {_fmt_bound(hi)}{right}'
    return f'{text} {unit}' if unit else text


def _fmt_value(value) -> str:
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return repr(value)


def require_range(
    name: str,
    value,
    lo=-math.inf,
    hi=math.inf,
    *,
    lo_open=False,
    hi_open=False,
    unit='',
    error: type[UserError] = UserError,
) -> float:
    """
    Return ``value`` as a float if it is a finite number inside the interval, else raise ``error``.

    Parameters
    ----------
    name
        what the user sees (flag, parameter name, ``file: key``).
    value
        a real number, or text that parses as one (CLI input).
    lo, hi
        interval ends, in the caller's unit.
    lo_open, hi_open
        exclude that end (default: both ends inclusive).
    unit
        unit shown after the interval (``"m"``, ``"deg"``...).
    error
        exception class raised (a UserError subclass).

    """
    allowed = describe_range(lo, hi, lo_open=lo_open, hi_open=hi_open, unit=unit)
    number = value
    if isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            raise error(f'{name}: {value!r} is not a number; allowed {allowed}') from None
    elif isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise error(f'{name}: {_fmt_value(value)} is not a number; allowed {allowed}')
    number = float(number)
    if not math.isfinite(number):
        raise error(f'{name}: {_fmt_value(number)} is not a finite number; allowed {allowed}')
    below = number <= lo if lo_open else number < lo
    above = number >= hi if hi_open else number > hi
    if below or above:
        raise error(f'{name}: {_fmt_value(number)} is out of range; allowed {allowed}')
    return number


def require_int_range(
    name: str, value, lo=None, hi=None, *, error: type[UserError] = UserError
) -> int:
    """Return ``value`` as an int if it is a whole number in ``[lo, hi]`` (None = unbounded)."""
    lo_f = -math.inf if lo is None else lo
    hi_f = math.inf if hi is None else hi
    allowed = f'integers in {describe_range(lo_f, hi_f)}'
    number = value
    if isinstance(value, str):
        try:
            number = int(value.strip())
        except ValueError:
            raise error(f'{name}: {value!r} is not an integer; allowed {allowed}') from None
    elif isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise error(f'{name}: {_fmt_value(value)} is not an integer; allowed {allowed}')
    number = int(number)
    if number < lo_f or number > hi_f:
        raise error(f'{name}: {number} is out of range; allowed {allowed}')
    return number


def require_choice(
    name: str, value, choices: Iterable[str], *, error: type[UserError] = UserError
) -> str:
    """Return ``value`` if it is one of ``choices`` (strings), else raise ``error``."""
    choices = tuple(choices)
    if not isinstance(value, str) or value not in choices:
        raise error(f'{name}: {_fmt_value(value)} is not allowed; allowed {", ".join(choices)}')
    return value


def require_bool(name: str, value, *, error: type[UserError] = UserError) -> bool:
    """Return ``value`` if it is a real bool (YAML true/false), else raise ``error``."""
    if not isinstance(value, bool):
        raise error(f'{name}: {_fmt_value(value)} is not a boolean; allowed true, false')
    return value


@dataclass(frozen=True)
class Limit:
    """
    Allowed values of one quantity, in the unit the user types (degrees for ``*_deg``).

    Reused by the CLI, node parameter descriptors and mission files so that every edge of the
    program enforces the same bounds.
    """

    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ''
    integer: bool = False

    def check(self, name: str, value, *, error: type[UserError] = UserError):
        """
        Return the validated ``value`` (float, or int for integer limits).

        Raises ``error`` naming ``name``.
        """
        if self.integer:
            return require_int_range(name, value, int(self.lo), int(self.hi), error=error)
        return require_range(
            name,
            value,
            self.lo,
            self.hi,
            lo_open=self.lo_open,
            hi_open=self.hi_open,
            unit=self.unit,
            error=error,
        )

    def describe(self) -> str:
        if self.integer:
            return f'integers in {describe_range(self.lo, self.hi)}'
        return describe_range(
            self.lo, self.hi, lo_open=self.lo_open, hi_open=self.hi_open, unit=self.unit
        )


_LENGTH = Limit(
    0.0, 5.0, lo_open=True, unit='m'
)  # > 5 m is outside the vehicle scale: a unit slip
_ANGLE = Limit(
    0.0, 90.0, unit='deg'
)  # beyond 90 deg a wing would pass through the body / flip over

#: Allowed values by YAML key (``*_deg`` keys in degrees). Callers may use these for their own
#: inputs.
LIMITS: dict[str, Limit] = {
    'mass': Limit(0.0, 100.0, lo_open=True, unit='kg'),
    'semi_span': _LENGTH,
    'span': _LENGTH,
    'chord': _LENGTH,
    'hull_diameter': Limit(0.0, 5.0, unit='m'),
    'wing_thickness': Limit(0.0, 0.5, lo_open=True, unit='m'),
    'wing_density': Limit(0.0, 25000.0, lo_open=True, unit='kg/m^3'),
    'cl_max': Limit(0.0, 10.0),
    'cd_max': Limit(0.0, 10.0),
    'n_elements': Limit(1, 1000, integer=True),
    'n_steps': Limit(4, 100000, integer=True),
    'cd_profile': Limit(0.0, 1.0, lo_open=True),
    'cd_body': Limit(0.0, 2.0),
    'k_induced': Limit(1.0, 3.0),  # 1 = ideal elliptic loading
    'rho_water': Limit(0.0, 2000.0, lo_open=True, unit='kg/m^3'),
    'rho_air': Limit(0.0, 10.0, lo_open=True, unit='kg/m^3'),
    'g': Limit(0.0, 100.0, lo_open=True, unit='m/s^2'),
    'frequency': Limit(0.0, 100.0, lo_open=True, unit='Hz'),
    'roll_amplitude_deg': _ANGLE,
    'pitch_amplitude_deg': _ANGLE,
    'retraction_deg': _ANGLE,
    'phase_deg': Limit(-180.0, 180.0, unit='deg'),
    'speed': Limit(0.0, 100.0, lo_open=True, unit='m/s'),
}


# --------------------------------------------------------------------------- parameter files
# One reader, wing_model.interfaces.parameter_files (rcl's key matching and precedence, typed
# errors); these are the nested-dict views the defaults loader and the offline CLIs use.


def load_parameter_file(path, node: str | None = None) -> dict:
    """
    Return the (nested) parameters a ROS 2 parameter file gives one node.

    Parameters
    ----------
    path
        file path (str or Path).
    node
        node name (``/ns/name``, or a plain root-namespace name): every entry whose key
        matches it (``/**``, ``/**/name``, ``name``, wildcards), in rcl's order. With None, the
        ``/**`` entry is returned (or the only entry if the file has exactly one).

    Raises
    ------
        ParameterFileError: one line naming the file (a ConfigError); NoEntryForNode when no entry
        applies.

    """
    pf = read_parameter_file(path)
    if node is None:
        return nest_parameters(pf.wildcard_parameters())
    return nest_parameters(parameters_for([pf], node, required=True))


def lookup(params: Mapping, dotted: str, source='parameters'):
    """
    ``params["a"]["b"]`` for ``dotted="a.b"``.

    ConfigError ``"<source>: missing key a.b"`` if absent.
    """
    node = params
    for part in dotted.split('.'):
        if not isinstance(node, Mapping) or part not in node:
            raise ConfigError(f'{source}: missing key {dotted}')
        node = node[part]
    return node


# --------------------------------------------------------------------------- guillemot defaults


@dataclass(frozen=True)
class Vehicle:
    """Geometry and wing plate [kg, m, kg/m^3]."""

    mass: float
    semi_span: float
    chord: float
    hull_diameter: float
    wing_thickness: float
    wing_density: float

    @property
    def span(self) -> float:
        """Tip-to-tip span for the aerial model, 2 semi_span + hull_diameter [m]."""
        return 2.0 * self.semi_span + self.hull_diameter


@dataclass(frozen=True)
class Model:
    """Model constants: harmonic C_L/C_D maxima, discretisation, aerial drag coefficients."""

    cl_max: float
    cd_max: float
    n_elements: int
    n_steps: int
    cd_profile: float
    cd_body: float
    k_induced: float
    power_mode: str
    retraction_model: (
        str  #: "fold" (the paper's folded wing) or "sweep" (tip rotated aft), docs/model.md §5
    )
    hydro_model: str  #: "paper" (quasi-steady) or "unsteady" (lift deficiency), docs/model.md §15
    profile_power: (
        str  #: "paper" (eq 24, P ∝ U³) or "pennycuick" (constant, Flight), docs/model.md §12
    )


@dataclass(frozen=True)
class Environment:
    rho_water: float  # kg/m^3
    rho_air: float  # kg/m^3
    g: float  # m/s^2


@dataclass(frozen=True)
class Gait:
    """A flapping gait in SI: Hz, rad, m/s (the YAML holds degrees in ``*_deg`` keys)."""

    frequency: float
    roll_amplitude: float
    pitch_amplitude: float
    phase: float
    retraction: float
    speed: float


@dataclass(frozen=True)
class Defaults:
    vehicle: Vehicle
    model: Model
    environment: Environment
    gait_air: Gait
    gait_water: Gait
    source: Path


def _section(params: Mapping, section: str, keys: Iterable[str], source: Path) -> dict:
    values = {}
    for key in keys:
        name = f'{source}: {section}.{key}'
        raw = lookup(params, f'{section}.{key}', str(source))
        if key in CHOICES:
            values[key] = require_choice(name, raw, CHOICES[key], error=ConfigError)
        else:
            values[key] = LIMITS[key].check(name, raw, error=ConfigError)
    return values


def _gait(params: Mapping, section: str, source: Path) -> Gait:
    keys = (
        'frequency',
        'roll_amplitude_deg',
        'pitch_amplitude_deg',
        'phase_deg',
        'retraction_deg',
        'speed',
    )
    v = _section(params, section, keys, source)
    return Gait(
        frequency=v['frequency'],
        roll_amplitude=math.radians(v['roll_amplitude_deg']),
        pitch_amplitude=math.radians(v['pitch_amplitude_deg']),
        phase=math.radians(v['phase_deg']),
        retraction=math.radians(v['retraction_deg']),
        speed=v['speed'],
    )


def load_defaults(path) -> Defaults:
    """Read and validate a defaults file laid out like ``config/guillemot.yaml`` (SI, radians)."""
    path = Path(path)
    params = load_parameter_file(path)
    vehicle = _section(
        params,
        'vehicle',
        ('mass', 'semi_span', 'chord', 'hull_diameter', 'wing_thickness', 'wing_density'),
        path,
    )
    model = _section(
        params,
        'model',
        (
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
        ),
        path,
    )
    env = _section(params, 'environment', ('rho_water', 'rho_air', 'g'), path)
    return Defaults(
        vehicle=Vehicle(**vehicle),
        model=Model(**model),
        environment=Environment(**env),
        gait_air=_gait(params, 'gait_air', path),
        gait_water=_gait(params, 'gait_water', path),
        source=path,
    )


def guillemot_defaults() -> Defaults:
    """
    Return the shipped guillemot defaults (``config/guillemot.yaml``), validated.

    SI units and radians.
    """
    return load_defaults(config_file(DEFAULTS_FILE))
