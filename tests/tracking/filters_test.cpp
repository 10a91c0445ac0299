// The false-track filters on constructed cases: dirt on the lens, a ground feature, lens flares
// moving with roll, the flare mask, and real intruders (which must survive each filter).
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/geodesy.h"
#include "scene.h"
#include "tracking/bearing.h"
#include "tracking/terrain_query.h"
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

constexpr int kFrames = 40;  // 4 s at 10 Hz

// A wobbling attitude: roll +-3 deg, pitch +-1 deg, heading north.
core::EulerZYX wobble(double t) {
  return core::EulerZYX::from_deg(3.0 * std::sin(2 * core::kPi * 0.4 * t),
                                  1.0 * std::sin(2 * core::kPi * 0.3 * t + 1.0), 0.0);
}
// A roll-only manoeuvre: +-2 deg at 0.25 Hz (peak roll rate 3.1 deg/s).
core::EulerZYX rolling(double t) {
  return core::EulerZYX::from_deg(2.0 * std::sin(2 * core::kPi * 0.25 * t), 0.0, 0.0);
}
core::EulerZYX level(double) { return {}; }

// Flat ground 2000 m below the start point (the ownship flies at 2000 m).
class PlaneTerrain : public TerrainQuery {
 public:
  PlaneTerrain() : ned_(core::Geodetic::from_deg(47.0, 8.0, 2000.0)) {}
  std::optional<Eigen::Vector3d> intersect(const core::Geodetic& observer,
                                           const Eigen::Vector3d& dir) override {
    const Eigen::Vector3d p = ned_.ned_from_geodetic(observer);
    if (dir.z() <= 1e-9) return std::nullopt;
    const double t = (2000.0 - p.z()) / dir.z();
    if (t <= 0 || t > 100e3) return std::nullopt;
    return ned_.ecef_from_ned(p + t * dir);
  }
  const core::LocalNed& ned() const { return ned_; }

 private:
  core::LocalNed ned_;
};

struct Outcome {
  bool valid_at_end = false;  // the track on the object is valid in the last frame
  int valid_tracks = 0;       // distinct track ids on the object that were ever valid
  int tracks = 0;             // distinct track ids on the object
  bool ever_valid_after_rejection = false;
  Rejection rejection;  // of the track on the object in the last frame it had one
};

// Runs a scene: `pixels(k, meta)` gives the object's pixel in frame k (nullopt: not detected);
// `flare(k, meta)` the camera's flare result. The track on the object in a frame is the one
// whose reported pixel is within 10 px of the object's.
template <class PixelFn, class FlareFn>
Outcome run(const TrackingConfig& cfg, const core::CameraModel& cam,
            core::EulerZYX (*attitude)(double), PixelFn pixels, FlareFn flare,
            std::shared_ptr<TerrainQuery> terrain = nullptr, int frames = kFrames) {
  Tracker tracker(cfg, std::move(terrain));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  Outcome o;
  std::set<std::int64_t> ids, valid_ids, rejected_ids;
  for (int k = 0; k < frames; ++k) {
    const double t = 0.1 * k;
    const core::FrameMeta m = meta_at(kT0 + k * kFrameNs, attitude(t), ownship_at(t));
    std::vector<core::Detection> d;
    const std::optional<Eigen::Vector2d> p = pixels(k, m);
    if (p) d.push_back(detection_at(cam, *p + Eigen::Vector2d(noise(rng), noise(rng))));
    auto r = tracker.process(frame_input(k, m, cam, d, flare(k, m)));
    EXPECT_TRUE(r.ok());
    if (!r.ok()) return o;
    if (!p) continue;
    o.valid_at_end = false;
    for (const TrackReport& tr : r->tracks) {
      if (!tr.pixel || (*tr.pixel - *p).norm() > 10.0 || tr.status == TrackStatus::kDeleted) {
        continue;
      }
      ids.insert(tr.id);
      if (tr.valid) valid_ids.insert(tr.id);
      if (tr.valid && rejected_ids.count(tr.id)) o.ever_valid_after_rejection = true;
      if (tr.rejection.reason != RejectReason::kNone) {
        rejected_ids.insert(tr.id);
        o.rejection = tr.rejection;
      }
      o.valid_at_end |= tr.valid && k == frames - 1;
    }
  }
  o.tracks = static_cast<int>(ids.size());
  o.valid_tracks = static_cast<int>(valid_ids.size());
  return o;
}

auto no_flare = [](int, const core::FrameMeta&) {
  return std::shared_ptr<const core::FlareObservation>();
};

// ---------------------------------------------------------------- dirt on the lens

