// `aotrack sim` on the command line: renders a tiny scenario; bad arguments and bad scenario
// files exit 2 with one line naming the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/app/run_command.h"

namespace {

namespace fs = std::filesystem;

fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(::testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p;
}

const char* kTiny = R"(name: cli
duration_s: 0.1
start_utc: 2022-08-25T16:45:00Z
start: {lat_deg: 47.0, lon_deg: 7.8, alt_m: 2300}
ownship: {heading_deg: 243}
intruders:
  - {id: A, geometry: head_on, t_cpa_s: 20, miss_distance_m: 50}
)";

TEST(SimCli, RendersATinyScenario) {
  const fs::path sc = write_scenario("cli_tiny.yaml", kTiny);
  const fs::path out = fs::path(::testing::TempDir()) / "aotrack_sim_cli_out";
  fs::remove_all(out);
  const auto r =
      aotrack::test::run_command(std::string(AOTRACK_BINARY) + " sim " + sc.string() + " --out " +
                                 out.string() + " --size 96x72 --camera right");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("frames"), std::string::npos) << r.err;  // progress and summary
  EXPECT_TRUE(fs::exists(out / "sequence.yaml"));
  EXPECT_TRUE(fs::exists(out / "frames/right/000001.png"));
  EXPECT_FALSE(fs::exists(out / "frames/left"));
}

TEST(SimCli, BadSizeIsAUsageError) {
  const fs::path sc = write_scenario("cli_tiny2.yaml", kTiny);
  const auto r = aotrack::test::run_command(std::string(AOTRACK_BINARY) + " sim " + sc.string() +
                                            " --out /tmp/aotrack_never --size 96by72");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
}

TEST(SimCli, BadScenarioNamesFileAndLine) {
  const fs::path sc = write_scenario("cli_bad.yaml", std::string(kTiny) + "sensor: {bits: 12}\n");
  const auto r = aotrack::test::run_command(std::string(AOTRACK_BINARY) + " sim " + sc.string() +
                                            " --out /tmp/aotrack_never");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cli_bad.yaml:8"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sensor.bits"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("/tmp/aotrack_never"));
}

}  // namespace
