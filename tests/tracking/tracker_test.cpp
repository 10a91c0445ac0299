#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "scene.h"
#include "tracking/bearing.h"
#include "tracking/tracker.h"

namespace aotrack::tracking {
namespace {

using test::detection_at;
using test::frame_input;
using test::kFrameNs;
using test::kT0;
using test::make_camera;
using test::meta_at;
using test::ownship_at;
using test::pixel_of;

TrackingConfig small_config() {
  TrackingConfig c;
  c.lifecycle.confirm_m = 3;
  c.lifecycle.confirm_n = 5;
  c.lifecycle.tentative_max_misses = 2;
  c.lifecycle.coast_max_s = 0.45;
  return c;
}

struct Script {
  core::CameraModel cam = make_camera();
  Eigen::Vector3d target = ned_from_azel(core::deg2rad(5.0), core::deg2rad(2.0));
  // Frame k of a level ownship; the target is detected when `seen`.
  TrackerInput frame(int k, bool seen) const {
    const core::FrameMeta m = meta_at(kT0 + k * kFrameNs, {}, ownship_at(0.1 * k));
    std::vector<core::Detection> d;
    if (seen) d.push_back(detection_at(cam, pixel_of(cam, m, target)));
    return frame_input(k, m, cam, d);
  }
};

const TrackReport* find(const TrackerOutput& o, std::int64_t id) {
  for (const auto& t : o.tracks) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

TEST(Tracker, TentativeConfirmedCoastingDeleted) {
  Tracker tracker(small_config());
  Script s;
  std::vector<TrackerOutput> out;
  // Hits at 0, 1, miss at 2, hit at 3 -> 3 of the last 4 frames: confirmed at frame 3.
  const bool seen[] = {true, true, false, true, true, false, false, false, false, false, false};
  for (int k = 0; k < 11; ++k) {
    auto r = tracker.process(s.frame(k, seen[k]));
    ASSERT_TRUE(r.ok()) << r.error().message;
    out.push_back(*r);
  }
  ASSERT_EQ(out[0].tracks.size(), 1u);
  const std::int64_t id = out[0].tracks[0].id;
  EXPECT_EQ(find(out[0], id)->status, TrackStatus::kTentative);
  EXPECT_EQ(find(out[2], id)->status, TrackStatus::kTentative);
  EXPECT_FALSE(find(out[2], id)->valid);
  EXPECT_EQ(find(out[3], id)->status, TrackStatus::kConfirmed);
  EXPECT_TRUE(find(out[3], id)->valid);
  EXPECT_TRUE(find(out[3], id)->pixel_measured);
  // Misses from frame 5: coasting, still valid, pixel predicted.
  EXPECT_EQ(find(out[5], id)->status, TrackStatus::kCoasting);
  EXPECT_TRUE(find(out[5], id)->valid);
  EXPECT_FALSE(find(out[5], id)->pixel_measured);
  ASSERT_TRUE(find(out[5], id)->pixel.has_value());
  EXPECT_LT((*find(out[5], id)->pixel - pixel_of(s.cam, s.frame(5, true).meta, s.target)).norm(),
            0.5);
  // Last hit at frame 4: coasting 0.4 s at frame 8, deleted at frame 9 (0.5 s > 0.45 s), and
  // reported once as deleted.
  EXPECT_EQ(find(out[8], id)->status, TrackStatus::kCoasting);
  EXPECT_EQ(find(out[9], id)->status, TrackStatus::kDeleted);
  EXPECT_EQ(find(out[10], id), nullptr);
  EXPECT_EQ(find(out[4], id)->hits, 4);
}

TEST(Tracker, TentativeTrackDiesAfterConsecutiveMisses) {
  Tracker tracker(small_config());
  Script s;
  ASSERT_TRUE(tracker.process(s.frame(0, true)).ok());
  auto r1 = tracker.process(s.frame(1, false));
  ASSERT_TRUE(r1.ok());
  EXPECT_EQ(r1->tracks.at(0).status, TrackStatus::kTentative);
  auto r2 = tracker.process(s.frame(2, false));
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r2->tracks.at(0).status, TrackStatus::kDeleted);
  EXPECT_EQ(r2->stats.deleted_tracks, 1);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, TwoTargetsKeepTheirIdsAndTimeMustIncrease) {
  Tracker tracker(small_config());
  Script s;
  const Eigen::Vector3d other = ned_from_azel(core::deg2rad(-4.0), core::deg2rad(0.5));
  std::int64_t id_a = -1, id_b = -1;
  for (int k = 0; k < 20; ++k) {
    TrackerInput in = s.frame(k, true);
    // The second target moves 0.3 deg/s in azimuth.
    const Eigen::Vector3d b = ned_from_azel(core::deg2rad(-4.0 + 0.03 * k), core::deg2rad(0.5));
    in.cameras[0].detections.push_back(detection_at(s.cam, pixel_of(s.cam, in.meta, b)));
    (void)other;
    auto r = tracker.process(in);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->tracks.size(), 2u) << "frame " << k;
    for (const auto& t : r->tracks) {
      const bool is_a = angle_between(t.bearing_ned, s.target) < 1e-3;
      if (k == 0) (is_a ? id_a : id_b) = t.id;
      EXPECT_EQ(t.id, is_a ? id_a : id_b);
    }
  }
  EXPECT_NE(id_a, id_b);
  // The moving target's rate is estimated (0.03 deg per 0.1 s = 0.3 deg/s in azimuth).
  auto last = tracker.process(s.frame(20, true));
  ASSERT_TRUE(last.ok());
  const TrackReport* b = find(*last, id_b);
  ASSERT_NE(b, nullptr);
  ASSERT_TRUE(b->azimuth_rate_rps);
  EXPECT_NEAR(core::rad2deg(*b->azimuth_rate_rps), 0.3, 0.05);
  // Same time again: refused, nothing changes.
  const auto before = tracker.tracks().size();
  EXPECT_FALSE(tracker.process(s.frame(20, true)).ok());
  EXPECT_EQ(tracker.tracks().size(), before);
}

TEST(Tracker, FramesWithoutAttitudeUseNoDetectionsWhenTheImageAttitudeIsOff) {
  TrackingConfig c = small_config();
  c.image_attitude.enabled = false;
  Tracker tracker(c);
  Script s;
  TrackerInput in = s.frame(0, true);
  in.meta.attitude_valid = false;
  auto r = tracker.process(in);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->tracks.empty());
  EXPECT_FALSE(r->stats.attitude_valid);
  EXPECT_EQ(r->stats.attitude_source, AttitudeSource::kNone);
}

