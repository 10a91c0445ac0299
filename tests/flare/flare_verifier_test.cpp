// Verification over time: ghosts that move with the flare line are declared after a few frames;
// an aircraft crossing the window, or one standing still while the line moves, never is.
#include "flare/flare_verifier.h"

#include <gtest/gtest.h>

#include "core/angles.h"
#include "flare/flare_detector.h"
#include "tests/flare/synthetic_flare_frame.h"

namespace aotrack::flare {
namespace {

using core::deg2rad;

LineFrame line_at(double alpha, const Eigen::Vector2d& c, double scale) {
  return {c, Eigen::Vector2d(std::cos(alpha), -std::sin(alpha)), scale};
}

FlareCandidate cand_at(const Eigen::Vector2d& p) {
  FlareCandidate c;
  c.centre_px = p;
  c.radius_px = 8;
  return c;
}

TEST(FlareVerifier, DeclaresACandidateThatKeepsItsPlaceOnAMovingLine) {
  FlareConfig cfg;
  FlareVerifier v(cfg, 3296);
  const Eigen::Vector2d c(1647.5, 1235.5);
  for (int f = 0; f < 6; ++f) {
    const LineFrame line = line_at(deg2rad(30.0 + 1.0 * f), c, 2000.0);
    const auto flares = v.update({cand_at(line.point(-0.4, 2.0))}, line);
    if (f + 1 < cfg.verify_min_frames) {
      EXPECT_TRUE(flares.empty()) << "frame " << f;
    } else {
      ASSERT_EQ(flares.size(), 1u) << "frame " << f;
      EXPECT_NEAR(flares[0].m, -0.4, 1e-9);
      EXPECT_EQ(flares[0].frames_seen, f + 1);
      EXPECT_GT(flares[0].line_motion_px, 0.0);
    }
  }
}

TEST(FlareVerifier, KeepsTheLineDirectionContinuousAcrossTheWrapAt180Degrees) {
  FlareConfig cfg;
  FlareVerifier v(cfg, 3296);
  const Eigen::Vector2d c(1647.5, 1235.5);
  std::size_t last = 0;
  for (int f = 0; f < 6; ++f) {
    const double a = core::wrap_line_angle(deg2rad(178.0 + 1.0 * f));  // 178, 179, 0, 1, ...
    LineFrame line = line_at(a, c, 2000.0);
    const Eigen::Vector2d true_dir(std::cos(deg2rad(178.0 + f)), -std::sin(deg2rad(178.0 + f)));
    const Eigen::Vector2d p = c + 0.5 * 2000.0 * true_dir;
    last = v.update({cand_at(p)}, line).size();
  }
  EXPECT_EQ(last, 1u);
  EXPECT_EQ(v.track_count(), 1);
}

// A large faint ghost is measured from whichever part of it stands above the noise: its centre
// jumps by a good part of its radius between frames. The gate grows with the radius, so such a
// ghost is still declared, while an aircraft-sized candidate jumping as much is not.
TEST(FlareVerifier, ALargeGhostWhoseCentreJumpsIsDeclaredASmallOneIsNot) {
  FlareConfig cfg;
  const Eigen::Vector2d c(823.5, 617.5);
  const double jumps[][2] = {{0, 0}, {10, 4}, {-8, -3}, {8, 4}, {-10, 2}, {8, -3}};  // ~18 px apart
  for (double radius : {30.0, 3.0}) {
    FlareVerifier v(cfg, 1648);
    std::size_t declared = 0;
    for (int f = 0; f < 6; ++f) {
      const LineFrame line = line_at(deg2rad(60.0 + 0.5 * f), c, 1000.0);
      FlareCandidate k =
          cand_at(line.point(-0.3, 0.0) + jumps[f][0] * line.d + jumps[f][1] * line.n());
      k.radius_px = radius;
      declared = v.update({k}, line).size();
    }
    if (radius > 10) {
      EXPECT_EQ(declared, 1u) << "the large ghost was not declared";
    } else {
      EXPECT_EQ(declared, 0u) << "an aircraft-sized candidate jumping by ~18 px was declared";
    }
  }
  // Without the allowance the large ghost is not declared either.
  cfg.verify_gate_radius_fraction = 0.0;
  FlareVerifier strict(cfg, 1648);
  std::size_t declared = 0;
  for (int f = 0; f < 6; ++f) {
    const LineFrame line = line_at(deg2rad(60.0 + 0.5 * f), c, 1000.0);
    FlareCandidate k =
        cand_at(line.point(-0.3, 0.0) + jumps[f][0] * line.d + jumps[f][1] * line.n());
    k.radius_px = 30.0;
    declared = strict.update({k}, line).size();
  }
  EXPECT_EQ(declared, 0u);
}

TEST(FlareVerifier, DropsATrackMissingForTooLong) {
  FlareConfig cfg;
  FlareVerifier v(cfg, 3296);
  const Eigen::Vector2d c(1647.5, 1235.5);
  const LineFrame line = line_at(deg2rad(40.0), c, 2000.0);
  v.update({cand_at(line.point(0.3, 0.0))}, line);
  for (int f = 0; f <= cfg.verify_max_missed; ++f) v.update({}, line);
  EXPECT_EQ(v.track_count(), 0);
}

TEST(FlareVerifier, ADeclaredFlareMissingForAFrameStaysDeclaredWhereItsLinePutsIt) {
  FlareConfig cfg;
  FlareVerifier v(cfg, 3296);
  const Eigen::Vector2d c(1647.5, 1235.5);
  int f = 0;
  auto line_of = [&](int k) { return line_at(deg2rad(30.0 + 1.0 * k), c, 2000.0); };
  for (; f < cfg.verify_min_frames; ++f)
    v.update({cand_at(line_of(f).point(-0.4, 2.0))}, line_of(f));
  // Not found for verify_max_missed frames: declared at the predicted position, flagged.
  for (int miss = 1; miss <= cfg.verify_max_missed; ++miss, ++f) {
    const auto flares = v.update({}, line_of(f));
    ASSERT_EQ(flares.size(), 1u) << "frame " << f;
    EXPECT_EQ(flares[0].missed_frames, miss);
    EXPECT_LT((flares[0].centre_px - line_of(f).point(-0.4, 2.0)).norm(), 1e-6);
    EXPECT_DOUBLE_EQ(flares[0].radius_px, 8.0);
  }
  // Found again: an ordinary declaration.
  auto back = v.update({cand_at(line_of(f).point(-0.4, 2.0))}, line_of(f));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].missed_frames, 0);
  // A candidate never verified is not declared while missing.
  FlareVerifier fresh(cfg, 3296);
  fresh.update({cand_at(line_of(0).point(0.3, 0.0))}, line_of(0));
  EXPECT_TRUE(fresh.update({}, line_of(1)).empty());
}

