# Table I, Scenario D: head-on against terrain with a bright sunlit intruder and scattered clouds.
name: D_headon_terrain
description: head-on, terrain background, level, sunlit (bright) intruder, low contrast
seed: 104
duration_s: 25
frame_rate_hz: 10
start_utc: 2022-08-25T09:45:00Z
start: {lat_deg: 46.95, lon_deg: 7.30, alt_m: 2100}
ownship: {speed_mps: 58, heading_deg: 320}
intruders:
  - {id: A, geometry: head_on, bearing_deg: 5, elevation_deg: -5, t_cpa_s: 24, miss_distance_m: 150,
     miss_direction_deg: 150, speed_mps: 60, wingspan_m: 12, shape: low_wing, appearance: bright}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 45000
  clouds: {cover: 0.25, base_alt_m: 3200}
  flare: {strength: 1.0}
