# Table I, Scenario C: head-on against terrain (intruder below the horizon), Swiss Plateau DEM.
name: C_headon_terrain
description: head-on, terrain background, level, sun behind
seed: 103
duration_s: 25
frame_rate_hz: 10
start_utc: 2022-08-25T09:30:00Z
start: {lat_deg: 47.05, lon_deg: 7.60, alt_m: 1900}
ownship: {speed_mps: 60, heading_deg: 280}
intruders:
  - {id: A, geometry: head_on, elevation_deg: -4, t_cpa_s: 23, miss_distance_m: 80, miss_direction_deg: 180,
     speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 3000}
  flare: {strength: 1.0}
