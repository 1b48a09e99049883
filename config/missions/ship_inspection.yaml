# Maritime counter-terrorism: a boarding crew launches the vehicle to inspect a cargo ship from the
# air and under water (paper, sec. I). Operational assumptions: docs/missions.md.
mission:
  name: ship_inspection
  description: >
    Launched from a boarding boat 2 km from a 200 m cargo ship: transit, 5 min aerial survey
    circling the ship near minimum-power speed, plunge, swim both sides of the hull and back along
    the keel (600 m at 1.0 m/s) with one surface pause, take off and return to the boat.
  phases:
    - {name: take_off, medium: air, speed: 12.0, duration: 10.0}
    - {name: transit_out, medium: air, speed: 17.0, distance: 2000.0}
    - {name: aerial_survey, medium: air, speed: 12.0, duration: 300.0}
    - {name: plunge, medium: water, speed: 1.0, duration: 5.0, depth: 2.0}
    - repeat: 2
      phases:
        - {name: hull_inspection, medium: water, speed: 1.0, distance: 300.0, depth: 8.0}
        - name: surface_report
          medium: water
          speed: 0.0
          duration: 20.0
          gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}
    - {name: take_off_water, medium: air, speed: 10.0, duration: 8.0}
    - {name: transit_back, medium: air, speed: 17.0, distance: 2000.0}
    - {name: land, medium: air, speed: 12.0, duration: 10.0}
