# Offshore oil platform: fly from a remote rig, dive to inspect pipework and joints (paper, sec. I).
# Operational assumptions: docs/missions.md.
mission:
  name: oil_platform
  description: >
    Fly 15 km from a host rig to an unmanned satellite platform, inspect four risers/pipe runs under
    water (4 min each at 0.8 m/s, to about 30 m) with 60 s surface pauses to uplink images, fly back.
  phases:
    - {name: take_off, medium: air, speed: 12.0, duration: 10.0}
    - {name: transit_out, medium: air, speed: 19.0, distance: 15000.0}
    - {name: plunge, medium: water, speed: 0.8, duration: 5.0, depth: 2.0}
    - repeat: 4
      phases:
        - {name: pipe_inspection, medium: water, speed: 0.8, duration: 240.0, depth: 30.0}
        - name: surface_uplink
          medium: water
          speed: 0.0
          duration: 60.0
          gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}
    - {name: take_off_water, medium: air, speed: 10.0, duration: 8.0}
    - {name: transit_back, medium: air, speed: 19.0, distance: 15000.0}
    - {name: land, medium: air, speed: 12.0, duration: 10.0}
