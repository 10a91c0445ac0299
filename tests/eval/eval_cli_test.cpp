// `aotrack eval tracks` end to end on a small sequence written in the test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../app/run_command.h"
#include "core/geodesy.h"
#include "sequence/sequence_writer.h"
#include "sequence/sequence_yaml.h"
#include "tracking/track_json.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
constexpr core::UtcNs kT0 = 1'700'000'000LL * core::kNsPerSecond;

// 40 frames at 10 Hz; an intruder 2 km north closing at 50 m/s, seen from frame 0.
fs::path make_sequence() {
  const fs::path dir = fs::path(::testing::TempDir()) / "aotrack_eval_cli_seq";
  fs::remove_all(dir);
  sequence::SequenceDescription d;
  d.name = "eval_cli";
  d.start_utc = kT0;
  core::CameraSpec cam;
  cam.id = "cam";
  cam.intrinsics = core::Intrinsics::from_hfov(32, 24, 1.0);
  core::FramesSpec f;
  f.path = "frames/cam";
  cam.frames = f;
  d.cameras.push_back(cam);
  d.truth = sequence::standard_truth_paths();
  auto w = sequence::SequenceWriter::create(dir, d);
  EXPECT_TRUE(w.ok());
  const core::LocalNed ned(core::Geodetic::from_deg(47, 8, 1500));
  const cv::Mat image(24, 32, CV_8UC1, cv::Scalar(100));
  for (int k = 0; k < 40; ++k) {
    const core::UtcNs t = kT0 + k * 100'000'000LL;
    EXPECT_TRUE((*w)->write_frame("cam", k, t, image).ok());
    sequence::OwnshipTruthRow o;
    o.utc_ns = t;
    o.position = ned.origin();
    EXPECT_TRUE((*w)->write_ownship_truth(o).ok());
    sequence::IntruderTruthRow r;
    r.utc_ns = t;
    r.id = "A";
    r.position = ned.geodetic_from_ned({2000.0 - 5.0 * k, 0, 0});
    r.wingspan_m = 10;
    EXPECT_TRUE((*w)->write_intruder_truth(r).ok());
    sequence::VisibilityTruthRow v;
    v.frame_index = k;
    v.camera = "cam";
    v.utc_ns = t;
    v.intruder_id = "A";
    v.in_view = true;
    v.range_m = 2000.0 - 5.0 * k;
    EXPECT_TRUE((*w)->write_visibility_truth(v).ok());
  }
  EXPECT_TRUE((*w)->close().ok());
  EXPECT_TRUE(
      sequence::save_sequence_yaml((*w)->written_description(), dir / "sequence.yaml").ok());
  return dir;
}

fs::path write_tracks(const std::string& name, const std::string& extra_line = {}) {
  const fs::path file = fs::path(::testing::TempDir()) / name;
  std::ofstream out(file);
  for (int k = 10; k < 40; ++k) {
    tracking::TrackReport r;
    r.frame_index = k;
    r.utc_ns = kT0 + k * 100'000'000LL;
    r.id = 5;
    r.status = tracking::TrackStatus::kConfirmed;
    r.valid = true;
    r.bearing_ned = Eigen::Vector3d(1, 0, 0);
    r.camera_id = "cam";
    out << tracking::track_to_json_line(r) << '\n';
  }
  out << extra_line;
  return file;
}

TEST(EvalCli, TracksReportsTheFirstValidTrackAsJsonAndMarkdown) {
  const fs::path seq = make_sequence();
  const fs::path tracks = write_tracks("eval_cli_tracks.jsonl");
  const fs::path md = fs::path(::testing::TempDir()) / "eval_cli.md";
  const auto r =
      test::run_command(std::string(AOTRACK_BINARY) + " eval tracks --sequence " + seq.string() +
                        " --tracks " + tracks.string() + " --markdown-out " + md.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& first = j["intruders"][0]["first_valid_track"];
  EXPECT_EQ(first["frame"], 10);
  EXPECT_EQ(first["track_id"], 5);
  EXPECT_NEAR(first["distance_m"].get<double>(), 1950.0, 1e-3);
  EXPECT_EQ(j["false_tracks"]["count"], 0);
  std::ifstream in(md);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("| A | 1950 m |"), std::string::npos) << s.str();

  const auto m =
      test::run_command(std::string(AOTRACK_BINARY) + " eval tracks --markdown --sequence " +
                        seq.string() + " --tracks " + tracks.string());
  EXPECT_EQ(m.exit_code, 0);
  EXPECT_NE(m.out.find("| A | 1950 m |"), std::string::npos) << m.out;
}

TEST(EvalCli, BadInputGivesTheRightExitCodeAndNamesTheProblem) {
  const fs::path seq = make_sequence();
  const fs::path bad = write_tracks("eval_cli_bad.jsonl", "{\"v\":1}\n");
  auto r = test::run_command(std::string(AOTRACK_BINARY) + " eval tracks --sequence " +
                             seq.string() + " --tracks " + bad.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("eval_cli_bad.jsonl:31"), std::string::npos) << r.err;
  r = test::run_command(std::string(AOTRACK_BINARY) + " eval tracks --sequence " + seq.string() +
                        " --tracks /nonexistent/tracks.jsonl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--tracks"), std::string::npos) << r.err;
  r = test::run_command(std::string(AOTRACK_BINARY) + " eval tracks --sequence " + seq.string() +
                        " --tracks " + bad.string() + " --match-iou 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("match_iou"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace aotrack
