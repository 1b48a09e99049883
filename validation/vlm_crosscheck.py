# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Cross-check the blade-element model against PteraSoftware's unsteady vortex-lattice method.

Each design (an AR 8 rectangular wing, the guillemot's water gait, two Fig 6 gaits) runs through
``cycle_performance(..., hydro_model='paper')``, ``hydro_model='unsteady'`` and PteraSoftware's
unsteady ring-vortex lattice (prescribed wake, both wings as a mirrored pair), and the script
prints mean thrust, mean hydrodynamic power and propulsive efficiency of the three.
docs/validation.md explains the matching and the power of each model.

Needs the optional extra: ``pip install -e '.[validation]'``. Without it the script prints one
line naming the extra and exits 2.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import math
import os
from pathlib import Path
import platform
import subprocess
import sys
import time

EXTRA_MESSAGE = (
    'vlm_crosscheck: PteraSoftware is not installed; install the validation extra: '
    "pip install -e '.[validation]'"
)
ROOT = Path(__file__).resolve().parents[1]
DEG = math.pi / 180.0

#: the VLM runs in PteraSoftware's default air at this speed; forces scale by ρU², power by ρU³
VLM_RHO = 1.225  # kg/m^3
VLM_SPEED = 10.0  # m/s
#: kinematic viscosity of sea water (ITTC 2011, 15 °C), m^2/s: only the vortex-core growth uses it
NU_WATER = 1.19e-6
#: gap between the two wing roots, in chords: PteraSoftware's mirrored pair needs the roots off
#: the symmetry plane (type 5 symmetry); 1e-4 c keeps the pair effectively joined
ROOT_GAP = 1.0e-4


def _designs(defaults):
    """Return the cases: name, geometry, gait (SI, radians), fluid density and where from."""
    veh, gait, env = defaults.vehicle, defaults.gait_water, defaults.environment
    rho = env.rho_water
    return [
        {
            'name': 'ar8',
            'label': 'AR 8 rectangular wing, Fig 7 speed and frequency, 20/25 deg',
            'semi_span': 0.3,
            'chord': 0.075,
            'roll_amplitude': 20.0 * DEG,
            'pitch_amplitude': 25.0 * DEG,
            'phase': 90.0 * DEG,
            'frequency': 1.5,
            'speed': 1.0,
            'fluid_density': rho,
        },
        {
            'name': 'guillemot',
            'label': 'guillemot water gait (config/guillemot.yaml)',
            'semi_span': veh.semi_span,
            'chord': veh.chord,
            'roll_amplitude': gait.roll_amplitude,
            'pitch_amplitude': gait.pitch_amplitude,
            'phase': gait.phase,
            'frequency': gait.frequency,
            'speed': gait.speed,
            'fluid_density': rho,
        },
        {
            'name': 'fig6-a',
            'label': 'Fig 6 cell f = 1.5 Hz, U = 1 m/s, 30/15 deg',
            'semi_span': 0.4,
            'chord': 0.1,
            'roll_amplitude': 30.0 * DEG,
            'pitch_amplitude': 15.0 * DEG,
            'phase': 90.0 * DEG,
            'frequency': 1.5,
            'speed': 1.0,
            'fluid_density': rho,
        },
        {
            'name': 'fig6-b',
            'label': 'Fig 6 cell f = 1 Hz, U = 2 m/s, 30/10 deg',
            'semi_span': 0.4,
            'chord': 0.1,
            'roll_amplitude': 30.0 * DEG,
            'pitch_amplitude': 10.0 * DEG,
            'phase': 90.0 * DEG,
            'frequency': 1.0,
            'speed': 2.0,
            'fluid_density': rho,
        },
    ]


def similarity(design):
    """
    Return the reduced frequency k = π f c / U and Strouhal number St = 2 f s sin φ0 / U.

    Parameters
    ----------
    design
        a case of :func:`_designs`.

    Returns
    -------
        (k, St); St uses the peak-to-peak tip excursion, as docs/model.md §13.

    """
    f, c, s, u = design['frequency'], design['chord'], design['semi_span'], design['speed']
    return math.pi * f * c / u, 2.0 * f * s * math.sin(design['roll_amplitude']) / u


def incidence(design):
    """
    Return the mid-downstroke incidence at three-quarter span, deg: atan(φ0 ω r / U) - θ0.

    Parameters
    ----------
    design
        a case of :func:`_designs` (ψ = 90°: θ = θ0 when the heave rate peaks).

    """
    heave = design['roll_amplitude'] * 2.0 * math.pi * design['frequency'] * 0.75
    gamma = math.atan(heave * design['semi_span'] / design['speed'])
    return (gamma - design['pitch_amplitude']) / DEG


def unsteady_available():
    """Return True when ``cycle_performance`` takes ``hydro_model`` and knows 'unsteady'."""
    try:
        from wing_model.physics import HYDRO_MODELS
    except ImportError:
        return False
    return 'unsteady' in HYDRO_MODELS


def _model_options(defaults):
    m, v = defaults.model, defaults.vehicle
    return {
        'cl_max': m.cl_max,
        'cd_max': m.cd_max,
        'wing_thickness': v.wing_thickness,
        'wing_density': v.wing_density,
        'n_steps': m.n_steps,
        'n_elements': m.n_elements,
    }


def blade_element(design, hydro_model, options):
    """
    Return the blade-element model's cycle means for one design, both wings.

    ``power`` is ``cycle_performance``'s net joint power with the project's plate (its inertial
    part averages to zero over a period, docs/model.md §8); ``hydro_power`` is the same with the
    plate massless and no added mass (``wing_density=0``, ``wing_thickness=1e-9``,
    ``added_mass=False``), i.e. the hydrodynamic power alone, the quantity compared.

    Parameters
    ----------
    design
        a case of :func:`_designs`.
    hydro_model
        'paper' or 'unsteady'.
    options
        model constants (cl_max, cd_max, wing_thickness, wing_density, n_steps, n_elements).

    Returns
    -------
        dict of thrust (N), power and hydro_power (W), efficiency (thrust U / hydro_power).

    """
    from wing_model.physics import cycle_performance

    args = (
        design['semi_span'],
        design['chord'],
        0.0,
        design['roll_amplitude'],
        design['pitch_amplitude'],
        design['phase'],
        design['frequency'],
        design['speed'],
    )
    kw = dict(options, fluid_density=design['fluid_density'], power_mode='net')
    if 'hydro_model' in inspect.signature(cycle_performance).parameters:
        kw['hydro_model'] = hydro_model
    elif hydro_model != 'paper':
        raise RuntimeError('cycle_performance has no hydro_model option yet')
    full = cycle_performance(*args, **kw)
    kw.update(wing_density=0.0, wing_thickness=1.0e-9, added_mass=False)
    hydro = cycle_performance(*args, **kw)
    thrust, power = float(hydro.thrust), float(hydro.power)
    return {
        'thrust': thrust,
        'power': float(full.power),
        'hydro_power': power,
        'efficiency': thrust * design['speed'] / power,
    }


def blade_element_history(design, hydro_model, options, n=64):
    """
    Return (t / T, thrust(t)) of both wings over one period from ``evaluate_wing``.

    Parameters
    ----------
    design
        a case of :func:`_designs`.
    hydro_model
        'paper' or 'unsteady' (the latter with the periodic lift deficiency of one period).
    options
        model constants, as :func:`blade_element`.
    n
        samples per period.

    Returns
    -------
        two arrays of shape (n,), or None when the model cannot give a history.

    """
    import numpy as np
    from wing_model.physics import cycle_times, evaluate_wing, harmonic_joint_kinematics

    f = design['frequency']
    t = np.ravel(cycle_times(f, n))
    kin = harmonic_joint_kinematics(
        t, f, design['roll_amplitude'], design['pitch_amplitude'], design['phase']
    )
    kw = {
        'cl_max': options['cl_max'],
        'cd_max': options['cd_max'],
        'wing_thickness': 1.0e-9,
        'wing_density': 0.0,
        'n_elements': options['n_elements'],
        'added_mass': False,
    }
    if hydro_model != 'paper':
        try:
            from wing_model.physics.lift_deficiency import PeriodicLiftDeficiency
        except ImportError:
            return None
        kw.update(hydro_model=hydro_model, lift_deficiency=PeriodicLiftDeficiency(f))
    try:
        loads = evaluate_wing(
            kin,
            design['semi_span'],
            design['chord'],
            design['speed'],
            design['fluid_density'],
            **kw,
        )
    except TypeError:  # an evaluate_wing without the unsteady keywords
        return None
    return t * f, 2.0 * np.asarray(loads.force_body)[..., 0]


def vlm(design, *, chordwise=8, spanwise=12, cycles=3, steps_per_cycle=None):
    """
    Run PteraSoftware's unsteady ring-vortex lattice on one design, scaled to its fluid.

    The pair of rigid flat-plate wings (NACA 0012 camber line, i.e. flat) rolls about the body
    X axis and pitches about the rolled span axis through the root quarter chord, exactly the
    blade-element model's joints (docs/model.md §1-3); the roots sit ``ROOT_GAP`` chords either
    side of the symmetry plane. The wake is prescribed (convected with the free stream). The
    run is in air at ``VLM_SPEED`` with the same geometry and angles and the frequency scaled to
    keep k and St; viscosity is scaled to keep the Reynolds number, so the vortex cores grow
    alike. Forces then scale by ρU² and power by ρU³.

    Power: the fluid moment of each wing about its rotation point, from PteraSoftware's panel
    forces and moments (each leg force at its leg centre, the unsteady force at the collocation
    point), dotted with the wing's analytic angular velocity: P = −Σ_wings ω · M, the rate of
    work of the wing on the fluid, the same quantity as the blade-element joint power.

    Parameters
    ----------
    design
        a case of :func:`_designs`.
    chordwise, spanwise
        panels per wing.
    cycles
        flapping cycles simulated; the means are over the last one.
    steps_per_cycle
        time steps per cycle; default None: PteraSoftware's own estimate (wake rings about as
        long as the trailing-edge panels, at least 30 a cycle), rounded up to a whole number.

    Returns
    -------
        dict: thrust (N), hydro_power (W), efficiency, the last cycle's t / T, thrust(t) and
        power(t), and the run's settings.

    """
    import numpy as np
    import pterasoftware as ps

    s, c = design['semi_span'], design['chord']
    u, f = design['speed'], design['frequency']
    f_v = f * VLM_SPEED / u  # same k and St at the VLM speed (same geometry and angles)
    period = 1.0 / f_v
    gap = ROOT_GAP * c
    phi0, th0, psi = design['roll_amplitude'], design['pitch_amplitude'], design['phase']

    def wrap(deg):  # PteraSoftware's phases lie in (-180, 180]
        deg = (deg + 180.0) % 360.0 - 180.0
        return 180.0 if deg == -180.0 else deg

    def section(y, n_span):
        return ps.geometry.wing_cross_section.WingCrossSection(
            airfoil=ps.geometry.airfoil.Airfoil(name='naca0012'),
            num_spanwise_panels=n_span,
            chord=c,
            Lp_Wcsp_Lpp=(0.0, y, 0.0),
            control_surface_symmetry_type='symmetric',
            spanwise_spacing='uniform' if n_span else None,
        )

    # geometry axes: x aft, y starboard, z up; leading edge c/4 ahead of the roll axis
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[section(0.0, spanwise), section(s, None)],
        Ler_Gs_Cgs=(-0.25 * c, gap, 0.0),
        symmetric=True,
        symmetryNormal_G=(0.0, 1.0, 0.0),
        symmetryPoint_G_Cg=(0.0, 0.0, 0.0),
        num_chordwise_panels=chordwise,
        chordwise_spacing='uniform',
    )
    airplane = ps.geometry.airplane.Airplane(wings=[wing], s_ref=2 * s * c, c_ref=c, b_ref=2 * s)
    # Gs angles (intrinsic x then y'): +x rolls the starboard tip up and +y pitches nose up, so
    # a_x = -φ = φ0 sin(ωt + 180°), a_y = -θ = θ0 sin(ωt + ψ + 180°) (docs/model.md §1)
    roll_phase, pitch_phase = wrap(180.0), wrap(psi / DEG + 180.0)
    amps = (phi0 / DEG, th0 / DEG, 0.0)
    periods = (period if phi0 else 0.0, period if th0 else 0.0, 0.0)
    phases = (roll_phase if phi0 else 0.0, pitch_phase if th0 else 0.0, 0.0)

    def movement(delta_time):
        wing_movements = [
            ps.movements.wing_movement.WingMovement(
                base_wing=w,
                wing_cross_section_movements=[
                    ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                        base_wing_cross_section=x
                    )
                    for x in w.wing_cross_sections
                ],
                ampAngles_Gs_to_Wn_ixyz=amps,
                periodAngles_Gs_to_Wn_ixyz=periods,
                phaseAngles_Gs_to_Wn_ixyz=phases,
                rotationPointOffset_Gs_Ler=(0.25 * c, 0.0, 0.0),
            )
            for w in airplane.wings
        ]
        point = ps.operating_point.OperatingPoint(
            rho=VLM_RHO, vCg__E=VLM_SPEED, alpha=0.0, beta=0.0, nu=NU_WATER * VLM_SPEED / u
        )
        return ps.movements.movement.Movement(
            airplane_movements=[
                ps.movements.airplane_movement.AirplaneMovement(
                    base_airplane=airplane, wing_movements=wing_movements
                )
            ],
            operating_point_movement=ps.movements.operating_point_movement.OperatingPointMovement(
                base_operating_point=point
            ),
            delta_time=delta_time,
            num_cycles=cycles,
        )

    # PteraSoftware's own time step (wake rings about as long as the trailing-edge panels),
    # rounded so that a whole number of steps spans one period
    if steps_per_cycle is None:
        per_cycle = max(30, math.ceil(period / movement(None).delta_time - 1e-9))
    else:
        per_cycle = int(steps_per_cycle)
    dt = period / per_cycle
    move = movement(dt)
    if len(airplane.wings) != 2:
        raise RuntimeError(f'expected a mirrored wing pair, got {len(airplane.wings)} wings')
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(
        ps.problems.UnsteadyProblem(movement=move)
    )
    started = time.perf_counter()
    solver.run(prescribed_wake=True, calculate_streamlines=False, show_progress=False)
    seconds = time.perf_counter() - started

    n_steps = move.num_steps
    w = 2.0 * math.pi * f_v
    mirror = np.array([1.0, -1.0, 1.0])
    thrust, power, power_fd = [], [], []

    def collocation(step):  # every panel's collocation point, both wings, (N, 3)
        step = step if step < n_steps else step - per_cycle  # the motion is periodic
        planes = solver.steady_problems[step].airplanes[0].wings
        return np.array([p.Cpp_GP1_CgP1 for wg in planes for p in np.ravel(wg.panels)])

    for k in range(n_steps - per_cycle, n_steps):
        t = k * dt
        # joint angles and rates of the blade-element model (docs/model.md §3)
        phi, dphi = phi0 * math.sin(w * t), phi0 * w * math.cos(w * t)
        theta, dtheta = th0 * math.sin(w * t + psi), th0 * w * math.cos(w * t + psi)
        a_x, da_x, da_y = -phi, -dphi, -dtheta
        # starboard wing: ω = ȧ_x x̂ + ȧ_y R_x(a_x) ŷ (geometry axes)
        omega = np.array([da_x, da_y * math.cos(a_x), da_y * math.sin(a_x)])
        wings = solver.steady_problems[k].airplanes[0].wings
        angles = wings[0].angles_Gs_to_Wn_ixyz
        if not np.allclose(angles[:2], (-phi / DEG, -theta / DEG), atol=1e-6):
            raise RuntimeError(f'PteraSoftware moved the wing otherwise: {angles} at step {k}')
        p_k, fx = 0.0, 0.0
        for i, wing_k in enumerate(wings):
            panels = np.ravel(wing_k.panels)
            force = np.sum([p.forces_GP1 for p in panels], axis=0)
            moment = np.sum([p.moments_GP1_CgP1 for p in panels], axis=0)  # about the origin
            # the port wing is the mirror image: its rotation point and its angular velocity
            # (a pseudo-vector) reflect as -S ω
            rp = np.array([0.0, gap, 0.0]) * (mirror if i else 1.0)
            om = -mirror * omega if i else omega
            p_k -= float(om @ (moment - np.cross(rp, force)))
            fx += float(force[0])
        thrust.append(-fx)  # geometry x points aft
        power.append(p_k)
        # check: -Σ F · v with each panel's whole force at its collocation point and v from
        # central differences (first-order in the panel size, independent of the ω above)
        forces = np.array([p.forces_GP1 for wg in wings for p in np.ravel(wg.panels)])
        velocity = (collocation(k + 1) - collocation(k - 1)) / (2.0 * dt)
        power_fd.append(-float(np.sum(forces * velocity)))
    force_scale = design['fluid_density'] * u**2 / (VLM_RHO * VLM_SPEED**2)
    power_scale = force_scale * u / VLM_SPEED
    thrust = np.asarray(thrust) * force_scale
    power = np.asarray(power) * power_scale
    mean_t, mean_p = float(thrust.mean()), float(power.mean())
    mean_p_fd = float(np.mean(power_fd)) * power_scale
    return {
        'thrust': mean_t,
        'hydro_power': mean_p,
        'efficiency': mean_t * u / mean_p,
        'phase': (np.arange(per_cycle) / per_cycle).tolist(),
        'thrust_history': thrust.tolist(),
        'power_history': power.tolist(),
        'settings': {
            'chordwise_panels': chordwise,
            'spanwise_panels_per_wing': spanwise,
            'cycles': cycles,
            'steps_per_cycle': per_cycle,
            'steps': n_steps,
            'wake': 'prescribed',
            'vlm_speed': VLM_SPEED,
            'vlm_density': VLM_RHO,
            'vlm_frequency': f_v,
            'force_scale': force_scale,
            'power_scale': power_scale,
            'power_check_collocation': mean_p_fd,
            'solve_seconds': seconds,
        },
    }


