# Lens flare evaluation: low evening sun with clouds near the chain, climb and heading changes.
name: fe4_evening_low_sun_clouds
description: evening sun west at ~10 deg; climb and heading changes; broken clouds
seed: 504
duration_s: 40
frame_rate_hz: 2
start_utc: 2022-08-25T17:20:00Z
start: {lat_deg: 46.85, lon_deg: 7.90, alt_m: 2000}
ownship:
  speed_mps: 60
  heading_deg: 250
  manoeuvres:
    - {type: climb, at_s: 5, vs_mps: 3.0, duration_s: 12}
    - {type: heading_change, at_s: 20, delta_deg: -6}
    - {type: heading_change, at_s: 31, delta_deg: 9}
intruders:
  - {id: A, geometry: crossing, bearing_deg: 40, elevation_deg: 0.5, t_cpa_s: 38, miss_distance_m: 150,
     miss_direction_deg: 0, speed_mps: 60, wingspan_m: 15, shape: glider, appearance: bright}
environment:
  ground_alt_m: 450
  visibility_m: 40000
  clouds: {cover: 0.35, base_alt_m: 2600}
  flare: {strength: 1.8}
