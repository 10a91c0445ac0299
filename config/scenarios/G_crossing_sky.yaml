# Table I, Scenario G: crossing from the right against the sky, faster intruder, haze.
name: G_crossing_sky
description: crossing from the right (bearing 35 deg), sky background, hazy
seed: 107
duration_s: 25
frame_rate_hz: 10
start_utc: 2022-08-25T09:30:00Z
start: {lat_deg: 47.40, lon_deg: 8.40, alt_m: 900}
ownship: {speed_mps: 60, heading_deg: 270}
intruders:
  - {id: A, geometry: crossing, bearing_deg: 35, elevation_deg: 1.5, t_cpa_s: 23, miss_distance_m: 80,
     miss_direction_deg: 30, speed_mps: 70, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 35000
  clouds: {cover: 0.0, base_alt_m: 2500}
  flare: {strength: 1.0}