def extrapolate(fine, coarse, speed):
    """
    Return the VLM means extrapolated to infinitely many chordwise panels.

    Richardson's rule for an error proportional to 1 / n_c (the guillemot's convergence study in
    docs/validation.md): X = 2 X(n) - X(n / 2), thrust and power alike.

    Parameters
    ----------
    fine, coarse
        :func:`vlm` results at n and n / 2 chordwise panels, the same spanwise panels.
    speed
        forward speed U, m/s, for the efficiency.

    Returns
    -------
        dict of thrust (N), hydro_power (W), efficiency.

    """
    thrust = 2.0 * fine['thrust'] - coarse['thrust']
    power = 2.0 * fine['hydro_power'] - coarse['hydro_power']
    return {'thrust': thrust, 'hydro_power': power, 'efficiency': thrust * speed / power}


def plot_thrust(design, histories, path):
    """
    Plot thrust of both wings over the last cycle, one line per model, to a PNG.

    Parameters
    ----------
    design
        the case plotted.
    histories
        {model name: (t / T, thrust) or None}.
    path
        PNG file.

    """
    import matplotlib

    matplotlib.use('Agg')
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 4.0), dpi=120)
    ax = fig.add_subplot()
    styles = {'paper': '-', 'unsteady': '--', 'vlm': '-'}
    for name, hist in histories.items():
        if hist is None:
            continue
        x, y = hist
        ax.plot(list(x) + [1.0], list(y) + [y[0]], styles.get(name, '-'), label=name, lw=1.6)
    ax.axhline(0.0, color='0.6', lw=0.8)
    k, st = similarity(design)
    ax.set_title(f'{design["name"]}: thrust over one wingbeat (k = {k:.2f}, St = {st:.2f})')
    ax.set_xlabel('t / T (roll φ = φ0 sin 2πt/T)')
    ax.set_ylabel('thrust, both wings [N]')
    ax.legend(title='model')
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)


