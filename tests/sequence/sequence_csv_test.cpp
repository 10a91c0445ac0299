#include "sequence/sequence_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "core/angles.h"

namespace aotrack::sequence {
namespace {

namespace fs = std::filesystem;

fs::path tmp(const std::string& name) { return fs::path(::testing::TempDir()) / name; }

bool has_warning(const core::Diagnostics& w, const std::string& needle, int line) {
  for (const auto& d : w) {
    if (d.message.find(needle) != std::string::npos && (line == 0 || d.line == line)) return true;
  }
  return false;
}

// ---- round trips ----

TEST(SequenceCsvRoundTrip, Nav) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<core::NavSample> rows;
  for (int i = 0; i < 200; ++i) {
    core::NavSample s;
    s.utc_ns = 1661437648000000000 + i * 200'000'000LL + 17;
    s.position = core::Geodetic::from_deg(89.9 * u(rng), 179.9 * u(rng), 5000 * (u(rng) + 1));
    if (i % 3 != 0) s.vel_ned_mps = Eigen::Vector3d(60 * u(rng), 60 * u(rng), 5 * u(rng));
    if (i % 4 != 0) s.fix = i % 7;
    rows.push_back(s);
  }
  ASSERT_TRUE(write_nav_csv(tmp("nav_rt.csv"), rows));
  auto back = read_nav_csv(tmp("nav_rt.csv"));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->rows.size(), rows.size());
  EXPECT_TRUE(back->warnings.empty());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& a = rows[i];
    const auto& b = back->rows[i];
    EXPECT_EQ(a.utc_ns, b.utc_ns);
    EXPECT_NEAR(a.position.lat_rad, b.position.lat_rad, core::deg2rad(0.6e-9));
    EXPECT_NEAR(a.position.lon_rad, b.position.lon_rad, core::deg2rad(0.6e-9));
    EXPECT_NEAR(a.position.alt_m, b.position.alt_m, 0.6e-4);
    ASSERT_EQ(a.vel_ned_mps.has_value(), b.vel_ned_mps.has_value());
    if (a.vel_ned_mps) {
      EXPECT_LT((*a.vel_ned_mps - *b.vel_ned_mps).norm(), 1e-6);
    }
    EXPECT_EQ(a.fix, b.fix);
  }
}

TEST(SequenceCsvRoundTrip, AttitudeIncludingRatesAndWrap) {
  std::vector<core::AttitudeSample> rows;
  for (int i = 0; i < 100; ++i) {
    auto s = core::AttitudeSample::from_euler(
        1000 + i, core::EulerZYX::from_deg(-179 + 3.5 * i, -80 + 1.6 * i, -180 + 3.6 * i));
    if (i % 2) s.body_rates_rps = Eigen::Vector3d(0.1 * i, -0.02 * i, 0.3);
    rows.push_back(s);
  }
  ASSERT_TRUE(write_attitude_csv(tmp("att_rt.csv"), rows));
  auto back = read_attitude_csv(tmp("att_rt.csv"));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].utc_ns, back->rows[i].utc_ns);
    EXPECT_LT(rows[i].q_BN.angularDistance(back->rows[i].q_BN), 1e-9);
    ASSERT_EQ(rows[i].body_rates_rps.has_value(), back->rows[i].body_rates_rps.has_value());
    if (rows[i].body_rates_rps) {
      EXPECT_LT((*rows[i].body_rates_rps - *back->rows[i].body_rates_rps).norm(), 1e-7);
    }
  }
}

TEST(SequenceCsvRoundTrip, TimestampsWithAndWithoutFile) {
  std::vector<core::FrameTimestamp> rows = {{0, 100, "", 0}, {2, 300, "", 0}, {7, 800, "", 0}};
  ASSERT_TRUE(write_timestamps_csv(tmp("ts1.csv"), rows));
  auto b1 = read_timestamps_csv(tmp("ts1.csv"));
  ASSERT_TRUE(b1);
  ASSERT_EQ(b1->rows.size(), 3u);
  EXPECT_EQ(b1->rows[2].frame_index, 7);
  EXPECT_EQ(b1->rows[2].utc_ns, 800);
  EXPECT_EQ(b1->rows[2].line, 4);
  rows[1].file = "img, two.png";
  ASSERT_TRUE(write_timestamps_csv(tmp("ts2.csv"), rows));
  auto b2 = read_timestamps_csv(tmp("ts2.csv"));
  ASSERT_TRUE(b2);
  EXPECT_EQ(b2->rows[1].file, "img, two.png");
  EXPECT_EQ(b2->rows[0].file, "");
}

