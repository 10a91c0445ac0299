// End to end: simulate a short encounter with `aotrack sim`, replay it through the daemon
// (`aotrack run`) and check the tracks: the threaded pipeline gives the same tracks as the
// deterministic sequential mode, and the intruder gets a valid track.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/app/run_command.h"
#include "tests/file_text.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
using test::run_command;
using test::slurp;

const std::string kBin = AOTRACK_BINARY;
const fs::path kSrc = AOTRACK_SOURCE_DIR;

class ReplayPipeline : public ::testing::Test {
 protected:
  // ctest runs each test case as its own process, possibly in parallel: a directory per process.
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / ("aotrack_replay_it_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static void simulate() {
    const auto r = run_command(
        kBin + " sim " + (kSrc / "tests/data/scenarios/short_headon.yaml").string() + " --out " +
        (dir_ / "seq").string() + " --size 640x480 --camera left --quiet --overwrite");
    sim_ok_ = r.exit_code == 0;
    sim_err_ = r.err;
  }
  static std::string run_daemon(const std::string& extra, const fs::path& tracks,
                                const fs::path& summary, int& exit_code) {
    const auto r =
        run_command(kBin + " run --config " + (kSrc / "config/aotrack.yaml").string() +
                    " --source replay:" + (dir_ / "seq").string() + " --speed max --tracks " +
                    tracks.string() + " --summary-json " + summary.string() + " " + extra);
    exit_code = r.exit_code;
    return r.err;
  }
  static fs::path dir_;
  static bool sim_ok_;
  static std::string sim_err_;
};
fs::path ReplayPipeline::dir_;
bool ReplayPipeline::sim_ok_ = false;
std::string ReplayPipeline::sim_err_;

TEST_F(ReplayPipeline, ThreadedEqualsSequentialAndTracksTheIntruder) {
  simulate();
  ASSERT_TRUE(sim_ok_) << sim_err_;
  int rc = 0;
  const std::string err_seq =
      run_daemon("--sequential", dir_ / "seq.jsonl", dir_ / "seq_summary.json", rc);
  ASSERT_EQ(rc, 0) << err_seq;
  const std::string err_thr = run_daemon("", dir_ / "thr.jsonl", dir_ / "thr_summary.json", rc);
  ASSERT_EQ(rc, 0) << err_thr;
  const std::string seq_tracks = slurp(dir_ / "seq.jsonl");
  EXPECT_FALSE(seq_tracks.empty());
  EXPECT_EQ(seq_tracks, slurp(dir_ / "thr.jsonl")) << "threaded and sequential tracks differ";

  const auto summary = nlohmann::json::parse(slurp(dir_ / "thr_summary.json"));
  EXPECT_EQ(summary["frames"]["completed"], 51);    // 0 .. 5 s inclusive at 10 Hz
  EXPECT_EQ(summary["frames"]["dropped_late"], 0);  // --speed max has no deadline
  EXPECT_EQ(summary["frames"]["failed"], 0);
  // The daemon reports operations; the scoring against the recording's truth is eval tracks'.
  EXPECT_FALSE(summary.contains("truth")) << summary.dump(2);
  const auto scored =
      run_command(kBin + " eval tracks --sequence " + (dir_ / "seq").string() + " --tracks " +
                  (dir_ / "thr.jsonl").string() + " --json " + (dir_ / "eval.json").string());
  ASSERT_EQ(scored.exit_code, 0) << scored.err;
  const auto ev = nlohmann::json::parse(slurp(dir_ / "eval.json"));
  const auto& intr = ev["intruders"];
  ASSERT_EQ(intr.size(), 1u);
  ASSERT_FALSE(intr[0]["first_valid_track"].is_null()) << ev.dump(2);
  EXPECT_GT(intr[0]["first_valid_track"]["distance_m"].get<double>(), 300.0);
  EXPECT_GT(intr[0]["first_valid_track"]["ttc_s"].get<double>(), 3.0);
  // The simulator's flat ground reached the ground filter and the horizon through sequence.yaml.
  EXPECT_NE(summary["terrain"].get<std::string>().find("flat ground 450 m"), std::string::npos)
      << summary["terrain"];
  // Per-stage statistics are filled in.
  EXPECT_EQ(summary["stages"]["flare"]["latency"]["count"], 51);
  EXPECT_GT(summary["end_to_end"]["p99_ms"].get<double>(), 0.0);
}

TEST_F(ReplayPipeline, BadConfigAndSourceAreUsageErrors) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "cameras:\n  - id: nose\n    file: "
                     << (kSrc / "config/cameras/nose_pod_8mp.yaml").string()
                     << "\npipeline:\n  deadline_ms: 0\n";
  auto r = run_command(kBin + " run --config " + bad.string() +
                       " --source replay:" + (dir_ / "seq").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pipeline.deadline_ms"), std::string::npos) << r.err;
  r = run_command(kBin + " run --config " + (kSrc / "config/aotrack.yaml").string() +
                  " --source camera0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("replay:DIR"), std::string::npos) << r.err;
  r = run_command(kBin + " run --config " + (kSrc / "config/aotrack.yaml").string() +
                  " --source replay:/nonexistent/seq");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/nonexistent/seq"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace aotrack
