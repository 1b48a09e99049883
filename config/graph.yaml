# Node-specific parameters of the wing_model graph, ROS 2 parameter-file format (one key per node;
# `/**/<node>` so the keys match under any namespace).
# Vehicle, model and environment constants come from config/guillemot.yaml (key /**), passed first.
# SI units; degrees only in *_deg keys. Contract: docs/interfaces.md.
/**/kinematics_generator:
  ros__parameters:
    joint_names: [left_wing_roll, left_wing_pitch, left_wing_retraction,
                  right_wing_roll, right_wing_pitch, right_wing_retraction]
    # the chunking (sample_rate, samples_per_message, max_chunks_in_flight) is set here only: the mission
    # planner reads these three from this entry (and any later file's generator entry) instead of its own
    sample_rate: 360.0         # Hz: 40 samples per wingbeat at the 9 Hz aerial gait
    samples_per_message: 40    # one message = 1/9 s (one aerial wingbeat)
    frequency: 9.0             # Hz, the aerial gait of guillemot.yaml gait_air
    roll_amplitude_deg: 31.0
    pitch_amplitude_deg: 10.0
    phase_deg: 90.0
    retraction_deg: 0.0
    ramp_time: 0.5             # s, amplitude / phase / retraction ramps
    max_chunks_in_flight: 8    # lock-step window (< QoS depth 64 of the chunk topics)
    speed_factor: 1.0          # sim s per wall s; 0 = as fast as possible (launcher --speed)
    duration: 0.0              # s of simulated time, 0 = forever (launcher --duration)
    wait_for_odometry: false   # true when a mission planner publishes odom
    exit_when_done: true       # exit 0 after the last chunk of `duration` is acknowledged
    stall_timeout: 5.0         # s wall clock without acknowledgement progress (chunks in flight) -> diagnostics ERROR
    clock_rate: 100.0          # Hz wall clock: /clock at most this often (and before chunk 0, after the last); 0 = before every chunk
    wait_for_subscribers: [""] # nodes (recorder, rerun_bridge) to be matched on setpoints before chunk 0
    use_sim_time: false        # this node is the /clock source
/**/force_estimator:
  ros__parameters:
    medium: air                # used while nothing publishes odom
    forward_speed: 19.1        # m/s, used while nothing publishes odom
    added_mass: true
    gyroscopic: true
    wait_for_odometry: false   # keep equal to the generator's
    wrench_decimation: 40      # samples averaged per fluid_wrench/left|right message (40 = chunk mean)
    frame_id: base_link_frd
    use_sim_time: true
/**/power_monitor:
  ros__parameters:
    power_source: commanded    # 'measured': from joint_states (launch --mock-hardware sets it)
    battery_capacity: 3.0      # Ah (assumption: a 3 Ah pack, 79.9 kJ; the guillemot mission needs 55.9 kJ)
    battery_voltage: 7.4       # V, nominal 2S lithium-polymer (assumption)
    drivetrain_efficiency: 1.0 # battery energy = joint energy / efficiency (1 = ideal)
    power_limit: 50.0          # W, diagnostics WARN above this cycle-mean total power
    stale_timeout: 2.0         # s wall clock without estimated_torques -> diagnostics ERROR
    diagnostics_period: 1.0    # s wall clock
    wait_for_odometry: false   # keep equal to the generator's (in air the total is eq 26 at the odom speed)
    use_sim_time: true