TEST(FlareVerifier, AFlareSeenInManyFramesIsHeldLongerWhenItDropsOut) {
  FlareConfig cfg;
  const Eigen::Vector2d c(1647.5, 1235.5);
  const LineFrame line = line_at(deg2rad(40.0), c, 2000.0);
  // Seen in h frames, then missing: declared for min(max_missed + h / 2, hold) frames.
  for (int seen : {3, 8, 20}) {
    FlareVerifier v(cfg, 3296);
    for (int f = 0; f < seen; ++f) v.update({cand_at(line.point(0.3, 0.0))}, line);
    int held = 0;
    while (!v.update({}, line).empty()) ++held;
    const int expected = std::min(cfg.verify_max_missed + seen / 2, cfg.verify_hold_frames);
    EXPECT_EQ(held, expected) << "seen " << seen;
    EXPECT_EQ(v.track_count(), 0) << "seen " << seen;
  }
}

TEST(FlareVerifier, AFaintGhostMeasuredSmallerInOneFrameKeepsItsMeanRadius) {
  FlareConfig cfg;
  FlareVerifier v(cfg, 3296);
  const Eigen::Vector2d c(1647.5, 1235.5);
  const LineFrame line = line_at(deg2rad(40.0), c, 2000.0);
  std::vector<Flare> flares;
  for (int f = 0; f < 4; ++f) flares = v.update({cand_at(line.point(0.3, 0.0))}, line);
  FlareCandidate small = cand_at(line.point(0.3, 0.0));
  small.radius_px = 2.0;
  flares = v.update({small}, line);
  ASSERT_EQ(flares.size(), 1u);
  // Mean of 8, 8, 8, 8, 2 = 6.8: the declared disc is that, not this frame's 2 px.
  EXPECT_NEAR(flares[0].radius_px, 6.8, 1e-9);
  FlareCandidate large = cand_at(line.point(0.3, 0.0));
  large.radius_px = 12.0;
  flares = v.update({large}, line);
  ASSERT_EQ(flares.size(), 1u);
  EXPECT_DOUBLE_EQ(flares[0].radius_px, 12.0);  // a larger measurement is taken as it is
}

