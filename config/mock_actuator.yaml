# mock_actuator: servo models standing in for the wing-actuator driver (docs/hardware_interface.md).
# Per-joint lists: 3 values = [roll, pitch, retraction] for both sides, or 6 = left then right.
# Assumed hobby-class digital servos geared for a 9 Hz, +-31 deg flapping stroke (not sourced).
mock_actuator:
  ros__parameters:
    joint_names: [left_wing_roll, left_wing_pitch, left_wing_retraction,
                  right_wing_roll, right_wing_pitch, right_wing_retraction]
    bandwidth_hz: [40.0, 40.0, 10.0]     # Hz closed-loop natural frequency (-3 dB at damping 0.707)
    damping_ratio: 0.7071
    max_velocity: [40.0, 40.0, 5.0]      # rad/s (the 9 Hz, 31 deg aerial roll peaks at 30.6 rad/s)
    max_effort: [8.0, 2.0, 2.0]          # N m (the model wing needs 5.6 / 1.4 / 0.9 N m at most: docs/hardware_interface.md)
    inertia: [2.0e-4, 5.0e-5, 1.0e-4]    # kg m^2, rotor reflected through the gearbox + wing
    delay: 0.0                           # s transport delay (rounded to whole samples)
    noise_position: 0.0                  # rad (std dev), measured outputs only
    noise_velocity: 0.0                  # rad/s
    noise_effort: 0.0                    # N m
    seed: 1
    setpoint_timeout: 0.5                # s wall clock without setpoints -> hold (watchdog)
    use_safe_pose: false                 # false: hold the last measured position
    safe_pose_deg: [0.0, 0.0, 0.0]       # roll, pitch, retraction (wings level, unswept)
    hold_rate: 50.0                      # Hz wall clock joint_states while holding
    diagnostics_period: 1.0              # s wall clock
    use_sim_time: true
