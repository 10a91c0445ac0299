# Lens flare evaluation: low morning sun in the right camera, heading corrections (banking).
name: fe1_morning_low_sun
description: morning sun east at ~14 deg elevation in the right camera; heading corrections
seed: 501
duration_s: 40
frame_rate_hz: 2
start_utc: 2022-08-25T06:10:00Z
start: {lat_deg: 47.05, lon_deg: 7.40, alt_m: 2200}
ownship:
  speed_mps: 60
  heading_deg: 70
  manoeuvres:
    - {type: heading_change, at_s: 4, delta_deg: 5}
    - {type: heading_change, at_s: 14, delta_deg: -8}
    - {type: heading_change, at_s: 26, delta_deg: 6}
intruders:
  - {id: A, geometry: crossing, bearing_deg: 30, elevation_deg: 1.0, t_cpa_s: 35, miss_distance_m: 100,
     miss_direction_deg: 0, speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  ground_alt_m: 500
  visibility_m: 50000
  clouds: {cover: 0.1, base_alt_m: 3200}
  flare: {strength: 1.8}