// The camera's rotation from frame k-1 to k of a yaw of 0.2 deg per frame.
Eigen::Matrix3d pan_since_previous(const core::CameraModel& cam, int k) {
  const auto at = [](int i) {
    return meta_at(kT0 + i * kFrameNs, core::EulerZYX::from_deg(0, 0, 0.2 * i), ownship_at(0.0));
  };
  return test::R_CN(cam, at(k)) * test::R_CN(cam, at(k - 1)).transpose();
}

// That rotation as the differencing registration reports it (0.3 px one sigma).
ImageRotation measured_pan(const core::CameraModel& cam, int k) {
  ImageRotation ir;
  ir.previous_frame_index = k - 1;
  ir.R_current_previous = pan_since_previous(cam, k);
  const double sig = 0.3 / cam.K()(0, 0);
  ir.cov = sig * sig * Eigen::Matrix3d::Identity();
  return ir;
}

// No attitude source, the camera pans 0.2 deg per frame in yaw (the images measure it) and the
// target stands still in the world, so it moves across the image: the stabilised frame holds
// it still, one track is confirmed and its bearing stays where it started.
TEST(Tracker, WithoutAttitudeTheImagesRotationStabilisesTheTrack) {
  Tracker tracker(small_config());
  const core::CameraModel cam = make_camera();
  const Eigen::Vector3d target = ned_from_azel(core::deg2rad(10.0), core::deg2rad(2.0));
  std::optional<Eigen::Vector3d> first_bearing;
  std::int64_t id = -1;
  for (int k = 0; k < 20; ++k) {
    core::FrameMeta m = meta_at(kT0 + k * kFrameNs, core::EulerZYX::from_deg(0, 0, 0.2 * k),
                                ownship_at(0.1 * k));
    const Eigen::Vector2d px = pixel_of(cam, m, target);
    m.attitude_valid = false;
    m.nav_valid = false;
    TrackerInput in = frame_input(k, m, cam, {detection_at(cam, px, 30.0)});
    if (k > 0) in.cameras[0].image_rotation = measured_pan(cam, k);
    auto r = tracker.process(in);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->stats.attitude_source, AttitudeSource::kImage);
    ASSERT_EQ(r->tracks.size(), 1u) << "frame " << k;
    const TrackReport& t = r->tracks[0];
    if (k == 0) {
      id = t.id;
      first_bearing = t.bearing_ned;
    }
    EXPECT_EQ(t.id, id);
    EXPECT_EQ(t.attitude_source, AttitudeSource::kImage);
    EXPECT_LT(angle_between(t.bearing_ned, *first_bearing), 1e-3) << "frame " << k;
    if (k >= 4) {
      EXPECT_TRUE(t.valid) << "frame " << k;
    }
  }
}

