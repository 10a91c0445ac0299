# Table I, Scenario I: crossing from the right against terrain, level, sun behind.
name: I_crossing_terrain
description: crossing from the right, terrain background, level, no flares
seed: 109
duration_s: 30
frame_rate_hz: 10
start_utc: 2022-08-25T09:30:00Z
start: {lat_deg: 46.90, lon_deg: 7.50, alt_m: 2000}
ownship: {speed_mps: 60, heading_deg: 290}
intruders:
  - {id: A, geometry: crossing, bearing_deg: 45, elevation_deg: -5, t_cpa_s: 28, miss_distance_m: 100,
     miss_direction_deg: 180, speed_mps: 55, wingspan_m: 11, shape: high_wing, appearance: dark}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.1, base_alt_m: 3500}
  flare: {strength: 1.0}
