# The real G1000 flight (Cirrus SR22T, LSZC -> Lausanne, 2022-08-25) at 15:00 UTC in cruise at
# about 2070 m, heading ~230 deg with the sun nearly ahead (azimuth ~245, elevation ~36 deg, above
# the cameras' field of view, so only faint ghosts within 15 deg outside it), over the Swiss DEM,
# with two synthetic intruders. Import the log first:
#   aotrack import g1000 ../shared/data/flight_logs/g1000_sr22t_log_220825_142831_LSZC.csv --out build/g1000_lszc
name: G1000_swiss_real_trajectory
description: real G1000 trajectory and attitude over the Swiss DEM, synthetic head-on and crossing intruders
seed: 200
duration_s: 40
frame_rate_hz: 10
ownship:
  log: {sequence: ../../build/g1000_lszc, start_offset_s: 1889}
intruders:
  - {id: A, geometry: head_on, bearing_deg: 3, elevation_deg: -2, t_cpa_s: 38, miss_distance_m: 100,
     miss_direction_deg: 180, speed_mps: 60, wingspan_m: 11, shape: low_wing, appearance: dark}
  - {id: B, geometry: crossing, bearing_deg: 40, elevation_deg: 1, t_cpa_s: 45, miss_distance_m: 200,
     miss_direction_deg: 0, speed_mps: 55, wingspan_m: 15, shape: glider, appearance: bright}
environment:
  dtm: ../../../shared/data/dem/switzerland_elev_1km_robinson.tif
  ground_alt_m: 450
  visibility_m: 70000
  clouds: {cover: 0.2, base_alt_m: 3500}
  flare: {strength: 1.5, outside_fov_deg: 20}
