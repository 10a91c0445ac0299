# Table I, Scenario K: crossing from the left against terrain while the ownship flies a gentle turn.
name: K_crossing_terrain
description: crossing from the left, terrain background, gentle left turn and a short climb
seed: 110
duration_s: 35
frame_rate_hz: 10
start_utc: 2022-08-25T10:30:00Z
start: {lat_deg: 46.85, lon_deg: 7.20, alt_m: 2200}
ownship:
  speed_mps: 60
  heading_deg: 10
  manoeuvres:
    - {type: turn, at_s: 5, rate_deg_s: -1.0, duration_s: 10}
    - {type: climb, at_s: 18, vs_mps: 2.5, duration_s: 8}
intruders:
  - {id: A, geometry: crossing, bearing_deg: -35, elevation_deg: -4, t_cpa_s: 33, miss_distance_m: 120,
     miss_direction_deg: 200, speed_mps: 50, wingspan_m: 10, shape: low_wing, appearance: dark}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 55000
  clouds: {cover: 0.2, base_alt_m: 3600}
  flare: {strength: 1.0}
