// `aotrack import g1000|ulog` and `aotrack info`, run as a user would.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/app/run_command.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kBin = AOTRACK_BINARY;
const fs::path kData = fs::path(AOTRACK_SHARED_DATA_DIR) / "flight_logs";

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  return d;
}

TEST(ImportCli, G1000ThenInfo) {
  const fs::path log = kData / "g1000_sr22t_log_220825_142831_LSZC.csv";
  if (!fs::exists(log)) GTEST_SKIP() << "real G1000 log not found at " << log;
  const fs::path out = fresh("cli_g1000");
  const auto r = run_command(kBin + " import g1000 " + log.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3168 nav samples, 3201 attitude samples"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(":3235: warning: last row cut short"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "sequence.yaml"));
  const auto info = run_command(kBin + " info " + out.string());
  ASSERT_EQ(info.exit_code, 0) << info.out << info.err;
  EXPECT_NE(info.out.find("altitude ellipsoid"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("3168 samples, 2022-08-25T14:28:31Z .. 2022-08-25T15:26:19Z (3468.0 s)"),
            std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find("problems: 0 errors, 0 warnings"), std::string::npos) << info.out;
  // Importing again into the same directory needs --overwrite.
  const auto again = run_command(kBin + " import g1000 " + log.string() + " --out " + out.string());
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("not empty"), std::string::npos) << again.err;
}

TEST(ImportCli, UlogThenInfo) {
  const fs::path log = kData / "px4_sample_log_small.ulg";
  if (!fs::exists(log)) GTEST_SKIP() << "PX4 sample log not found at " << log;
  const fs::path out = fresh("cli_ulog");
  const auto r = run_command(kBin + " import ulog " + log.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("32 nav samples, 1298 attitude samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("best fix 3"), std::string::npos) << r.out;
  const auto info = run_command(kBin + " info " + out.string());
  EXPECT_EQ(info.exit_code, 0) << info.out;
  EXPECT_NE(info.out.find("1298 samples"), std::string::npos) << info.out;
}

TEST(ImportCli, UsageErrors) {
  const auto no_file = run_command(kBin + " import g1000 /no/such/log.csv --out /tmp/x");
  EXPECT_EQ(no_file.exit_code, 2);
  EXPECT_NE(no_file.err.find("/no/such/log.csv"), std::string::npos) << no_file.err;
  const auto no_out = run_command(kBin + " import ulog " + (kData / "x.ulg").string());
  EXPECT_EQ(no_out.exit_code, 2);
  const auto no_sub = run_command(kBin + " import");
  EXPECT_EQ(no_sub.exit_code, 2);
  const auto help = run_command(kBin + " import g1000 --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--out"), std::string::npos);
  EXPECT_NE(help.out.find("--overwrite"), std::string::npos);
}

TEST(InfoCli, ReportsProblemsWithFileAndLineAndFails) {
  const fs::path dir = fresh("cli_info_bad");
  fs::create_directories(dir);
  {
    std::ofstream y(dir / "sequence.yaml");
    y << "format_version: 1\nname: bad\nstart_utc: 2022-08-25T14:00:00Z\n"
         "nav: {altitude_reference: ellipsoid}\nattitude: {}\n";
    std::ofstream n(dir / "nav.csv");
    n << "utc_ns,lat_deg,lon_deg,alt_m\n1,46,7,500\n2,46,seven,500\n";
    std::ofstream a(dir / "attitude.csv");
    a << "utc_ns,roll_deg,pitch_deg\n1,0,0\n";
  }
  const auto r = run_command(kBin + " info " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("nav.csv:3: column 'lon_deg': expected a number, got 'seven'"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("attitude.csv:1: missing required column 'yaw_deg'"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("problems: 2 errors"), std::string::npos) << r.out;

  std::ofstream(dir / "sequence.yaml") << "format_version: 1\nname: bad\nstart_utc: 12\n";
  const auto y = run_command(kBin + " info " + dir.string());
  EXPECT_EQ(y.exit_code, 1);
  EXPECT_NE(y.out.find("sequence.yaml:3: key 'start_utc'"), std::string::npos) << y.out;
}

}  // namespace
}  // namespace aotrack
