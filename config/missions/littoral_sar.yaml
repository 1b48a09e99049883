# Littoral search and rescue (paper, sec. V). Operational assumptions: docs/missions.md.
mission:
  name: littoral_sar
  description: >
    Launched from a lifeboat station: 8 km dash to the search area, 15 min aerial lawnmower search at
    14 m/s, plunge and three short shallow underwater searches (3 min at 1.2 m/s to about 10 m) with
    20 s surface pauses, take off and return.
  phases:
    - {name: take_off, medium: air, speed: 12.0, duration: 10.0}
    - {name: dash_out, medium: air, speed: 20.0, distance: 8000.0}
    - {name: aerial_search, medium: air, speed: 14.0, duration: 900.0}
    - {name: plunge, medium: water, speed: 1.2, duration: 5.0, depth: 2.0}
    - repeat: 3
      phases:
        - {name: underwater_search, medium: water, speed: 1.2, duration: 180.0, depth: 10.0}
        - name: surface_look
          medium: water
          speed: 0.0
          duration: 20.0
          gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}
    - {name: take_off_water, medium: air, speed: 10.0, duration: 8.0}
    - {name: return, medium: air, speed: 19.0, distance: 8000.0}
    - {name: land, medium: air, speed: 12.0, duration: 10.0}
