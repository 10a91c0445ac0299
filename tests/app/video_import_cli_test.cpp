// `aotrack import video`, `aotrack run` and `aotrack eval boxes` on a drawn video, as a user
// with a camera's recording and its labels would run them; and bad labels.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tests/app/run_command.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kBin = AOTRACK_BINARY;
const fs::path kSrc = AOTRACK_SOURCE_DIR;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// 60 frames at 30 fps, 320 x 240: a sky gradient with noise and a dark aircraft crossing it;
// its labels (frame,label,x,y,width,height) beside. False when OpenCV cannot write MJPG here.
bool write_clip(const fs::path& video, const fs::path& labels) {
  cv::VideoWriter vw(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                     cv::Size(320, 240), false);
  if (!vw.isOpened()) return false;
  std::ofstream lab(labels);
  lab << "frame,label,x,y,width,height\n";
  cv::RNG rng(3);
  for (int i = 0; i < 60; ++i) {
    cv::Mat f(240, 320, CV_8UC1);
    for (int y = 0; y < f.rows; ++y) f.row(y).setTo(cv::Scalar(170 - y / 8));
    cv::Mat noise(240, 320, CV_8UC1);
    rng.fill(noise, cv::RNG::NORMAL, 0, 2);
    cv::add(f, noise, f);
    const cv::Point c(130 + i / 2, 100 + i / 8);  // 15 px/s: 1.4 deg/s at 30 deg HFOV
    cv::line(f, c - cv::Point(5, 0), c + cv::Point(5, 0), cv::Scalar(60), 2);
    cv::line(f, c - cv::Point(0, 2), c + cv::Point(0, 2), cv::Scalar(60), 2);
    vw.write(f);
    lab << i << ",AIRPLANE," << c.x - 10 << "," << c.y - 8 << ",20,16\n";
  }
  return true;
}

TEST(VideoImportCli, ImportRunAndScoreAgainstTheLabels) {
  const fs::path d = fresh("cli_video_import");
  if (!write_clip(d / "clip.avi", d / "clip.labels.csv")) GTEST_SKIP() << "no MJPG writer";
  const fs::path seq = d / "seq";
  const auto r =
      run_command(kBin + " import video " + (d / "clip.avi").string() + " --out " + seq.string() +
                  " --hfov-deg 30 --labels " + (d / "clip.labels.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("60 frames, 320x240 at 30 fps, 60 labelled boxes"), std::string::npos)
      << r.out;
  EXPECT_TRUE(fs::exists(seq / "truth/boxes.csv"));
  const auto info = run_command(kBin + " info " + seq.string());
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
  EXPECT_NE(info.out.find("truth: boxes (60)"), std::string::npos) << info.out;

  const fs::path tracks = d / "tracks.jsonl";
  const auto run =
      run_command(kBin + " run --config " + (kSrc / "config/aotrack.yaml").string() +
                  " --source replay:" + seq.string() + " --speed max --tracks " + tracks.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto ev =
      run_command(kBin + " eval boxes --sequence " + seq.string() + " --tracks " + tracks.string());
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  const auto j = nlohmann::json::parse(ev.out);
  ASSERT_EQ(j.at("objects").size(), 1u);
  const auto& o = j.at("objects")[0];
  EXPECT_EQ(o.at("class"), "AIRPLANE");
  EXPECT_EQ(o.at("labelled_frames").get<int>(), 45);  // from 0.5 s on
  EXPECT_GE(o.at("tracked_fraction").get<double>(), 0.8);
  EXPECT_EQ(j.at("false_tracks").get<int>(), 0);
  // The tracks say where their attitude came from: the images.
  std::ifstream in(tracks);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(nlohmann::json::parse(line).at("attitude_source"), "image");
}

TEST(VideoImportCli, BadLabelsAndCamerasAreNamed) {
  const fs::path d = fresh("cli_video_import_bad");
  if (!write_clip(d / "clip.avi", d / "clip.labels.csv")) GTEST_SKIP() << "no MJPG writer";
  {
    std::ofstream bad(d / "bad.csv");
    bad << "frame,label,x,y,width,height\n0,AIRPLANE,1,2,20,16\n1,AIRPLANE,1,2,-3,16\n";
  }
  const auto r = run_command(kBin + " import video " + (d / "clip.avi").string() + " --out " +
                             (d / "seq").string() + " --labels " + (d / "bad.csv").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.csv:3: width and height must be > 0"), std::string::npos) << r.err;
  {
    std::ofstream cols(d / "cols.csv");
    cols << "frame,x,y\n0,1,2\n";
  }
  const auto c = run_command(kBin + " import video " + (d / "clip.avi").string() + " --out " +
                             (d / "seq2").string() + " --labels " + (d / "cols.csv").string());
  EXPECT_NE(c.exit_code, 0);
  EXPECT_NE(c.err.find("cols.csv:1: no column 'label'"), std::string::npos) << c.err;
  // Not a video.
  const auto v = run_command(kBin + " import video " + (d / "bad.csv").string() + " --out " +
                             (d / "seq3").string());
  EXPECT_NE(v.exit_code, 0);
  EXPECT_NE(v.err.find("bad.csv"), std::string::npos) << v.err;
  // eval boxes on a sequence without boxes.
  const auto imp = run_command(kBin + " import video " + (d / "clip.avi").string() + " --out " +
                               (d / "seq4").string());
  ASSERT_EQ(imp.exit_code, 0) << imp.err;
  const auto e = run_command(kBin + " eval boxes --sequence " + (d / "seq4").string() +
                             " --tracks " + (d / "clip.labels.csv").string());
  EXPECT_NE(e.exit_code, 0);
  EXPECT_NE(e.err.find("no truth.boxes"), std::string::npos) << e.err;
}

}  // namespace
}  // namespace aotrack
