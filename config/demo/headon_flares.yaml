# The `make demo` encounter: a light aircraft head-on from slightly right, against the sky, with
# the low evening sun in the right camera throwing a chain of lens-flare ghosts across the frame.
# Clear sky, flat ground, no DTM (the demo needs no data beyond the repository). Rendered for the right
# camera only, at 1024x768, so that it renders in well under a minute on a laptop.
name: demo_headon_flares
description: head-on from slightly right against the sky, sun in the right camera (lens flares)
seed: 2026
duration_s: 25
frame_rate_hz: 10
start_utc: 2022-08-25T17:05:00Z
start: {lat_deg: 46.95, lon_deg: 7.60, alt_m: 2200}
ownship: {speed_mps: 60, heading_deg: 212}
intruders:
  - {id: A, geometry: head_on, bearing_deg: 14, elevation_deg: 1.5, t_cpa_s: 24, miss_distance_m: 60,
     miss_direction_deg: 0, speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 3200}
  flare: {strength: 2.0}