// A short synthetic sequence: the aircraft rolls 0.8 deg per frame, so the line and its ghosts
// turn about the principal point. Intruder A crosses the window across the line; intruder B
// holds its image position (a constant-bearing encounter) close to the line.
TEST(FlareVerifier, AnAircraftCrossingTheWindowIsNotDeclaredAFlare) {
  FlareConfig cfg;
  auto det = FlareDetector::create(cfg);
  ASSERT_TRUE(det.ok());
  test::SyntheticScene s;
  s.width = 1648;
  s.height = 1236;
  s.sun_distance_px = 1100;
  s.ghosts = test::ghost_chain(0.6);
  FlareVerifier verifier(cfg, s.width);
  const double alpha0 = deg2rad(40.0);
  const Eigen::Vector2d c = s.c();
  const Eigen::Vector2d d0(std::cos(alpha0), -std::sin(alpha0));
  const Eigen::Vector2d n0(std::sin(alpha0), std::cos(alpha0));
  const Eigen::Vector2d b_pos = c - 430.0 * d0 + 6.0 * n0;
  int ghosts_declared_last = 0;
  for (int f = 0; f < 9; ++f) {
    s.alpha_rad = alpha0 + deg2rad(0.8 * f);
    s.seed = 100 + static_cast<unsigned>(f);
    const Eigen::Vector2d d(std::cos(s.alpha_rad), -std::sin(s.alpha_rad));
    const Eigen::Vector2d n(std::sin(s.alpha_rad), std::cos(s.alpha_rad));
    // A: 250 px from c along the line (between ghosts), crossing at 9 px per frame.
    const Eigen::Vector2d a_pos = c + 250.0 * d + (-36.0 + 9.0 * f) * n;
    s.blobs = {{a_pos, 5.0, 45.0}, {b_pos, 5.0, 45.0}};
    const cv::Mat img = test::render_scene(s);
    auto r = det->detect(img, s.camera(), test::sun_with_error(s, deg2rad(0.3)), &verifier);
    ASSERT_TRUE(r.ok());
    for (const auto& fl : r->flares) {
      EXPECT_GT((fl.centre_px - a_pos).norm(), 10.0) << "intruder A declared a flare, frame " << f;
      EXPECT_GT((fl.centre_px - b_pos).norm(), 10.0) << "intruder B declared a flare, frame " << f;
      EXPECT_FALSE(r->mask.contains(a_pos) || r->mask.contains(b_pos)) << "frame " << f;
    }
    int ghosts = 0;
    for (const auto& g : s.ghosts) {
      for (const auto& fl : r->flares) ghosts += (fl.centre_px - s.ghost_px(g)).norm() < 3.0;
    }
    if (f + 1 < cfg.verify_min_frames) {
      EXPECT_EQ(ghosts, 0) << "declared before verification";
    }
    ghosts_declared_last = ghosts;
  }
  // The ghosts themselves are verified and masked.
  EXPECT_EQ(ghosts_declared_last, static_cast<int>(s.ghosts.size()));
}

}  // namespace
}  // namespace aotrack::flare
