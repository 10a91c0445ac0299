# Paper's additional Scenario M: head-on against terrain in level flight with heavy lens flares;
# the intruder comes from slightly right, close to the ghost chain of the right camera.
name: M_headon_terrain_flares
description: head-on, terrain background, level, heavy flares, intruder near the flare line
seed: 112
duration_s: 25
frame_rate_hz: 10
start_utc: 2022-08-25T17:05:00Z
start: {lat_deg: 46.95, lon_deg: 7.60, alt_m: 2200}
ownship: {speed_mps: 60, heading_deg: 255}
intruders:
  - {id: A, geometry: head_on, bearing_deg: 12, elevation_deg: -3, t_cpa_s: 24, miss_distance_m: 90,
     miss_direction_deg: 180, speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 3500}
  flare: {strength: 2.0}
