#include "core/meta_feed.h"

#include <gtest/gtest.h>

#include <random>

#include "core/angles.h"

namespace aotrack::core {
namespace {

constexpr std::int64_t kS = kNsPerSecond;

NavSample nav(UtcNs t, double lat, double lon, double alt) {
  NavSample s;
  s.utc_ns = t;
  s.position = Geodetic::from_deg(lat, lon, alt);
  return s;
}

AttitudeSample att(UtcNs t, double roll, double pitch, double yaw) {
  return AttitudeSample::from_euler(t, EulerZYX::from_deg(roll, pitch, yaw));
}

TEST(MetaFeed, NavIsLinearBetweenSamples) {
  MetaFeed f;
  f.push_nav(nav(10 * kS, 46.0, 7.0, 1000.0));
  f.push_nav(nav(11 * kS, 46.1, 7.2, 1100.0));
  const FrameMeta m = f.at(10 * kS + kS / 4);
  ASSERT_TRUE(m.nav_valid);
  EXPECT_NEAR(rad2deg(m.position.lat_rad), 46.025, 1e-12);
  EXPECT_NEAR(rad2deg(m.position.lon_rad), 7.05, 1e-12);
  EXPECT_NEAR(m.position.alt_m, 1025.0, 1e-9);
  EXPECT_EQ(m.nav_interval_ns, kS);
  EXPECT_FALSE(m.attitude_valid);
  EXPECT_TRUE(m.flags & kNoAttitude);
}

TEST(MetaFeed, ExactSampleTimeGivesThatSample) {
  MetaFeed f;
  f.push_nav(nav(1 * kS, 1, 2, 3));
  f.push_nav(nav(2 * kS, 4, 5, 6));
  const FrameMeta m = f.at(2 * kS);
  ASSERT_TRUE(m.nav_valid);
  EXPECT_DOUBLE_EQ(m.position.alt_m, 6.0);
  EXPECT_EQ(m.nav_interval_ns, 0);
}

TEST(MetaFeed, NavAcrossTheAntimeridianTakesTheShortWay) {
  MetaFeed f;
  f.push_nav(nav(0, 10, 179.9, 0));
  f.push_nav(nav(kS, 10, -179.9, 0));
  const FrameMeta m = f.at(kS / 2);
  ASSERT_TRUE(m.nav_valid);
  EXPECT_NEAR(std::abs(rad2deg(m.position.lon_rad)), 180.0, 1e-9);
}

TEST(MetaFeed, AttitudeSlerpAcrossTheYawWrap) {
  MetaFeed f;
  f.push_attitude(att(0, 0, 0, 179.0));
  f.push_attitude(att(kS, 0, 0, -179.0));
  const FrameMeta mid = f.at(kS / 2);
  ASSERT_TRUE(mid.attitude_valid);
  EXPECT_NEAR(std::abs(rad2deg(mid.attitude().yaw)), 180.0, 1e-9);
  const FrameMeta q = f.at(kS / 4);
  EXPECT_NEAR(rad2deg(q.attitude().yaw), 179.5, 1e-9);
  const FrameMeta q3 = f.at(3 * kS / 4);
  EXPECT_NEAR(rad2deg(q3.attitude().yaw), -179.5, 1e-9);
}

TEST(MetaFeed, AttitudeSlerpIsTheGeodesic) {
  // Property over many random pairs: the interpolated rotation lies at fraction t of the angle
  // from a, and (1 - t) from b.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const auto a = att(0, 170 * u(rng), 80 * u(rng), 180 * u(rng));
    const auto b = att(kS, 170 * u(rng), 80 * u(rng), 180 * u(rng));
    MetaFeed f;
    f.push_attitude(a);
    f.push_attitude(b);
    const double t = 0.5 * (u(rng) + 1.0);
    const FrameMeta m = f.at(static_cast<UtcNs>(t * kS));
    ASSERT_TRUE(m.attitude_valid);
    const double total = a.q_BN.angularDistance(b.q_BN);
    const double t_used = std::floor(t * kS) / kS;
    EXPECT_NEAR(a.q_BN.angularDistance(m.q_BN), t_used * total, 1e-6);
    EXPECT_NEAR(b.q_BN.angularDistance(m.q_BN), (1 - t_used) * total, 1e-6);
  }
}

TEST(MetaFeed, GapBeyondMaxIsInvalidAndFlagged) {
  MetaFeedOptions o;
  o.nav_max_gap_ns = 2 * kS;
  o.attitude_max_gap_ns = kS / 2;
  MetaFeed f(o);
  f.push_nav(nav(0, 1, 1, 1));
  f.push_nav(nav(1 * kS, 1, 1, 1));
  f.push_nav(nav(5 * kS, 1, 1, 1));  // 4 s gap
  f.push_attitude(att(0, 0, 0, 0));
  f.push_attitude(att(kS / 2, 0, 0, 0));
  f.push_attitude(att(4 * kS, 0, 0, 0));  // 3.5 s gap
  const FrameMeta ok = f.at(kS / 4);
  EXPECT_TRUE(ok.valid());
  EXPECT_EQ(ok.flags, kMetaOk);
  const FrameMeta gap = f.at(3 * kS);
  EXPECT_FALSE(gap.nav_valid);
  EXPECT_FALSE(gap.attitude_valid);
  EXPECT_TRUE(gap.flags & kNavGap);
  EXPECT_TRUE(gap.flags & kAttitudeGap);
  EXPECT_EQ(gap.nav_interval_ns, 4 * kS);
  EXPECT_EQ(meta_flags_to_string(gap.flags), "nav_gap|attitude_gap");
  // A gap exactly at the maximum is still bridged.
  f.push_nav(nav(7 * kS, 1, 1, 1));
  EXPECT_TRUE(f.at(6 * kS).nav_valid);
}

TEST(MetaFeed, OutsideTheSpanIsInvalidUnlessWithinEdgeTolerance) {
  MetaFeedOptions o;
  MetaFeed f(o);
  f.push_nav(nav(10 * kS, 1, 1, 1));
  f.push_nav(nav(11 * kS, 1, 1, 2));
  EXPECT_TRUE(f.at(9 * kS).flags & kNavBeforeStart);
  EXPECT_TRUE(f.at(12 * kS).flags & kNavAfterEnd);
  EXPECT_FALSE(f.at(12 * kS).nav_valid);
  o.edge_tolerance_ns = kS / 10;
  MetaFeed g(o);
  g.push_nav(nav(10 * kS, 1, 1, 1));
  g.push_nav(nav(11 * kS, 1, 1, 2));
  const FrameMeta held = g.at(11 * kS + kS / 20);
  EXPECT_TRUE(held.nav_valid);
  EXPECT_DOUBLE_EQ(held.position.alt_m, 2.0);
  EXPECT_FALSE(g.at(11 * kS + kS / 5).nav_valid);
  EXPECT_TRUE(g.at(10 * kS - kS / 20).nav_valid);
}

TEST(MetaFeed, EmptyFeedFlagsNoMeta) {
  MetaFeed f;
  const FrameMeta m = f.at(0);
  EXPECT_FALSE(m.valid());
  EXPECT_EQ(m.flags, kNoNav | kNoAttitude);
}

TEST(MetaFeed, OutOfOrderSamplesAreSortedAndDuplicatesDropped) {
  MetaFeed f;
  EXPECT_EQ(f.push_nav(nav(0, 0, 0, 0)), PushResult::kAccepted);
  EXPECT_EQ(f.push_nav(nav(2 * kS, 0, 0, 20)), PushResult::kAccepted);
  EXPECT_EQ(f.push_nav(nav(1 * kS, 0, 0, 10)), PushResult::kOutOfOrder);
  EXPECT_EQ(f.push_nav(nav(1 * kS, 0, 0, 99)), PushResult::kDuplicate);
  EXPECT_EQ(f.stats().nav_out_of_order, 1);
  EXPECT_EQ(f.stats().nav_duplicates, 1);
  EXPECT_EQ(f.stats().nav_samples, 3);
  EXPECT_DOUBLE_EQ(f.at(kS).position.alt_m, 10.0);  // the first of the duplicates won
  EXPECT_NEAR(f.at(kS + kS / 2).position.alt_m, 15.0, 1e-9);
  EXPECT_EQ(f.at(kS + kS / 2).nav_interval_ns, kS);
}

TEST(MetaFeed, RejectsNonFiniteAndNoFixSamples) {
  MetaFeed f;
  EXPECT_EQ(f.push_nav(nav(0, std::nan(""), 0, 0)), PushResult::kRejected);
  NavSample nofix = nav(1, 1, 1, 1);
  nofix.fix = 1;
  EXPECT_EQ(f.push_nav(nofix), PushResult::kRejected);
  AttitudeSample zero;
  zero.q_BN = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(f.push_attitude(zero), PushResult::kRejected);
  EXPECT_EQ(f.stats().nav_rejected, 2);
  EXPECT_EQ(f.stats().attitude_rejected, 1);
  EXPECT_FALSE(f.nav_first().has_value());
}

TEST(MetaFeed, VelocityRatesAndFixInterpolation) {
  MetaFeed f;
  NavSample a = nav(0, 0, 0, 0), b = nav(kS, 0, 0, 0);
  a.vel_ned_mps = Eigen::Vector3d(10, 0, 0);
  b.vel_ned_mps = Eigen::Vector3d(20, 2, -1);
  a.fix = 4;
  b.fix = 3;
  f.push_nav(a);
  f.push_nav(b);
  AttitudeSample p = att(0, 0, 0, 0), q = att(kS, 0, 0, 10);
  p.body_rates_rps = Eigen::Vector3d(0, 0, 0.1);
  q.body_rates_rps = Eigen::Vector3d(0, 0, 0.3);
  f.push_attitude(p);
  f.push_attitude(q);
  const FrameMeta m = f.at(kS / 2);
  ASSERT_TRUE(m.vel_ned_mps);
  EXPECT_NEAR((*m.vel_ned_mps - Eigen::Vector3d(15, 1, -0.5)).norm(), 0, 1e-12);
  EXPECT_EQ(m.fix, 3);
  ASSERT_TRUE(m.body_rates_rps);
  EXPECT_NEAR(m.body_rates_rps->z(), 0.2, 1e-12);
  EXPECT_NEAR(rad2deg(m.attitude().yaw), 5.0, 1e-9);
}

TEST(MetaFeed, DropBeforeKeepsTheBracketingSample) {
  MetaFeed f;
  for (int i = 0; i < 10; ++i) f.push_nav(nav(i * kS, 0, 0, i));
  f.drop_before(5 * kS + kS / 2);
  EXPECT_EQ(f.nav_first(), 5 * kS);
  EXPECT_NEAR(f.at(5 * kS + kS / 2).position.alt_m, 5.5, 1e-9);
}

TEST(MetaFeed, ExtremeTimestampsDoNotOverflow) {
  MetaFeed f;
  f.push_nav(nav(std::numeric_limits<std::int64_t>::min(), 0, 0, 0));
  f.push_nav(nav(std::numeric_limits<std::int64_t>::max(), 0, 0, 1));
  const FrameMeta m = f.at(0);
  EXPECT_FALSE(m.nav_valid);
  EXPECT_TRUE(m.flags & kNavGap);
}

}  // namespace
}  // namespace aotrack::core