def _git_state():
    def git(*args):
        try:
            return subprocess.run(
                ['git', *args], cwd=ROOT, capture_output=True, text=True, timeout=30
            ).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ''

    return {
        'commit': git('rev-parse', '--short', 'HEAD'),
        'physics_commit': git('log', '-1', '--format=%h', '--', 'wing_model/physics'),
        'physics_uncommitted_changes': bool(git('status', '--porcelain', 'wing_model/physics')),
    }


def _table(results):
    lines = [
        f'{"design":<10} {"k":>5} {"St":>5}  {"model":<9} {"thrust N":>9} {"power W":>9} '
        f'{"eff":>6}'
    ]
    for r in results:
        first = True
        for name, m in r['models'].items():
            head = (
                f'{r["name"]:<10} {r["k"]:5.3f} {r["St"]:5.3f}' if first else ' ' * 22
            )
            first = False
            if m is None:
                lines.append(f'{head}  {name:<9} {"n/a":>9}')
                continue
            lines.append(
                f'{head}  {name:<9} {m["thrust"]:9.3f} {m["hydro_power"]:9.3f} '
                f'{m["efficiency"]:6.3f}'
            )
    return '\n'.join(lines)


def build_parser():
    """Return the command-line parser."""
    p = argparse.ArgumentParser(
        prog='vlm_crosscheck',
        description=(
            'Thrust, hydrodynamic power and efficiency of flapping designs from the quasi-steady '
            "paper model, the unsteady blade-element model and PteraSoftware's unsteady "
            'vortex lattice (docs/validation.md). Needs: pip install -e ".[validation]".'
        ),
    )
    p.add_argument('--json', action='store_true', help='print one JSON object on the last line')
    p.add_argument(
        '--output-dir',
        type=Path,
        default=Path('.'),
        help='directory for the thrust plot vlm_crosscheck_guillemot.png (default: .)',
    )
    p.add_argument(
        '--designs',
        nargs='+',
        metavar='NAME',
        help='run only these designs (ar8, guillemot, fig6-a, fig6-b; default: all)',
    )
    p.add_argument('--chordwise', type=int, default=8, help='VLM chordwise panels (default 8)')
    p.add_argument(
        '--spanwise', type=int, default=12, help='VLM spanwise panels per wing (default 12)'
    )
    p.add_argument('--cycles', type=int, default=3, help='VLM flapping cycles (default 3)')
    p.add_argument(
        '--steps-per-cycle',
        type=int,
        help="VLM time steps per cycle (default: PteraSoftware's estimate for the panel size)",
    )
    p.add_argument('--no-plot', action='store_true', help='skip the plot')
    p.add_argument(
        '--no-extrapolate',
        action='store_true',
        help='skip the second VLM run at half the chordwise panels (and the extrapolation)',
    )
    return p


