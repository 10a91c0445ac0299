# A short head-on encounter for the end-to-end tests: the intruder starts about 1 km out and
# passes 40 m above at t = 8 s; the tests render the first 5 s (51 frames at 10 Hz, both ends included).
name: short_headon
description: short head-on against the sky, level flight, sun behind (integration tests)
seed: 7
duration_s: 5
frame_rate_hz: 10
start_utc: 2022-08-25T09:30:00Z
start: {lat_deg: 47.30, lon_deg: 8.60, alt_m: 1100}
ownship: {speed_mps: 60, heading_deg: 300}
intruders:
  - {id: A, geometry: head_on, elevation_deg: 2.0, t_cpa_s: 8, miss_distance_m: 40, miss_direction_deg: 0,
     speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 2800}
  flare: {strength: 1.0}
