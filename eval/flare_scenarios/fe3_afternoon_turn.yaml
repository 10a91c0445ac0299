# Lens flare evaluation: afternoon sun, a sustained turn so that the chain sweeps with the bank.
name: fe3_afternoon_turn
description: afternoon sun west-south-west at ~26 deg; a 15 s left turn over the Swiss DEM
seed: 503
duration_s: 40
frame_rate_hz: 2
start_utc: 2022-08-25T15:45:00Z
start: {lat_deg: 46.95, lon_deg: 7.60, alt_m: 2300}
ownship:
  speed_mps: 60
  heading_deg: 235
  manoeuvres:
    - {type: turn, at_s: 8, rate_deg_s: -1.5, duration_s: 15}
    - {type: heading_change, at_s: 30, delta_deg: 6}
intruders:
  - {id: A, geometry: crossing, bearing_deg: -35, elevation_deg: -3.0, t_cpa_s: 36, miss_distance_m: 120,
     miss_direction_deg: 180, speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 3500}
  flare: {strength: 1.6}
