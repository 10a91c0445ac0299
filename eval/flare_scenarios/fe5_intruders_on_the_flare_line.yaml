# Lens flare evaluation: sunlit intruders inside the lens flare window. The evening sun (azimuth
# ~275 deg, elevation ~9.5 deg) sits 25 deg right of the nose, on the right camera's axis and
# ~12 deg above it, so the flare line runs nearly vertically through the image centre; two
# bright intruders on collision courses hold relative bearings of 25 and 26 deg, inside the
# window, below the sun. Small heading corrections turn the line about the centre while they
# shift the intruders sideways: ghosts move with the line, aircraft do not. None of them may be
# declared a flare (the `intruder_declared_flare` count of `aotrack eval flare`).
name: fe5_intruders_on_the_flare_line
description: evening sun on the right camera's axis; two sunlit intruders inside the flare window
seed: 505
duration_s: 30
frame_rate_hz: 2
start_utc: 2022-08-25T17:20:00Z
start: {lat_deg: 46.85, lon_deg: 7.90, alt_m: 2000}
ownship:
  speed_mps: 60
  heading_deg: 250
  manoeuvres:
    - {type: heading_change, at_s: 8, delta_deg: 3}
    - {type: heading_change, at_s: 16, delta_deg: -5}
    - {type: heading_change, at_s: 24, delta_deg: 3}
intruders:
  - {id: A, geometry: crossing, bearing_deg: 25, elevation_deg: -1.0, t_cpa_s: 45, miss_distance_m: 200,
     miss_direction_deg: 0, speed_mps: 60, wingspan_m: 15, shape: glider, appearance: bright}
  - {id: B, geometry: crossing, bearing_deg: 26, elevation_deg: 1.5, t_cpa_s: 40, miss_distance_m: 250,
     miss_direction_deg: 0, speed_mps: 50, wingspan_m: 11, shape: low_wing, appearance: bright}
environment:
  ground_alt_m: 450
  visibility_m: 50000
  flare: {strength: 1.8}
