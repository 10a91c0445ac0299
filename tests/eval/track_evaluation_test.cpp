#include "eval/track_evaluation.h"

#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "eval/eval_report.h"
#include "tracking/bearing.h"

namespace aotrack::eval {
namespace {

constexpr core::UtcNs kT0 = 1'700'000'000LL * core::kNsPerSecond;
constexpr int kFrames = 300;  // 30 s at 10 Hz

// A stationary ownship and an intruder flying straight at it from 3 km north at 100 m/s,
// passing 100 m east of it at t = 29 s (frame 290).
struct Scene {
  core::LocalNed ned{core::Geodetic::from_deg(47, 8, 2000)};
  TruthInput input() const {
    TruthInput in;
    in.name = "synthetic";
    in.ifov_rad["cam"] = 3e-4;
    for (int k = 0; k < kFrames; ++k) {
      const core::UtcNs t = kT0 + k * 100'000'000LL;
      in.frames.push_back({k, t});
      sequence::OwnshipTruthRow o;
      o.utc_ns = t;
      o.position = ned.origin();
      in.ownship.push_back(o);
      sequence::IntruderTruthRow r;
      r.utc_ns = t;
      r.id = "A";
      r.position = ned.geodetic_from_ned(intruder_ned(k));
      r.wingspan_m = 10;
      in.intruders.push_back(r);
      sequence::VisibilityTruthRow v;
      v.frame_index = k;
      v.camera = "cam";
      v.utc_ns = t;
      v.intruder_id = "A";
      v.in_view = true;
      v.range_m = intruder_ned(k).norm();
      in.visibility.push_back(v);
      sequence::FlareGhostTruthRow g;
      g.frame_index = k;
      g.camera = "cam";
      g.centre_px = {100, 100};
      g.radius_px = 8;
      in.flare_ghosts.push_back(g);
    }
    return in;
  }
  Eigen::Vector3d intruder_ned(int k) const { return {2900.0 - 10.0 * k, 100.0, 0.0}; }
  Eigen::Vector3d bearing(int k) const { return intruder_ned(k).normalized(); }
};

tracking::TrackReport report(int k, std::int64_t id, const Eigen::Vector3d& b, bool valid = true) {
  tracking::TrackReport r;
  r.frame_index = k;
  r.utc_ns = kT0 + k * 100'000'000LL;
  r.id = id;
  r.status = valid ? tracking::TrackStatus::kConfirmed : tracking::TrackStatus::kTentative;
  r.valid = valid;
  r.bearing_ned = b;
  r.camera_id = "cam";
  r.pixel = Eigen::Vector2d(500, 400);
  return r;
}

TEST(TrackEvaluation, TableOneFiguresAotAndClearMotOnAConstructedFlight) {
  const Scene s;
  auto truth = SequenceTruth::from(s.input());
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  std::vector<tracking::TrackReport> tracks;
  for (int k = 40; k < 50; ++k) tracks.push_back(report(k, 1, s.bearing(k), false));  // tentative
  for (int k = 50; k < 200; ++k) tracks.push_back(report(k, 1, s.bearing(k)));
  // A second valid track on the intruder from frame 200 on: one ID switch.
  for (int k = 200; k < 280; ++k) tracks.push_back(report(k, 3, s.bearing(k)));
  // A false track on a flare ghost at a bearing 90 deg away, frames 100..119.
  for (int k = 100; k < 120; ++k) {
    auto r = report(k, 2, Eigen::Vector3d(0, 1, 0));
    r.pixel = Eigen::Vector2d(104, 97);
    tracks.push_back(r);
  }
  const EvalOptions opt;
  const TrackEvaluation ev = evaluate_tracks(*truth, tracks, opt);

  ASSERT_EQ(ev.intruders.size(), 1u);
  const IntruderResult& a = ev.intruders[0];
  ASSERT_TRUE(a.first.has_value());
  EXPECT_EQ(a.first->frame_index, 50);
  EXPECT_EQ(a.first->track_id, 1);
  EXPECT_NEAR(a.first->distance_m, s.intruder_ned(50).norm(), 1e-3);
  EXPECT_TRUE(a.cpa.inside);
  EXPECT_NEAR(a.cpa.range_m, 100.0, 1e-3);
  EXPECT_NEAR(a.first->ttc_s, 24.0, 1e-9);  // CPA at frame 290
  EXPECT_EQ(a.frames_matched, 230);
  EXPECT_EQ(a.frames_in_view, 300);

  EXPECT_EQ(ev.valid_track_ids, 3);
  ASSERT_EQ(ev.false_tracks.size(), 1u);
  EXPECT_EQ(ev.false_tracks[0].id, 2);
  EXPECT_EQ(ev.false_tracks[0].cause, "flare");
  EXPECT_EQ(ev.flare_false_tracks, 1);

  // CLEAR-MOT: 300 object-frames, 230 matched, 70 missed, 20 false positives, 1 switch.
  EXPECT_EQ(ev.mot.ground_truth, 300);
  EXPECT_EQ(ev.mot.matches, 230);
  EXPECT_EQ(ev.mot.misses, 70);
  EXPECT_EQ(ev.mot.false_positives, 20);
  EXPECT_EQ(ev.mot.id_switches, 1);
  EXPECT_NEAR(*ev.mot.mota, 1.0 - (70.0 + 20.0 + 1.0) / 300.0, 1e-12);
  EXPECT_NEAR(*ev.mot.motp_mrad, 0.0, 1e-6);

  // AOT: within 700 m from frame 221 (range 690 m) to 299; matched until 279.
  int pairs = 0, detected = 0;
  for (int k = 0; k < kFrames; ++k) {
    if (s.intruder_ned(k).norm() <= 700.0) {
      ++pairs;
      detected += k < 280;
    }
  }
  EXPECT_EQ(ev.aot.afdr_pairs, pairs);
  EXPECT_NEAR(*ev.aot.afdr, static_cast<double>(detected) / pairs, 1e-12);
  EXPECT_EQ(ev.aot.false_positive_tracks, 1);  // the flare track
  EXPECT_NEAR(ev.aot.hfar, 1.0 / (30.0 / 3600.0), 1e-6);
  ASSERT_EQ(ev.aot.encounters.size(), 1u);
  const AotEncounter& e = ev.aot.encounters[0];
  EXPECT_TRUE(e.valid);
  EXPECT_TRUE(e.detected);
  // Track 3 matches from the encounter's first frame: its 15th match is 14 frames later.
  EXPECT_EQ(*e.detection_frame, e.first_frame + 14);
  EXPECT_NEAR(*ev.aot.edr, 1.0, 1e-12);

  const auto j = evaluation_to_json(ev, opt);
  EXPECT_EQ(j["false_tracks"]["flare"], 1);
  EXPECT_NE(evaluation_to_markdown(ev).find("| A |"), std::string::npos);
}

TEST(TrackEvaluation, MatchingRadiiFollowTheAotIouThresholds) {
  const EvalOptions o;
  EXPECT_NEAR(o.match_radius(3.0), 2.0, 1e-12);             // IoU 0.2 -> 2/3 of the size
  EXPECT_NEAR(o.false_positive_radius(1.02), 0.98, 1e-12);  // IoU 0.02
  EXPECT_TRUE(o.validate().empty());
  EvalOptions bad;
  bad.match_iou = 0.0;
  ASSERT_FALSE(bad.validate().empty());
  EXPECT_NE(bad.validate()[0].find("match_iou"), std::string::npos);
}

TEST(TrackEvaluation, AnOffsetTrackIsNotAMatchAndALateOneGivesTheLaterDistance) {
  const Scene s;
  auto truth = SequenceTruth::from(s.input());
  ASSERT_TRUE(truth.ok());
  std::vector<tracking::TrackReport> tracks;
  // Frames 50..99: 5 mrad off (the match radius at 2.4 km is 2/3 x 4.2 mrad = 2.8 mrad);
  // from 100 on: on target.
  for (int k = 50; k < 200; ++k) {
    const Eigen::Matrix3d Q = tracking::frame_around(s.bearing(k));
    const Eigen::Vector3d off = tracking::retract(Q, Eigen::Vector2d(k < 100 ? 5e-3 : 0, 0)).col(2);
    tracks.push_back(report(k, 1, off));
  }
  const TrackEvaluation ev = evaluate_tracks(*truth, tracks);
  ASSERT_TRUE(ev.intruders[0].first.has_value());
  EXPECT_EQ(ev.intruders[0].first->frame_index, 100);
  EXPECT_NEAR(ev.intruders[0].first->distance_m, s.intruder_ned(100).norm(), 1e-3);
  // Matched in 100 of its 150 valid frames: explained, not a false track.
  EXPECT_TRUE(ev.false_tracks.empty());
}

}  // namespace
}  // namespace aotrack::eval