// A pan/tilt head keeps the aircraft centred while the scene turns by: fixed in the image, as
// lens dirt would be. With an attitude source the static filter rejects it (it cannot be a
// distant object); from the images' rotation alone it cannot tell, and keeps the track.
TEST(Tracker, ATargetKeptCentredIsNotRejectedAsStaticWithoutAttitude) {
  const core::CameraModel cam = make_camera();
  const Eigen::Vector2d centre(640.0, 480.0);
  auto run = [&](bool with_source) {
    Tracker tracker(small_config());
    TrackerOutput last;
    for (int k = 0; k < 20; ++k) {
      core::FrameMeta m = meta_at(kT0 + k * kFrameNs, core::EulerZYX::from_deg(0, 0, 0.2 * k),
                                  ownship_at(0.1 * k));
      m.attitude_valid = with_source;
      TrackerInput in = frame_input(k, m, cam, {detection_at(cam, centre, 30.0)});
      if (k > 0) in.cameras[0].image_rotation = measured_pan(cam, k);
      auto r = tracker.process(in);
      EXPECT_TRUE(r.ok());
      if (r) last = *r;
    }
    return last;
  };
  const TrackerOutput imu = run(true);
  ASSERT_FALSE(imu.tracks.empty());
  EXPECT_EQ(imu.tracks[0].rejection.reason, RejectReason::kStatic);
  const TrackerOutput image = run(false);
  ASSERT_EQ(image.tracks.size(), 1u);
  EXPECT_EQ(image.tracks[0].rejection.reason, RejectReason::kNone);
  EXPECT_TRUE(image.tracks[0].valid);
}

// The stabilised frame and NED are different frames of reference: when the attitude source
// comes back (or goes away) the tracks restart instead of jumping.
// Without an attitude source a faint track is not confirmed (ImageAttitudeConfig's signal
// test): the detector's threshold-level specks of a clean sky; a strong one is.
TEST(Tracker, WithoutAttitudeOnlyAStrongSignalIsConfirmed) {
  for (const double score : {8.0, 30.0}) {
    Tracker tracker(small_config());
    Script s;
    bool valid = false;
    for (int k = 0; k < 10; ++k) {
      TrackerInput in = s.frame(k, false);
      in.meta.attitude_valid = false;
      core::Detection d = detection_at(s.cam, Eigen::Vector2d(700.0, 400.0), score);
      d.contrast = 10.0;
      in.cameras[0].detections.push_back(d);
      auto r = tracker.process(in);
      ASSERT_TRUE(r.ok());
      for (const auto& t : r->tracks) valid = valid || t.valid;
    }
    EXPECT_EQ(valid, score > 15.0) << "score " << score;
  }
}

TEST(Tracker, ASwitchBetweenImageAndSourceAttitudeRestartsTheTracks) {
  Tracker tracker(small_config());
  Script s;
  std::int64_t image_id = -1;
  for (int k = 0; k < 6; ++k) {
    TrackerInput in = s.frame(k, true);
    in.meta.attitude_valid = false;
    auto r = tracker.process(in);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->tracks.size(), 1u);
    image_id = r->tracks[0].id;
  }
  auto r = tracker.process(s.frame(6, true));
  ASSERT_TRUE(r.ok());
  // The old track is reported once as deleted; a new one starts.
  ASSERT_EQ(r->tracks.size(), 2u);
  EXPECT_EQ(r->tracks[0].id, image_id);
  EXPECT_EQ(r->tracks[0].status, TrackStatus::kDeleted);
  EXPECT_EQ(r->stats.deleted_tracks, 1);
  EXPECT_NE(r->tracks[1].id, image_id);
  EXPECT_EQ(r->tracks[1].attitude_source, AttitudeSource::kImu);
  EXPECT_EQ(r->tracks[1].status, TrackStatus::kTentative);
}