TEST(SequenceCsvRoundTrip, TruthFiles) {
  std::vector<OwnshipTruthRow> own = {{5, core::Geodetic::from_deg(46.5, 7.25, 1500.5),
                                       core::EulerZYX::from_deg(1, 2, -179.5),
                                       Eigen::Vector3d(50, -1, 0.5)}};
  ASSERT_TRUE(write_ownship_truth_csv(tmp("own.csv"), own));
  auto o = read_ownship_truth_csv(tmp("own.csv"));
  ASSERT_TRUE(o) << o.error().message;
  ASSERT_EQ(o->rows.size(), 1u);
  EXPECT_NEAR(o->rows[0].attitude.yaw, core::deg2rad(-179.5), 1e-10);
  EXPECT_TRUE(o->rows[0].vel_ned_mps.has_value());

  std::vector<IntruderTruthRow> intr = {
      {5, "A", core::Geodetic::from_deg(46.6, 7.3, 1500), 11.0, std::nullopt},
      {5, "4B,1A2C", core::Geodetic::from_deg(46.4, 7.2, 1600), 15.5, std::nullopt}};
  ASSERT_TRUE(write_intruders_truth_csv(tmp("intr.csv"), intr));
  auto in = read_intruders_truth_csv(tmp("intr.csv"));
  ASSERT_TRUE(in) << in.error().message;
  ASSERT_EQ(in->rows.size(), 2u);
  EXPECT_EQ(in->rows[1].id, "4B,1A2C");
  EXPECT_DOUBLE_EQ(in->rows[1].wingspan_m, 15.5);

  FlareTruthRow f;
  f.frame_index = 3;
  f.camera = "left";
  f.utc_ns = 77;
  f.alpha_true_rad = core::deg2rad(123.456);
  f.sun_off_axis_rad = core::deg2rad(20);
  f.sun_in_image = true;
  f.sun_px = Eigen::Vector2d(100.25, -40.5);
  f.ghost_count = 2;
  FlareTruthRow f2 = f;
  f2.frame_index = 4;
  f2.sun_px.reset();
  f2.sun_in_image = false;
  f2.ghost_count = 0;
  ASSERT_TRUE(write_flare_truth_csv(tmp("flare.csv"), {f, f2}));
  auto fl = read_flare_truth_csv(tmp("flare.csv"));
  ASSERT_TRUE(fl) << fl.error().message;
  ASSERT_EQ(fl->rows.size(), 2u);
  EXPECT_NEAR(fl->rows[0].alpha_true_rad, f.alpha_true_rad, 1e-10);
  EXPECT_EQ(fl->rows[0].sun_px->x(), 100.25);
  EXPECT_FALSE(fl->rows[1].sun_px.has_value());
  EXPECT_EQ(fl->rows[0].ghost_count, 2);

  std::vector<FlareGhostTruthRow> g = {{3, "left", 0, {10.5, 20.25}, 4.0, -0.5, 0.2},
                                       {3, "left", 1, {30, 40}, 2.5, 1.7, 0.05}};
  ASSERT_TRUE(write_flare_ghosts_truth_csv(tmp("ghosts.csv"), g));
  auto gb = read_flare_ghosts_truth_csv(tmp("ghosts.csv"));
  ASSERT_TRUE(gb) << gb.error().message;
  ASSERT_EQ(gb->rows.size(), 2u);
  EXPECT_EQ(gb->rows[1].ghost, 1);
  EXPECT_DOUBLE_EQ(*gb->rows[0].magnification, -0.5);

  std::vector<VisibilityTruthRow> v = {
      {3, "left", 77, "A", {1600.125, 1200.5}, true, 2500, false, 3.5},
      {3, "left", 77, "B", {-50, 20}, false, 9000, std::nullopt, std::nullopt}};
  ASSERT_TRUE(write_visibility_truth_csv(tmp("vis.csv"), v));
  auto vb = read_visibility_truth_csv(tmp("vis.csv"));
  ASSERT_TRUE(vb) << vb.error().message;
  ASSERT_EQ(vb->rows.size(), 2u);
  EXPECT_TRUE(vb->rows[0].in_view);
  EXPECT_EQ(vb->rows[0].pixel.x(), 1600.125);
  EXPECT_EQ(vb->rows[0].occluded, std::optional<bool>(false));
  EXPECT_FALSE(vb->rows[1].occluded.has_value());
  EXPECT_FALSE(vb->rows[1].wingspan_px.has_value());
}

