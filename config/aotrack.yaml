# aotrack daemon configuration (aotrack run --config config/aotrack.yaml).
# Every key is checked: an unknown key or a value outside its range stops start-up with the
# file, line, key and allowed range. Keys marked "tunable" are re-read on SIGHUP.

# The cameras: an id and a camera file (model and mount, see docs/sequence-format.md). With a
# replay source, each id must be a camera of the sequence.
cameras:
  - id: nose
    file: cameras/nose_pod_8mp.yaml

# Frame source, overridden by --source: replay:DIR | v4l2:/dev/videoN | aravis:NAME.
# speed (replay only): realtime | max | a factor such as 2.
# source: replay:out/demo-sequence
speed: realtime

# Live camera settings (v4l2: and aravis: sources; replay ignores them).
camera_source:
  width: 0                  # 0: the camera model's size (frames must match the model)
  height: 0
  roi_x: 0                  # Aravis: region-of-interest offset on the sensor [px]
  roi_y: 0
  pixel_format: auto        # V4L2: auto | GREY | Y16 | YUYV | MJPG; Aravis: auto | Mono8 | Mono16
  frame_rate_hz: 10
  exposure_us: 0            # 0: leave the camera's setting
  # gain_db: 6              # unset: leave the camera's setting
  buffers: 4
  reconnect_ms: 1000        # retry interval after the camera went away
  packet_size: 1400         # GigE Vision packet size [bytes]; 0: negotiate
  fake_interface: false     # Aravis: also list the in-process Fake camera (Fake_1), for testing

pipeline:
  threads: 2                # TBB workers for the stages (the capture thread is extra)
  max_in_flight: 2          # frames inside the stages at once
  input_queue_capacity: 4   # frames waiting to enter; beyond it the drop policy applies
  deadline_ms: 100          # per frame from its capture time: one frame period at 10 Hz
  degrade_slack_ms: 25      # skip differencing when less than this is left at the detectors
  drop_policy: drop_oldest  # drop_oldest (freshest data wins) | drop_newest

# Live meta (ignored for replay, whose nav.csv and attitude.csv are replayed beside the frames).
meta:
  bind_address: 127.0.0.1
  # nmea_udp_port: 10110    # NMEA 0183 GGA/RMC datagrams
  # attitude_udp_port: 10111  # JSON attitude datagrams (capture/attitude_datagram.h)
  max_age_s: 1.0            # older meta is stale -> image-only flare direction (read at start)
  max_time_offset_s: 3.0    # a sample stamped further from its arrival is rejected (clock fault)

# dtm: ../../shared/data/dem/switzerland_elev_1km_robinson.tif
lens_flare_filter: true     # tunable
differencing: true          # tunable

outputs:
  tracks_file: "-"          # JSON lines (docs/tracks-format.md); "-" = stdout
  # tracks_udp: 127.0.0.1:5005
  # preview_dir: out/preview
  preview_every_n: 10       # tunable

status:
  enabled: true
  bind_address: 127.0.0.1   # metrics and status stay on the aircraft's own host by default
  port: 8078                # the live page: http://127.0.0.1:8078/ (docs/live-view.md)
  preview_fps: 4            # the page's annotated previews per camera and second; 0 = none
  preview_width: 800        # [px]
  preview_jpeg_quality: 75

log_level: info             # tunable: trace | debug | info | warn | error

# Every algorithm parameter (need a restart): flare:, detectors: {morphological:, differencing:},
# fusion:, tracking:. Left out, each keeps its default; docs/configuration.md lists every key with
# its default, and `aotrack config check FILE` prints the values in effect. For example:
# detectors:
#   morphological:
#     close_element: {shape: line_pair, width_px: 15, height_px: 15}
# tracking:
#   lifecycle: {confirm_m: 5, confirm_n: 7}
