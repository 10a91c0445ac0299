id: nose_pod_8mp
description: "8 MP forward camera, 16 mm lens, 59.1 x 46.0 deg (nose pod default, uncalibrated)"
intrinsics:
  width: 3296
  height: 2472
  fx: 2909.0909
  fy: 2909.0909
  cx: 1647.5
  cy: 1235.5
  distortion: {k1: 0, k2: 0, p1: 0, p2: 0, k3: 0}
mount_deg: {roll: 0, pitch: 0, yaw: 0}
