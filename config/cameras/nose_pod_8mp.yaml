# Default camera: one of the two forward cameras of a sensor nose pod like the paper's
# (Nussberger et al.: a DA-42 nose pod with two 8-megapixel cameras looking forward, left and
# right, with overlapping fields of view). The paper gives no lens data; these numbers are a
# plausible, documented choice, not a calibration: replace them with your own
# (cv::calibrateCamera) before flying.
#
#   sensor   3296 x 2472 px at 5.5 um (an 8 MP 4/3" CCD such as the KAI-08050): 18.13 x 13.60 mm
#   lens     16 mm  ->  fx = fy = 16 mm / 5.5 um = 2909.09 px
#   FOV      HFOV = 2 atan(1648 / 2909.09) = 59.1 deg, VFOV = 2 atan(1236 / 2909.09) = 46.0 deg,
#            0.34 mrad per pixel at the centre
#   centre   principal point at the image centre ((w - 1) / 2, (h - 1) / 2)
#   distortion none (an ideal pinhole); a real 16 mm lens has some barrel distortion (k1 < 0)
#
# Mount: straight ahead. For the two-camera pod, give each camera its own mount in
# sequence.yaml (mount_deg overrides the file's), e.g. yaw -25 and +25 deg: the two 59.1 deg
# fields then overlap by 9.1 deg around the nose and together cover 109 deg.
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