TEST(StaticFilter, DirtOnTheLensIsRejectedWhileTheAttitudeChanges) {
  const core::CameraModel cam = make_camera();
  const Outcome o = run(
      TrackingConfig{}, cam, wobble,
      [](int, const core::FrameMeta&) { return Eigen::Vector2d(700, 400); }, no_flare);
  EXPECT_EQ(o.rejection.reason, RejectReason::kStatic) << o.rejection.detail;
  EXPECT_FALSE(o.valid_at_end);
  EXPECT_FALSE(o.ever_valid_after_rejection);
  EXPECT_LE(o.rejection.frame_index, 20);  // once the attitude moved a world point > 6 px
  EXPECT_EQ(o.tracks, 1);                  // the rejected track keeps the spot
}

TEST(StaticFilter, AFixedDirectionIntruderSurvivesTheSameAttitudeChanges) {
  const core::CameraModel cam = make_camera();
  const Eigen::Vector3d d = ned_from_azel(core::deg2rad(3.0), core::deg2rad(4.0));
  const Outcome o = run(
      TrackingConfig{}, cam, wobble,
      [&](int, const core::FrameMeta& m) -> std::optional<Eigen::Vector2d> {
        return pixel_of(cam, m, d);
      },
      no_flare);
  EXPECT_EQ(o.rejection.reason, RejectReason::kNone) << o.rejection.detail;
  EXPECT_TRUE(o.valid_at_end);
}

TEST(StaticFilter, UndecidedInSteadyFlightWhereDirtAndACollisionCourseLookAlike) {
  const core::CameraModel cam = make_camera();
  const Outcome o = run(
      TrackingConfig{}, cam, level,
      [](int, const core::FrameMeta&) { return Eigen::Vector2d(700, 400); }, no_flare);
  EXPECT_EQ(o.rejection.reason, RejectReason::kNone);
  EXPECT_TRUE(o.valid_at_end);
}

// ---------------------------------------------------------------- ground clutter

TEST(GroundFilter, AFeatureOnTheGroundIsRejectedAsTheOwnshipMoves) {
  const core::CameraModel cam(make_camera().intrinsics(),
                              core::R_CB_from_mount(core::EulerZYX::from_deg(0, -20, 0)));
  auto terrain = std::make_shared<PlaneTerrain>();
  const Eigen::Vector3d feature_ecef = terrain->ned().ecef_from_ned({4000, 300, 2000});
  const Outcome o = run(
      TrackingConfig{}, cam, wobble,
      [&](int, const core::FrameMeta& m) -> std::optional<Eigen::Vector2d> {
        const Eigen::Vector3d to = core::R_NE(m.position.lat_rad, m.position.lon_rad) *
                                   (feature_ecef - core::ecef_from_geodetic(m.position));
        return pixel_of(cam, m, to.normalized());
      },
      no_flare, terrain);
  EXPECT_EQ(o.rejection.reason, RejectReason::kGround) << o.rejection.detail;
  EXPECT_FALSE(o.valid_at_end);
  EXPECT_FALSE(o.ever_valid_after_rejection);
}

TEST(GroundFilter, AnIntruderOnACollisionCourseAgainstTheGroundSurvives) {
  const core::CameraModel cam(make_camera().intrinsics(),
                              core::R_CB_from_mount(core::EulerZYX::from_deg(0, -20, 0)));
  auto terrain = std::make_shared<PlaneTerrain>();
  // Constant bearing 20 deg below the horizon: the ray meets the ground, at a point that moves
  // with the ownship.
  const Eigen::Vector3d d = ned_from_azel(core::deg2rad(4.0), core::deg2rad(-20.0));
  const Outcome o = run(
      TrackingConfig{}, cam, wobble,
      [&](int, const core::FrameMeta& m) -> std::optional<Eigen::Vector2d> {
        return pixel_of(cam, m, d);
      },
      no_flare, terrain);
  EXPECT_EQ(o.rejection.reason, RejectReason::kNone) << o.rejection.detail;
  EXPECT_TRUE(o.valid_at_end);
}

// ---------------------------------------------------------------- lens flares

// A camera looking 40 deg right of the nose (a pod camera), so a roll about the body x axis is
// not a rotation about its optical axis, with the sun up and to the right of the image.
struct FlareScene {
  core::CameraModel cam = make_camera(40.0);
  Eigen::Vector3d sun = ned_from_azel(core::deg2rad(62.0), core::deg2rad(14.0));
  Eigen::Vector2d c() const { return {cam.intrinsics().cx, cam.intrinsics().cy}; }
  Eigen::Vector2d sun_px(const core::FrameMeta& m) const { return pixel_of(cam, m, sun); }
  Eigen::Vector2d ghost(const core::FrameMeta& m, double mk) const {
    return c() + mk * (sun_px(m) - c());
  }
  std::shared_ptr<const core::FlareObservation> result(
      const core::FrameMeta& m, std::vector<core::FlareMask::Disc> discs = {}) const {
    auto f = std::make_shared<core::FlareObservation>();
    f->principal_point_px = c();
    f->sun_px = sun_px(m);
    f->alpha_rad = core::alpha_of_pixel(*f->sun_px, c().x(), c().y());
    f->mask.width = cam.intrinsics().width;
    f->mask.height = cam.intrinsics().height;
    f->mask.discs = std::move(discs);
    return f;
  }
};

