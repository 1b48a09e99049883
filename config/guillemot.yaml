# Common guillemot (Uria aalge) defaults for the wing model, ROS 2 parameter-file format.
# SI units; angles in degrees only in *_deg keys. Every value's source or assumption:
# docs/model.md §13.
/**:
  ros__parameters:
    vehicle:
      mass: 0.979            # kg, species mean (Dunning 2008)
      semi_span: 0.291       # m, one wing, humeral head to tip (Lapsansky et al. 2022)
      chord: 0.078           # m, mean chord of one wing (Lapsansky et al. 2022)
      hull_diameter: 0.101   # m, circle of the frontal area S_b = 0.00813 m^0.666 (Pennycuick et al. 1988)
      wing_thickness: 0.003  # m, assumption: flat plate, t/c = 3.8 %
      wing_density: 1025.0   # kg/m^3, assumption: neutrally buoyant wing in sea water (paper, sec. III.A)
    model:
      cl_max: 1.2            # harmonic lift maximum (Wang, Birch & Dickinson 2004 fit)
      cd_max: 1.2            # harmonic drag maximum (same fit)
      n_elements: 20         # blade elements per wing
      n_steps: 64            # time samples per wingbeat cycle
      cd_profile: 0.026      # wing profile drag (Tucker & Heine 1990, Harris' hawk minimum)
      cd_body: 0.10          # body drag on frontal area (Pennycuick 2008)
      k_induced: 1.2         # induced drag factor (Pennycuick, Flight)
      power_mode: net        # net: mean of signed power; positive: negative power is not recovered
      retraction_model: fold # fold: the paper's folded wing (span s cos beta); sweep: tip rotated aft
      hydro_model: paper     # paper: quasi-steady blade elements (eqs 6-7); unsteady: Theodorsen/Wagner lift deficiency
      profile_power: paper   # paper: eq 24 (grows as U^3); pennycuick: constant (8.4/AR) P_am (Flight)
    environment:
      rho_water: 1025.0      # kg/m^3, sea water (ITTC 2011)
      rho_air: 1.225         # kg/m^3, ISA sea level
      g: 9.81                # m/s^2
    gait_air:
      frequency: 9.0         # Hz (paper)
      roll_amplitude_deg: 31.0   # stroke amplitude each side of mid-stroke (Lapsansky et al. 2020)
      pitch_amplitude_deg: 10.0  # assumption (see docs)
      phase_deg: 90.0        # pitch leads roll by 90 deg (paper eq 3)
      retraction_deg: 0.0    # assumption: wing fully spread in flight (paper Fig. 1)
      speed: 19.1            # m/s (paper)
    gait_water:
      frequency: 2.5         # Hz (paper)
      roll_amplitude_deg: 20.0   # assumption: Strouhal 0.33 (St 0.18 gives no thrust in this model), see docs
      pitch_amplitude_deg: 23.6  # mean chord angle 15.6 / 31.6 deg (Lapsansky et al. 2020)
      phase_deg: 90.0        # paper eq 3
      retraction_deg: 0.0    # assumption: full-length wing; beta is a design variable (paper: up to 45 deg)
      speed: 1.5             # m/s (paper)
