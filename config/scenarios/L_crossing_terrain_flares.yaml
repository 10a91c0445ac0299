# Paper's additional Scenario L: crossing against terrain in level flight with heavy lens flares
# (sun in the right camera's field of view).
name: L_crossing_terrain_flares
description: crossing from the left, terrain background, level, heavy flares
seed: 111
duration_s: 45
frame_rate_hz: 10
start_utc: 2022-08-25T16:45:00Z
start: {lat_deg: 46.95, lon_deg: 7.70, alt_m: 2300}
ownship: {speed_mps: 60, heading_deg: 245}
intruders:
  - {id: A, geometry: crossing, bearing_deg: -50, elevation_deg: -3.5, t_cpa_s: 43, miss_distance_m: 120,
     miss_direction_deg: 180, speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 3500}
  flare: {strength: 2.0}
