# Table I, Scenario F: crossing from the left against the sky, slower intruder (glider).
name: F_crossing_sky
description: crossing from the left (bearing -30 deg), sky background, glider
seed: 106
duration_s: 45
frame_rate_hz: 10
start_utc: 2022-08-25T11:00:00Z
start: {lat_deg: 47.25, lon_deg: 8.70, alt_m: 1200}
ownship: {speed_mps: 55, heading_deg: 20}
intruders:
  - {id: A, geometry: crossing, bearing_deg: -30, elevation_deg: 3, t_cpa_s: 44, miss_distance_m: 150,
     miss_direction_deg: 20, speed_mps: 38, wingspan_m: 15, shape: glider, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 70000
  clouds: {cover: 0.2, base_alt_m: 2400}
  flare: {strength: 1.0}
