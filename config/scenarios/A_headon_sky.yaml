# Table I, Scenario A: head-on encounter against the sky, level flight, sun behind (no flares).
name: A_headon_sky
description: head-on, sky background, level, no flares
seed: 101
duration_s: 35
frame_rate_hz: 10
start_utc: 2022-08-25T09:30:00Z
start: {lat_deg: 47.30, lon_deg: 8.60, alt_m: 1100}
ownship: {speed_mps: 60, heading_deg: 300}
intruders:
  - {id: A, geometry: head_on, elevation_deg: 2.5, t_cpa_s: 32, miss_distance_m: 60, miss_direction_deg: 0,
     speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.15, base_alt_m: 2800}
  flare: {strength: 1.0}