// The attitude source jitters by 0.1 deg while the camera and the target stand still; the images'
// rotation between frames (here exactly none) takes the jitter out of the frame attitude, so the
// track's bearing follows the target instead of the jitter.
TEST(Tracker, TheImagesRotationTakesTheAttitudeJitterOutOfTheBearings) {
  const core::CameraModel cam = make_camera();
  const Eigen::Vector3d target = ned_from_azel(core::deg2rad(5.0), core::deg2rad(2.0));
  auto run = [&](bool aiding, int& aided_frames) {
    TrackingConfig c;
    c.attitude_aiding.enabled = aiding;
    Tracker tracker(c);
    double err2 = 0.0;
    int n = 0;
    aided_frames = 0;
    for (int k = 0; k < 60; ++k) {
      const core::UtcNs t = kT0 + k * kFrameNs;
      const core::FrameMeta truth = meta_at(t, {}, ownship_at(0.0, 0.0));
      // A deterministic +-0.1 deg jitter in pitch and yaw.
      const double j = ((k * 7) % 5 - 2) * 0.05;
      const core::FrameMeta source =
          meta_at(t, core::EulerZYX::from_deg(0.0, j, -j), ownship_at(0.0, 0.0));
      TrackerInput in =
          frame_input(k, source, cam, {detection_at(cam, pixel_of(cam, truth, target))});
      if (k > 0) {
        ImageRotation ir;
        ir.previous_frame_index = k - 1;
        const double s = 0.05 / cam.K()(0, 0);
        ir.cov = s * s * Eigen::Matrix3d::Identity();
        in.cameras[0].image_rotation = ir;
      }
      auto out = tracker.process(in);
      EXPECT_TRUE(out);
      if (!out) return 0.0;
      aided_frames += out->stats.attitude_aided;
      if (k < 20 || out->tracks.empty()) continue;
      const double e =
          std::acos(std::clamp(out->tracks.front().bearing_ned.dot(target), -1.0, 1.0));
      err2 += e * e;
      ++n;
    }
    EXPECT_GT(n, 30);
    return core::rad2deg(std::sqrt(err2 / std::max(n, 1)));
  };
  int aided = 0, unaided = 0;
  const double with = run(true, aided);
  const double without = run(false, unaided);
  std::printf("bearing rms error: %.4f deg aided, %.4f deg from the source alone\n", with, without);
  EXPECT_EQ(aided, 59);
  EXPECT_EQ(unaided, 0);
  EXPECT_LT(with, 0.5 * without);
}

TEST(Tracker, InvalidConfigIsRefusedWithTheKey) {
  TrackingConfig c;
  c.lifecycle.confirm_m = 9;
  c.lifecycle.confirm_n = 5;
  const auto e = c.validate();
  ASSERT_FALSE(e.empty());
  EXPECT_NE(e[0].find("lifecycle.confirm_m"), std::string::npos);
  EXPECT_THROW(Tracker{c}, std::invalid_argument);
}

// Clutter strung together inside the gates (detections jumping 4-6 px from frame to frame around
// a fixed spot, as the differencing detector's parallax residuals on near terrain do) hits 7 of
// 7 frames, but its innovations are far larger than the noise model's: never confirmed. A target
// with the model's pixel noise is confirmed at its fifth hit as before; with the test off the
// clutter is confirmed too.
TEST(Tracker, ClutterWhoseInnovationsDoNotFitTheNoiseModelIsNotConfirmed) {
  const core::CameraModel cam = make_camera();
  const Eigen::Vector3d spot = ned_from_azel(core::deg2rad(5.0), core::deg2rad(-2.0));
  // 4-6 px apart: inside the gates (with the test off it is confirmed), ~5x the noise model's.
  const Eigen::Vector2d jumps[] = {{0, 0},  {5, -3.5}, {-4, 3},  {3.5, 4}, {-5, -2},
                                   {4, -4}, {-3, 5},   {5, 1.5}, {-4, -4}, {2, 5}};
  const LifecycleConfig defaults;
  auto confirmed_frame = [&](double max_mean_nis, bool clutter) {
    TrackingConfig cfg;
    cfg.lifecycle.confirm_max_mean_nis = max_mean_nis;
    Tracker tracker(cfg);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, cfg.noise.pixel_sigma_px);
    for (int k = 0; k < 10; ++k) {
      const core::FrameMeta m = meta_at(kT0 + k * kFrameNs, {}, ownship_at(0.1 * k));
      const Eigen::Vector2d px =
          pixel_of(cam, m, spot) + (clutter ? jumps[k] : Eigen::Vector2d(noise(rng), noise(rng)));
      auto r = tracker.process(frame_input(k, m, cam, {detection_at(cam, px)}));
      EXPECT_TRUE(r.ok());
      for (const TrackReport& t : r->tracks) {
        if (t.valid) return k;
      }
    }
    return -1;
  };
  const double nis = defaults.confirm_max_mean_nis;
  EXPECT_EQ(confirmed_frame(nis, false), 4);
  EXPECT_EQ(confirmed_frame(nis, true), -1);
  EXPECT_EQ(confirmed_frame(0.0, true), 4);  // the test off: confirmed
}

}  // namespace
}  // namespace aotrack::tracking