// ---- malformed input ----

TEST(SequenceCsvMalformed, MissingRequiredColumnNamesFileLineAndColumn) {
  auto r = parse_nav_csv("# nav\nutc_ns,lat_deg,alt_m\n1,2,3\n", "nav.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("nav.csv:2:"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("'lon_deg'"), std::string::npos) << r.error().message;
}

TEST(SequenceCsvMalformed, NonNumericFieldNamesLineAndColumn) {
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m\n1,46,7,500\n2,forty,7,500\n", "nav.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("nav.csv:3:"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("'lat_deg'"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("forty"), std::string::npos) << r.error().message;
}

TEST(SequenceCsvMalformed, NanIsRejected) {
  auto r = parse_attitude_csv("utc_ns,roll_deg,pitch_deg,yaw_deg\n1,0,nan,3\n", "att.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("att.csv:2:"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("'pitch_deg'"), std::string::npos) << r.error().message;
}

TEST(SequenceCsvMalformed, OutOfRangeValueNamesRange) {
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m\n1,91,7,500\n", "nav.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("outside [-90, 90]"), std::string::npos) << r.error().message;
}

TEST(SequenceCsvMalformed, TimeBackwardsAndDuplicatesAreWarningsWithLines) {
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m\n10,1,1,1\n30,1,1,1\n20,1,1,1\n20,1,1,1\n",
                         "nav.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->rows.size(), 4u);
  EXPECT_TRUE(has_warning(r->warnings, "backwards", 4));
  EXPECT_TRUE(has_warning(r->warnings, "same time", 5));
}

TEST(SequenceCsvMalformed, FrameTimeBackwardsIsAnError) {
  auto r = parse_timestamps_csv("frame_index,utc_ns\n0,100\n1,90\n", "timestamps.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("timestamps.csv:3:"), std::string::npos) << r.error().message;
  auto r2 = parse_timestamps_csv("frame_index,utc_ns\n5,100\n5,200\n", "timestamps.csv");
  ASSERT_FALSE(r2);
  EXPECT_NE(r2.error().message.find("frame_index"), std::string::npos);
}

TEST(SequenceCsvMalformed, TruncatedLastRowIsSkippedWithWarning) {
  // Fewer fields on the last line (power cut while logging).
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m\n1,46,7,500\n2,46.1", "nav.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->rows.size(), 1u);
  EXPECT_TRUE(has_warning(r->warnings, "cut short", 3));
  // A number cut in the middle of the last field without newline.
  auto r2 = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m\n1,46,7,500\n2,46,7,5e", "nav.csv");
  ASSERT_TRUE(r2) << r2.error().message;
  EXPECT_EQ(r2->rows.size(), 1u);
  EXPECT_TRUE(has_warning(r2->warnings, "cut short", 3));
}

TEST(SequenceCsvMalformed, ShortRowInTheMiddleIsAnError) {
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m\n1,46\n2,46,7,500\n", "nav.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("nav.csv:2:"), std::string::npos) << r.error().message;
}

TEST(SequenceCsvMalformed, PartialVelocityTripleIsAnError) {
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m,vn_mps,ve_mps,vd_mps\n1,46,7,500,1,,\n",
                         "nav.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("all three"), std::string::npos) << r.error().message;
}

TEST(SequenceCsvMalformed, UnknownColumnsWarnOnce) {
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m,hdop\n1,46,7,500,0.9\n", "nav.csv");
  ASSERT_TRUE(r);
  EXPECT_TRUE(has_warning(r->warnings, "'hdop'", 1));
}

TEST(SequenceCsvMalformed, EmptyAndHeaderOnlyFiles) {
  EXPECT_FALSE(parse_nav_csv("", "nav.csv"));
  auto r = parse_nav_csv("utc_ns,lat_deg,lon_deg,alt_m\n", "nav.csv");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->rows.empty());
}

TEST(SequenceCsvMalformed, FrameFileEscapingTheFolderIsRejected) {
  auto r = parse_timestamps_csv("frame_index,utc_ns,file\n0,1,../../etc/passwd\n", "ts.csv");
  ASSERT_FALSE(r);
}

}  // namespace
}  // namespace aotrack::sequence
