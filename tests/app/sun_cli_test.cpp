// The `aotrack sun` and `aotrack demo` command lines, run as a user would.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/app/run_command.h"

namespace aotrack {
namespace {

using test::run_command;

const std::string kBin = AOTRACK_BINARY;

TEST(SunCli, ReproducesTheSpaExample) {
  const auto r = run_command(kBin +
                             " sun --utc 2003-10-17T19:30:30Z --lat 39.742476 --lon -105.1786 "
                             "--alt 1830.14 --pressure 820 --temp 11 --delta-t 67 --delta-ut1 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("julian_day").get<double>(), 2452930.312847, 1e-6);
  EXPECT_NEAR(j.at("zenith_deg").get<double>(), 50.11162, 1e-5);
  EXPECT_NEAR(j.at("azimuth_deg").get<double>(), 194.34024, 1e-5);
  EXPECT_NEAR(j.at("elevation_deg").get<double>(), 90 - 50.11162, 1e-5);
  EXPECT_GT(j.at("elevation_deg").get<double>(), j.at("elevation_airless_deg").get<double>());
  // The same instant written in local time with its offset.
  const auto local = run_command(kBin +
                                 " sun --utc 2003-10-17T12:30:30-07:00 --lat 39.742476 "
                                 "--lon -105.1786 --alt 1830.14 --pressure 820 --temp 11 "
                                 "--delta-t 67");
  ASSERT_EQ(local.exit_code, 0) << local.err;
  EXPECT_NEAR(nlohmann::json::parse(local.out).at("zenith_deg").get<double>(), 50.11162, 1e-5);
}

TEST(SunCli, DefaultsUsePolynomialDeltaT) {
  const auto r = run_command(kBin + " sun --utc 2003-10-17T19:30:30Z --lat 39.742476 "
                                    "--lon -105.1786 --alt 1830.14");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("delta_t_s").get<double>(), 64.5, 1.0);
  // Refraction at 1013 mbar / 15 C is larger than at 820 mbar / 11 C: zenith a bit smaller.
  EXPECT_NEAR(j.at("zenith_deg").get<double>(), 50.11162, 0.01);
}

TEST(SunCli, FlareLineWithAttitude) {
  // Sun at azimuth ~194, elevation ~40: heading 194 puts it straight ahead, above the centre,
  // so the flare line is vertical (alpha 90) with the sun on the positive (upper) side.
  const auto r = run_command(kBin +
                             " sun --utc 2003-10-17T19:30:30Z --lat 39.742476 --lon -105.1786 "
                             "--alt 1830.14 --roll 0 --pitch 0 --yaw 194.34 --hfov-deg 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = nlohmann::json::parse(r.out).at("flare_line");
  EXPECT_NEAR(f.at("alpha_deg").get<double>(), 90.0, 0.05);
  EXPECT_EQ(f.at("sun_side").get<std::string>(), "positive");
  EXPECT_TRUE(f.at("sun_in_fov").get<bool>());
  EXPECT_NEAR(f.at("sun_off_axis_deg").get<double>(), 39.9, 0.1);
}

TEST(SunCli, BadInputNamesTheArgumentAndExits2) {
  struct Case {
    std::string args;
    std::string must_name;
  };
  const std::string place = " --lat 39.7 --lon -105.1 --alt 1830";
  const Case cases[] = {
      {" sun --utc 2003-10-17T19:30:30" + place, "--utc"},          // no zone
      {" sun --utc yesterday" + place, "--utc"},                    // unparseable
      {" sun --utc 2003-10-17T19:30:30Z --lat 95 --lon 0 --alt 0", "--lat"},
      {" sun --utc 2003-10-17T19:30:30Z --lat 10 --lon 0", "--alt"},  // missing value
      {" sun --utc 2003-10-17T19:30:30Z --lat abc --lon 0 --alt 0", "--lat"},
      {" sun --utc 7000-01-01T00:00:00Z" + place, "--utc"},         // outside SPA range
      {" sun --utc 2003-10-17T19:30:30Z" + place + " --roll 3", "--roll"},
      {" sun --utc 2003-10-17T19:30:30Z" + place + " --pressure -5", "--pressure"},
  };
  for (const Case& c : cases) {
    const auto r = run_command(kBin + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.must_name), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(SunCli, HelpDescribesEveryOption) {
  const auto r = run_command(kBin + " sun --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt : {"--utc", "--lat", "--lon", "--alt", "--pressure", "--temp", "--delta-t",
                          "--delta-ut1", "--roll", "--pitch", "--yaw", "--hfov-deg"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
  EXPECT_EQ(run_command(kBin + " --help").exit_code, 0);
}

TEST(DemoCli, PrintsSunAndFlareLine) {
  const auto r = run_command(kBin + " demo");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // README of the G1000 log: sun at azimuth 241-252 deg, elevation 38 -> 30 deg.
  const double az = j.at("sun").at("azimuth_deg").get<double>();
  const double el = j.at("sun").at("elevation_deg").get<double>();
  EXPECT_GT(az, 235);
  EXPECT_LT(az, 255);
  EXPECT_GT(el, 28);
  EXPECT_LT(el, 40);
  EXPECT_TRUE(j.at("sun").contains("flare_line"));
}

}  // namespace
}  // namespace aotrack
