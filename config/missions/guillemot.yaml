# Common guillemot foraging trip: the paper's validation case, rebuilt from published data because
# the paper's Table 2 is not available. Every number's source or assumption: docs/missions.md.
mission:
  name: guillemot
  description: >
    Colony ledge to a foraging ground 30 km out at sea and back (the paper's authors: "up to 30 km
    out to sea"), cruising at the paper's 19.1 m/s; a bout of six dives of 62.9 s at 1.5 m/s to
    about 40 m with 30 s surface pauses.
  phases:
    - {name: take_off, medium: air, speed: 15.0, duration: 10.0}
    - {name: cruise_out, medium: air, speed: 19.1, distance: 30000.0}
    # air -> water: speed drops to the swimming speed, the water gait (retraction set) takes over
    - {name: plunge, medium: water, speed: 1.5, duration: 5.0, depth: 2.0}
    - repeat: 6
      phases:
        - {name: dive, medium: water, speed: 1.5, duration: 62.9, depth: 40.0}
        - name: surface_rest
          medium: water
          speed: 0.0
          duration: 30.0
          gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}
    # water -> air: running take-off along the surface, modelled as slow level flight
    - {name: take_off_water, medium: air, speed: 10.0, duration: 8.0}
    - {name: cruise_back, medium: air, speed: 19.1, distance: 30000.0}
    - {name: land, medium: air, speed: 12.0, duration: 10.0}
