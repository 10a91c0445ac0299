format_version: 1
name: seed
start_utc: 2022-08-25T14:27:28Z
cameras:
  - id: left
    intrinsics: {width: 640, height: 480, hfov_deg: 60}
    mount_deg: {roll: 0, pitch: 2, yaw: -25}
    frames: {type: images, path: cameras/left, pattern: "f{index:04}.png"}
  - id: right
    intrinsics: {width: 640, height: 480, fx: 500, cx: 320.5, distortion: {k1: -0.1}}
    mount_deg: {yaw: 25}
    frames: {type: video, path: cameras/right.mkv}
nav: {altitude_reference: msl, max_gap_s: 2.5}
attitude: {file: att.csv}
truth: {ownship: truth/ownship.csv}
