# Detection rate against range, with strong flares: a head-on intruder against the sky from
# about 4.6 km to 0.5 km, the low evening sun 25° right of the nose (its ghosts in the right
# camera), a few cumulus. Flat ground, no DTM. 2 frames per second keep it short for the tests.
name: detection_range_flares
description: head-on against the sky from 4.6 km, low sun ahead right, heavy flares, few clouds
seed: 21
duration_s: 36
frame_rate_hz: 2
start_utc: 2022-08-25T17:05:00Z
start: {lat_deg: 46.95, lon_deg: 7.60, alt_m: 2200}
ownship: {speed_mps: 60, heading_deg: 255}
intruders:
  - {id: A, geometry: head_on, bearing_deg: 12, elevation_deg: 1.0, t_cpa_s: 40, miss_distance_m: 60,
     miss_direction_deg: 0, speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.15, base_alt_m: 3500}
  flare: {strength: 2.0}
