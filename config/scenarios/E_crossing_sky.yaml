# Table I, Scenario E: crossing from the right against the sky, long encounter.
name: E_crossing_sky
description: crossing from the right (bearing 50 deg), sky background, level
seed: 105
duration_s: 45
frame_rate_hz: 10
start_utc: 2022-08-25T09:30:00Z
start: {lat_deg: 47.35, lon_deg: 8.90, alt_m: 1000}
ownship: {speed_mps: 60, heading_deg: 250}
intruders:
  - {id: A, geometry: crossing, bearing_deg: 50, elevation_deg: 2, t_cpa_s: 42, miss_distance_m: 100,
     miss_direction_deg: 0, speed_mps: 60, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.1, base_alt_m: 2500}
  flare: {strength: 1.0}