TEST(FlareFilter, GhostsMovingWithRollAreRejectedAsFlares) {
  const FlareScene s;
  // The farther a ghost sits from the sun (|1 - m| large), the more its motion differs from a
  // fixed direction's: those are rejected before they are ever valid; one close to the sun
  // (m = 0.7) needs more of the manoeuvre.
  for (double mk : {-0.6, 0.35, 0.7}) {
    const Outcome o = run(
        TrackingConfig{}, s.cam, rolling,
        [&](int, const core::FrameMeta& m) -> std::optional<Eigen::Vector2d> {
          return s.ghost(m, mk);
        },
        [&](int, const core::FrameMeta& m) { return s.result(m); });
    EXPECT_EQ(o.rejection.reason, RejectReason::kFlareMotion)
        << "m " << mk << ": " << o.rejection.detail;
    EXPECT_FALSE(o.valid_at_end) << "m " << mk;
    EXPECT_FALSE(o.ever_valid_after_rejection);
    EXPECT_EQ(o.tracks, 1) << "m " << mk;  // the rejected track keeps the ghost
    if (mk < 0.5) {
      EXPECT_EQ(o.valid_tracks, 0) << "m " << mk;
    }
  }
}

TEST(FlareFilter, WithTheFilterOffTheSameGhostMakesFalseTracks) {
  const FlareScene s;
  TrackingConfig cfg;
  cfg.flare_filter.enabled = false;
  const Outcome o = run(
      cfg, s.cam, rolling,
      [&](int, const core::FrameMeta& m) -> std::optional<Eigen::Vector2d> {
        return s.ghost(m, -0.6);
      },
      [&](int, const core::FrameMeta& m) { return s.result(m); });
  EXPECT_EQ(o.rejection.reason, RejectReason::kNone) << o.rejection.detail;
  // Its stabilised bearing swings with the roll: the bearing filter loses it at the roll
  // reversals and it spawns a new valid track each time (the paper's Scenario H).
  EXPECT_GE(o.valid_tracks, 2);
}

// An intruder whose image crosses the flare line (perpendicular to it, at the ghost's distance
// from the centre) during the same roll manoeuvre.
TEST(FlareFilter, AnIntruderCrossingTheFlareLineSurvives) {
  const FlareScene s;
  for (double rate_dps : {0.3, 1.0, 3.0}) {
    // At mid-time the intruder is on the line at m = 0.35; it moves along the line's normal.
    const double t_mid = 2.0;
    const core::FrameMeta mid = meta_at(kT0, rolling(t_mid), ownship_at(t_mid));
    const Eigen::Vector2d p_mid = s.ghost(mid, 0.35);
    const Eigen::Vector2d l = (s.sun_px(mid) - s.c()).normalized();
    const Eigen::Vector2d n(-l.y(), l.x());
    const Eigen::Matrix3d R_NC = test::R_CN(s.cam, mid).transpose();
    const Eigen::Vector3d d_mid = R_NC * *s.cam.pixel_to_ray(p_mid);
    const Eigen::Vector3d d_off = R_NC * *s.cam.pixel_to_ray(p_mid + n);
    const Eigen::Vector3d tangent =
        (d_off - d_mid - (d_off - d_mid).dot(d_mid) * d_mid).normalized();
    const Outcome o = run(
        TrackingConfig{}, s.cam, rolling,
        [&](int k, const core::FrameMeta& m) -> std::optional<Eigen::Vector2d> {
          const double ang = core::deg2rad(rate_dps) * (0.1 * k - t_mid);
          return pixel_of(s.cam, m, std::cos(ang) * d_mid + std::sin(ang) * tangent);
        },
        [&](int, const core::FrameMeta& m) { return s.result(m); });
    EXPECT_EQ(o.rejection.reason, RejectReason::kNone)
        << rate_dps << " deg/s: " << o.rejection.detail;
    EXPECT_TRUE(o.valid_at_end) << rate_dps << " deg/s";
  }
}

