# The issue-9 daemon benchmark (docs/results.md, "8 MP in real time"): config/aotrack.yaml with
# the benchmark's 150 ms latency budget as the per-frame deadline and the HTTP status off.
#   aotrack run --config bench/daemon-8mp.yaml --source replay:SEQ --speed realtime [--camera right]
cameras:
  - id: nose
    file: ../config/cameras/nose_pod_8mp.yaml
speed: realtime
pipeline:
  threads: 2
  max_in_flight: 1          # measured: fewer misses than 2 at 8 MP (stages already use both cores)
  input_queue_capacity: 4
  deadline_ms: 150
  degrade_slack_ms: 25
  drop_policy: drop_oldest
lens_flare_filter: true
differencing: true
status:
  enabled: false
log_level: warn
