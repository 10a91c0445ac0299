# Table I, Scenario H: crossing against terrain with strong lens flares while the pilot makes
# several small heading corrections (bank transitions move the flare line): the case that made the
# most false tracks in the paper (18 without the lens-flare filter).
name: H_crossing_terrain_heading_corrections
description: crossing from the left, terrain background, sun in the right camera, small heading corrections
seed: 108
duration_s: 30
frame_rate_hz: 10
start_utc: 2022-08-25T16:45:00Z
start: {lat_deg: 47.00, lon_deg: 7.80, alt_m: 2300}
ownship:
  speed_mps: 60
  heading_deg: 243
  roll_rate_deg_s: 8
  max_bank_deg: 15
  manoeuvres:
    - {type: heading_change, at_s: 3, delta_deg: 4}
    - {type: heading_change, at_s: 9, delta_deg: -6}
    - {type: heading_change, at_s: 15, delta_deg: 5}
    - {type: heading_change, at_s: 21, delta_deg: -4}
    - {type: heading_change, at_s: 26, delta_deg: 3}
intruders:
  - {id: A, geometry: crossing, bearing_deg: -40, elevation_deg: -4, t_cpa_s: 29, miss_distance_m: 120,
     miss_direction_deg: 180, speed_mps: 55, wingspan_m: 11, shape: low_wing, appearance: dark}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 60000
  clouds: {cover: 0.0, base_alt_m: 3500}
  flare: {strength: 1.6}
