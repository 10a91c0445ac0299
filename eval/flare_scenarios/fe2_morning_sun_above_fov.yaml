# Lens flare evaluation: the sun above the field of view (ghosts without the sun in the image).
name: fe2_morning_sun_above_fov
description: morning sun ~23 deg high, just above the right camera's field of view; turbulence
seed: 502
duration_s: 40
frame_rate_hz: 2
start_utc: 2022-08-25T07:00:00Z
start: {lat_deg: 46.90, lon_deg: 7.20, alt_m: 2400}
ownship:
  speed_mps: 60
  heading_deg: 80
  turbulence_deg: 0.5
intruders:
  - {id: A, geometry: head_on, bearing_deg: 20, elevation_deg: -1.0, t_cpa_s: 30, miss_distance_m: 80,
     miss_direction_deg: 180, speed_mps: 55, wingspan_m: 11, shape: high_wing, appearance: dark}
environment:
  ground_alt_m: 500
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 3500}
  flare: {strength: 2.0}