TEST(FlareFilter, AnIntruderSittingOnTheFlareLineSurvives) {
  const FlareScene s;
  const core::FrameMeta start = meta_at(kT0, rolling(0), ownship_at(0));
  const Eigen::Vector3d d =
      test::R_CN(s.cam, start).transpose() * *s.cam.pixel_to_ray(s.ghost(start, 0.35));
  const Outcome o = run(
      TrackingConfig{}, s.cam, rolling,
      [&](int, const core::FrameMeta& m) -> std::optional<Eigen::Vector2d> {
        return pixel_of(s.cam, m, d);
      },
      [&](int, const core::FrameMeta& m) { return s.result(m); });
  EXPECT_EQ(o.rejection.reason, RejectReason::kNone) << o.rejection.detail;
  EXPECT_TRUE(o.valid_at_end);
}

TEST(FlareFilter, MeasurementsInTheFlareMaskRejectTheTrackAndStartNone) {
  const FlareScene s;
  const core::FrameMeta m0 = meta_at(kT0, level(0), ownship_at(0));
  const Eigen::Vector2d ghost = s.ghost(m0, -0.6);  // level flight: the ghost stays put
  // The flare stage declares the ghost from frame 8 on, after the track was confirmed.
  const Outcome o = run(
      TrackingConfig{}, s.cam, level,
      [&](int, const core::FrameMeta&) -> std::optional<Eigen::Vector2d> { return ghost; },
      [&](int k, const core::FrameMeta& m) {
        std::vector<core::FlareMask::Disc> discs;
        if (k >= 8) discs.push_back({ghost, 15.0});
        return s.result(m, discs);
      });
  EXPECT_EQ(o.rejection.reason, RejectReason::kFlareMask) << o.rejection.detail;
  EXPECT_FALSE(o.valid_at_end);

  // With the mask from the first frame no track is ever started.
  Tracker tracker(TrackingConfig{});
  for (int k = 0; k < 10; ++k) {
    const core::FrameMeta m = meta_at(kT0 + k * kFrameNs, level(0), ownship_at(0.1 * k));
    auto r = tracker.process(
        frame_input(k, m, s.cam, {detection_at(s.cam, ghost)}, s.result(m, {{ghost, 15.0}})));
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r->tracks.empty());
    EXPECT_EQ(r->stats.masked_measurements, 1);
  }
}

// A faint ghost larger than its declared disc, in level flight: the detectors do not look under
// the mask, so they see the part of the ghost outside it, a blob centred just beyond the disc.
// Its box reaches into the disc, so it is masked and starts no track; without the filter the
// same blob is a valid track all along.
TEST(FlareFilter, TheRimOfAGhostLargerThanItsDiscMakesNoTrack) {
  const FlareScene s;
  for (bool lff : {true, false}) {
    TrackingConfig cfg;
    cfg.flare_filter.enabled = lff;
    Tracker tracker(cfg, nullptr);
    std::set<std::int64_t> valid;
    for (int k = 0; k < kFrames; ++k) {
      const core::FrameMeta m = meta_at(kT0 + k * kFrameNs, level(0.1 * k), ownship_at(0.1 * k));
      const Eigen::Vector2d ghost = s.ghost(m, 0.31);
      core::Detection rim = detection_at(s.cam, ghost + Eigen::Vector2d(8.0, 1.0));
      rim.size_px = 9.0;  // 4.5 px about its centre: reaches 3.5 px into the 7 px disc
      auto r = tracker.process(frame_input(k, m, s.cam, {rim}, s.result(m, {{ghost, 7.0}})));
      ASSERT_TRUE(r.ok());
      for (const TrackReport& tr : r->tracks) {
        if (tr.valid) valid.insert(tr.id);
      }
    }
    EXPECT_EQ(valid.size(), lff ? 0u : 1u) << (lff ? "filter on" : "filter off");
  }
}

TEST(FlareFilter, AnIntruderPassingThroughAFlareDiscSurvives) {
  const FlareScene s;
  const core::FrameMeta m0 = meta_at(kT0, level(0), ownship_at(0));
  const Eigen::Vector2d ghost = s.ghost(m0, -0.6);
  // The intruder moves 8 px per frame along image x and passes over the disc at frame 20.
  const Outcome o = run(
      TrackingConfig{}, s.cam, level,
      [&](int k, const core::FrameMeta&) -> std::optional<Eigen::Vector2d> {
        return ghost + Eigen::Vector2d(8.0 * (k - 20), 2.0);
      },
      [&](int, const core::FrameMeta& m) {
        return s.result(m, {{ghost, 15.0}});
      });
  EXPECT_EQ(o.rejection.reason, RejectReason::kNone) << o.rejection.detail;
  EXPECT_TRUE(o.valid_at_end);
}

}  // namespace
}  // namespace aotrack::tracking
