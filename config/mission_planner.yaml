# mission_planner parameters, ROS 2 parameter-file format. SI units; degrees only in *_deg keys.
# The planner's sample_rate, samples_per_message and max_chunks_in_flight are the kinematics generator's:
# the planner reads them from the generator's entry (config/graph.yaml and any later file passed to it), so
# they are not set here; a value set for the planner must equal the generator's. See docs/mission_planner.md.
/**/mission_planner:
  ros__parameters:
    mission: guillemot          # shipped name (config/missions/<name>.yaml) or a YAML path
    autostart: true             # start once the generator's parameter service is up (else ~/start)
    report_path: ""             # write the report JSON here at the end ('' = do not write)
    run_id: ""                  # this run's id, echoed in mission_state/mission_report (wing-model mission sets one per run)
    battery_reserve: 0.0        # abort when the state of charge (0..1) is <= this (0: only when empty)
    stale_timeout: 10.0         # s wall clock without a joint_power acknowledgement while RUNNING -> abort
    safe_retraction_deg: 45.0   # retraction of the safe hold gait on abort (amplitudes 0); assumption
    air_altitude: 10.0          # m, odom position.z in air phases (display only; z >= 0 means air)
    surface_depth: 0.05         # m, depth of water phases without a depth (z < 0 means water)
    generator_node: kinematics_generator
    actuator_status_suffix: ": actuator"  # /diagnostics statuses of a driver (mock_actuator: "<node>: actuator")
    actuator_timeout: 5.0       # s wall clock: abort when a driver that reported goes silent on /diagnostics
    use_sim_time: true
