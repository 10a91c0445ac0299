// Ownship programme and intruder encounter geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "sim/intruder_track.h"
#include "sim/ownship_trajectory.h"

namespace aotrack::sim {
namespace {

Scenario base() {
  Scenario s;
  s.start = core::Geodetic::from_deg(47.0, 8.0, 1500.0);
  s.ownship.speed_mps = 60.0;
  s.ownship.heading_rad = core::deg2rad(250.0);
  s.ownship.turbulence_rad = 0.0;
  return s;
}

TEST(OwnshipTrajectory, LevelFlightKeepsHeadingSpeedAndAltitude) {
  const Scenario s = base();
  const auto t = OwnshipTrajectory::from_programme(s, 30.0);
  const OwnshipState a = t.at(0.0);
  const OwnshipState b = t.at(30.0);
  EXPECT_NEAR(core::slant_distance_m(a.position, b.position), 1800.0, 1.0);
  EXPECT_NEAR(b.position.alt_m, 1500.0, 0.01);
  EXPECT_NEAR(core::rad2deg(core::wrap_pi(b.euler().yaw - s.ownship.heading_rad)), 0.0, 1e-6);
  EXPECT_NEAR(b.euler().roll, 0.0, 1e-9);
}

TEST(OwnshipTrajectory, HeadingCorrectionBanksWithinLimitsAndSettles) {
  Scenario s = base();
  Manoeuvre m;
  m.kind = Manoeuvre::Kind::kHeadingChange;
  m.at_s = 2.0;
  m.delta_rad = core::deg2rad(5.0);
  s.ownship.manoeuvres = {m};
  const auto t = OwnshipTrajectory::from_programme(s, 40.0);
  double max_bank = 0.0;
  double max_rate = 0.0;
  for (std::size_t i = 1; i < t.samples().size(); ++i) {
    const double r0 = t.samples()[i - 1].euler().roll;
    const double r1 = t.samples()[i].euler().roll;
    max_bank = std::max(max_bank, std::abs(r1));
    max_rate = std::max(max_rate, std::abs(r1 - r0) / 0.01);
  }
  EXPECT_GT(max_bank, core::deg2rad(2.0));  // a visible bank transition
  EXPECT_LE(max_bank, s.ownship.max_bank_rad + 1e-9);
  EXPECT_LE(max_rate, s.ownship.roll_rate_rps + 1e-6);
  EXPECT_NEAR(core::rad2deg(core::wrap_pi(t.at(40.0).euler().yaw - s.ownship.heading_rad)), 5.0,
              0.2);
  EXPECT_NEAR(t.at(40.0).euler().roll, 0.0, core::deg2rad(0.3));
}

TEST(OwnshipTrajectory, TurnAndClimb) {
  Scenario s = base();
  Manoeuvre turn;
  turn.kind = Manoeuvre::Kind::kTurn;
  turn.at_s = 0.0;
  turn.rate_rps = core::deg2rad(3.0);
  turn.duration_s = 20.0;
  Manoeuvre climb;
  climb.kind = Manoeuvre::Kind::kClimb;
  climb.at_s = 0.0;
  climb.vs_mps = 3.0;
  climb.duration_s = 30.0;
  s.ownship.manoeuvres = {turn, climb};
  const auto t = OwnshipTrajectory::from_programme(s, 60.0);
  EXPECT_NEAR(core::rad2deg(core::wrap_pi(t.at(60.0).euler().yaw - s.ownship.heading_rad)), 60.0,
              2.0);
  EXPECT_NEAR(t.at(60.0).position.alt_m - 1500.0, 90.0, 8.0);
}

struct Encounter {
  Intruder::Geometry geometry;
  double bearing_deg, elevation_deg, speed_mps, miss_m, miss_dir_deg;
};

class IntruderGeometry : public ::testing::TestWithParam<Encounter> {};

TEST_P(IntruderGeometry, MissDistanceAtCpaAndConstantBearing) {
  const Encounter e = GetParam();
  const Scenario s = base();
  const auto own = OwnshipTrajectory::from_programme(s, 60.0);
  Intruder in;
  in.geometry = e.geometry;
  in.bearing_rad = core::deg2rad(e.bearing_deg);
  in.elevation_rad = core::deg2rad(e.elevation_deg);
  in.speed_mps = e.speed_mps;
  in.miss_distance_m = e.miss_m;
  in.miss_direction_rad = core::deg2rad(e.miss_dir_deg);
  in.t_cpa_s = 40.0;
  auto tr = IntruderTrack::solve(in, own);
  ASSERT_TRUE(tr.ok()) << tr.error().message;
  EXPECT_NEAR(tr->vel_ned_mps().norm(), e.speed_mps, 1e-9);
  auto range = [&](double t) {
    return (tr->position_ecef(t) - core::ecef_from_geodetic(own.at(t).position)).norm();
  };
  EXPECT_NEAR(range(40.0), e.miss_m, 0.5);
  // The closest approach is at t_cpa.
  double best_t = 0;
  double best = 1e18;
  for (double t = 30.0; t <= 50.0; t += 0.01) {
    if (range(t) < best) {
      best = range(t);
      best_t = t;
    }
  }
  EXPECT_NEAR(best_t, 40.0, 0.05);
  // Constant bearing: without the miss offset r_cpa, the relative position lies on the approach
  // line at every time (the ownship flies straight here).
  const core::LocalNed ned(own.at(40.0).position);
  auto rel = [&](double t) {
    return (ned.ned_from_ecef(tr->position_ecef(t)) -
            ned.ned_from_ecef(core::ecef_from_geodetic(own.at(t).position)))
        .eval();
  };
  const Eigen::Vector3d r_cpa = rel(40.0);
  EXPECT_NEAR(r_cpa.dot(tr->approach_dir_ned()), 0.0, 0.5);  // miss vector normal to the LOS
  for (double t : {0.0, 10.0, 30.0}) {
    const Eigen::Vector3d l = (rel(t) - r_cpa).normalized();
    EXPECT_LT(std::acos(std::min(1.0, l.dot(tr->approach_dir_ned()))), core::deg2rad(0.3)) << t;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Geometries, IntruderGeometry,
    ::testing::Values(Encounter{Intruder::Geometry::kHeadOn, 0, 0, 55, 100, 0},
                      Encounter{Intruder::Geometry::kHeadOn, 10, -4, 50, 80, 180},
                      Encounter{Intruder::Geometry::kCrossing, 50, 2, 60, 150, 90},
                      Encounter{Intruder::Geometry::kCrossing, -45, 0, 50, 200, -30},
                      Encounter{Intruder::Geometry::kOvertaking, 0, 1, 30, 60, 0},
                      Encounter{Intruder::Geometry::kBearing, 120, 0, 90, 100, 0}));

TEST(IntruderTrack, ImpossibleGeometryIsAnError) {
  const Scenario s = base();
  const auto own = OwnshipTrajectory::from_programme(s, 60.0);
  Intruder in;
  in.id = "slow";
  in.geometry = Intruder::Geometry::kOvertaking;
  in.speed_mps = 80.0;  // faster than the ownship: cannot be overtaken
  auto tr = IntruderTrack::solve(in, own);
  ASSERT_FALSE(tr.ok());
  EXPECT_NE(tr.error().message.find("slow"), std::string::npos);
  in.geometry = Intruder::Geometry::kBearing;
  in.bearing_rad = core::deg2rad(170.0);
  in.speed_mps = 20.0;  // too slow to catch up from behind
  EXPECT_FALSE(IntruderTrack::solve(in, own).ok());
}

}  // namespace
}  // namespace aotrack::sim
