# Table I, Scenario B: head-on against the sky, slightly offset to the left, broken cumulus.
name: B_headon_sky
description: head-on, sky background, level, clouds behind the intruder, no flares
seed: 102
duration_s: 30
frame_rate_hz: 10
start_utc: 2022-08-25T10:15:00Z
start: {lat_deg: 47.20, lon_deg: 8.30, alt_m: 1300}
ownship: {speed_mps: 62, heading_deg: 330}
intruders:
  - {id: A, geometry: head_on, bearing_deg: -8, elevation_deg: 3.5, t_cpa_s: 27, miss_distance_m: 120,
     miss_direction_deg: -60, speed_mps: 50, wingspan_m: 10, shape: high_wing, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 50000
  clouds: {cover: 0.35, base_alt_m: 2600}
  flare: {strength: 1.0}