def main(argv=None) -> int:
    """
    Run the cross-check; return the exit code (2: the validation extra is missing).

    Parameters
    ----------
    argv
        command-line arguments (default sys.argv[1:]).

    """
    args = build_parser().parse_args(argv)
    try:
        importlib.import_module('pterasoftware')
    except ImportError:
        print(EXTRA_MESSAGE, file=sys.stderr)
        return 2
    for name in ('chordwise', 'spanwise', 'cycles', 'steps_per_cycle'):
        value = getattr(args, name)
        if value is not None and value < (2 if name == 'steps_per_cycle' else 1):
            flag = name.replace('_', '-')
            print(f'vlm_crosscheck: --{flag} is too small: {value}', file=sys.stderr)
            return 2
    from wing_model.config import guillemot_defaults

    defaults = guillemot_defaults()
    designs = _designs(defaults)
    if args.designs:
        known = {d['name'] for d in designs}
        unknown = [n for n in args.designs if n not in known]
        if unknown:
            print(
                f'vlm_crosscheck: unknown design(s) {", ".join(unknown)}; '
                f'choose from {", ".join(sorted(known))}',
                file=sys.stderr,
            )
            return 2
        designs = [d for d in designs if d['name'] in args.designs]
    options = _model_options(defaults)
    has_unsteady = unsteady_available()
    git_start = _git_state()
    started = time.perf_counter()
    results, plotted = [], None
    for d in designs:
        k, st = similarity(d)
        models = {
            'paper': blade_element(d, 'paper', options),
            'unsteady': blade_element(d, 'unsteady', options) if has_unsteady else None,
        }
        sizes = {'spanwise': args.spanwise, 'cycles': args.cycles}
        if args.steps_per_cycle:
            sizes['steps_per_cycle'] = args.steps_per_cycle
        run = vlm(d, chordwise=args.chordwise, **sizes)
        models['vlm'] = {key: run[key] for key in ('thrust', 'hydro_power', 'efficiency')}
        coarse = None
        if not args.no_extrapolate and args.chordwise >= 4:
            if args.steps_per_cycle:  # the time step follows the panel size
                sizes['steps_per_cycle'] = max(2, args.steps_per_cycle // 2)
            coarse = vlm(d, chordwise=args.chordwise // 2, **sizes)
            models['vlm-extrap'] = extrapolate(run, coarse, d['speed'])
        # diagnostic: the unsteady strips with thin-aerofoil theory's lift slope 2π, as the VLM
        # has it (the project's C_Lmax = 1.2 gives 2.4 per radian)
        models['unsteady-pi'] = (
            blade_element(d, 'unsteady', dict(options, cl_max=math.pi, cd_max=math.pi))
            if has_unsteady
            else None
        )
        results.append(
            {
                'name': d['name'],
                'label': d['label'],
                'k': k,
                'St': st,
                'incidence_34_deg': incidence(d),
                'inputs': {
                    'semi_span': d['semi_span'],
                    'chord': d['chord'],
                    'roll_amplitude_deg': d['roll_amplitude'] / DEG,
                    'pitch_amplitude_deg': d['pitch_amplitude'] / DEG,
                    'phase_deg': d['phase'] / DEG,
                    'frequency': d['frequency'],
                    'speed': d['speed'],
                    'fluid_density': d['fluid_density'],
                },
                'models': models,
                'vlm_settings': run['settings'],
                'vlm_coarse_settings': coarse['settings'] if coarse else None,
            }
        )
        if d['name'] == 'guillemot' and not args.no_plot:
            args.output_dir.mkdir(parents=True, exist_ok=True)
            plotted = args.output_dir / 'vlm_crosscheck_guillemot.png'
            histories = {
                'paper': blade_element_history(d, 'paper', options),
                'unsteady': (
                    blade_element_history(d, 'unsteady', options) if has_unsteady else None
                ),
                'vlm': (run['phase'], run['thrust_history']),
            }
            plot_thrust(d, histories, plotted)
    elapsed = time.perf_counter() - started
    print(_table(results))
    print(
        'thrust and hydrodynamic power of both wings; eff = thrust U / power; vlm-extrap: '
        '2 vlm(n) - vlm(n/2) chordwise panels; unsteady-pi: the unsteady model with '
        'C_Lmax = C_Dmax = pi'
    )
    if not has_unsteady:
        print('(unsteady: cycle_performance has no hydro_model="unsteady" yet)')
    if plotted is not None:
        print(f'plot: {plotted}')
    if args.json:
        import pterasoftware

        summary = {
            'designs': results,
            'unsteady_available': has_unsteady,
            'power': 'mean hydrodynamic power of both wings, W (docs/validation.md)',
            'plot': str(plotted) if plotted else None,
            'elapsed_seconds': elapsed,
            'pterasoftware': getattr(pterasoftware, '__version__', None) or _dist_version(),
            'python': platform.python_version(),
            'machine': f'{platform.machine()}, {os.cpu_count()} CPUs',
            'git': git_start,
            # the model's code was imported at the start: a change to it during the run is flagged
            'physics_changed_during_run': {
                key: value for key, value in _git_state().items() if key != 'commit'
            }
            != {key: value for key, value in git_start.items() if key != 'commit'},
        }
        print(json.dumps(summary))
    return 0


def _dist_version():
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version('pterasoftware')
    except PackageNotFoundError:
        return None


if __name__ == '__main__':
    sys.exit(main())
