// The per-frame chain in process on a short simulated head-on encounter (640x480, left camera):
// it tracks the intruder, the sequential runner and a step-by-step run give the same tracks, the
// algorithm parameters reach the stages, and a bad configuration fails with its key.
#include "pipeline/frame_chain.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/sequential_runner.h"
#include "sequence/sequence_loader.h"
#include "sim/scenario_yaml.h"
#include "sim/simulation.h"
#include "tracking/track_json.h"

namespace aotrack::pipeline {
namespace {

namespace fs = std::filesystem;
const fs::path kSource(AOTRACK_SOURCE_DIR);

class FrameChainTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test case as its own process, possibly in parallel: a folder per process.
    root_ =
        fs::path(::testing::TempDir()) / ("aotrack_frame_chain_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    auto scenario = sim::load_scenario_yaml(kSource / "tests/data/scenarios/short_headon.yaml");
    ASSERT_TRUE(scenario.ok()) << scenario.error().message;
    sim::SimOptions so;
    so.width = 640;
    so.height = 480;
    so.camera = "left";
    auto s = sim::run_simulation(*scenario, root_ / "seq", so, {});
    ASSERT_TRUE(s.ok()) << s.error().message;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // Every frame set through the chain's steps on this thread; the tracks as JSON lines.
  // without_meta: every frame as if the recording had no nav and no attitude.
  static std::vector<std::string> run_steps(const PipelineOptions& opt, PipelineRunStats* stats,
                                            bool without_meta = false) {
    auto seq = sequence::load_sequence(root_ / "seq");
    EXPECT_TRUE(seq.ok());
    auto chain = FrameChain::create(*seq, opt);
    EXPECT_TRUE(chain.ok()) << chain.error().message;
    const core::MetaFeed feed = seq->make_meta_feed();
    std::vector<std::string> lines;
    for (std::size_t row = 0; row < (*chain)->size(); ++row) {
      FrameSet set = (*chain)->make_set(row);
      EXPECT_TRUE((*chain)->decode(set).ok());
      core::FrameMeta meta = feed.at(set.utc_ns);
      if (without_meta) {
        meta.nav_valid = false;
        meta.attitude_valid = false;
      }
      EXPECT_TRUE((*chain)->prepare(set, meta).ok());
      EXPECT_TRUE((*chain)->detect_morph(set).ok());
      EXPECT_TRUE((*chain)->detect_diff(set).ok());
      auto out = (*chain)->track(set);
      EXPECT_TRUE(out.ok());
      for (const auto& t : out->tracks) lines.push_back(tracking::track_to_json_line(t));
    }
    if (stats) *stats = (*chain)->stats();
    return lines;
  }

  static fs::path root_;
};
fs::path FrameChainTest::root_;

TEST_F(FrameChainTest, TracksTheIntruderAndTheRunnerGivesTheSameTracks) {
  {
    PipelineRunStats stats;
    const std::vector<std::string> lines = run_steps(PipelineOptions{}, &stats);
    EXPECT_EQ(stats.frames, 51);
    EXPECT_EQ(stats.cameras, 1);
    EXPECT_GT(stats.morph_detections + stats.diff_detections, 0);
    EXPECT_GT(stats.track_lines, 0);
    EXPECT_NE(stats.terrain.find("flat ground 450 m"), std::string::npos) << stats.terrain;
    bool valid = false;
    for (const auto& l : lines) valid = valid || l.find("\"valid\":true") != std::string::npos;
    EXPECT_TRUE(valid) << "no valid track of the intruder";

    const fs::path tracks = root_ / "runner.jsonl";
    auto r = run_pipeline(root_ / "seq", PipelineOptions{}, tracks);
    ASSERT_TRUE(r.ok()) << r.error().message;
    std::ifstream in(tracks);
    std::vector<std::string> runner;
    for (std::string l; std::getline(in, l);) runner.push_back(l);
    EXPECT_EQ(runner, lines);
  }
}

// The same encounter as a recording without nav and attitude (a video from a camera alone): the
// images' rotation stabilises the frames, the image's own horizon gives the sky, and the intruder
// is tracked where the meta run tracks it.
TEST_F(FrameChainTest, TracksTheIntruderWithoutNavOrAttitude) {
  PipelineRunStats with_stats, without_stats;
  const std::vector<std::string> with = run_steps(PipelineOptions{}, &with_stats);
  const std::vector<std::string> without = run_steps(PipelineOptions{}, &without_stats, true);
  EXPECT_EQ(without_stats.frames_image_attitude, 51);
  EXPECT_EQ(without_stats.frames_image_sky, 51);
  EXPECT_EQ(with_stats.frames_image_attitude, 0);
  // The meta run's valid pixels per frame, then the image run's valid tracks near them.
  std::map<std::int64_t, std::vector<Eigen::Vector2d>> meta_pixels;
  for (const auto& l : with) {
    auto t = tracking::track_from_json(nlohmann::json::parse(l), "meta run");
    ASSERT_TRUE(t.ok());
    if (t->valid && t->pixel) meta_pixels[t->frame_index].push_back(*t->pixel);
  }
  ASSERT_FALSE(meta_pixels.empty());
  int valid = 0, near_meta_track = 0;
  for (const auto& l : without) {
    auto t = tracking::track_from_json(nlohmann::json::parse(l), "image run");
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->attitude_source, tracking::AttitudeSource::kImage);
    if (!t->valid || !t->pixel) continue;
    ++valid;
    for (const auto& p : meta_pixels[t->frame_index]) {
      if ((p - *t->pixel).norm() < 3.0) {
        ++near_meta_track;
        break;
      }
    }
  }
  EXPECT_GT(valid, 0) << "no valid track without meta";
  EXPECT_GE(near_meta_track, static_cast<int>(meta_pixels.size()) / 2);
}

TEST_F(FrameChainTest, TheAlgorithmParametersReachTheStages) {
  PipelineOptions strict;
  // A confirmation no track can meet within the 5 s: nothing becomes valid.
  strict.algorithms.tracking.lifecycle.confirm_m = 60;
  strict.algorithms.tracking.lifecycle.confirm_n = 60;
  PipelineRunStats stats;
  for (const auto& l : run_steps(strict, &stats)) {
    EXPECT_EQ(l.find("\"valid\":true"), std::string::npos) << l;
  }
  // The detectors' element: a different element gives different morphological detections.
  PipelineOptions rect;
  rect.algorithms.detectors.morphological.close_element = {detectors::ElementShape::kRect, 5, 5};
  rect.algorithms.detectors.morphological.open_element = {detectors::ElementShape::kRect, 5, 5};
  PipelineRunStats base_stats, rect_stats;
  run_steps(PipelineOptions{}, &base_stats);
  run_steps(rect, &rect_stats);
  EXPECT_NE(rect_stats.morph_detections, base_stats.morph_detections);
}

TEST_F(FrameChainTest, ABadConfigurationFailsWithItsKey) {
  auto seq = sequence::load_sequence(root_ / "seq");
  ASSERT_TRUE(seq.ok());
  PipelineOptions bad;
  bad.algorithms.detectors.differencing.tolerance_px = 9;
  auto chain = FrameChain::create(*seq, bad);
  ASSERT_FALSE(chain.ok());
  EXPECT_NE(chain.error().message.find("tolerance_px"), std::string::npos) << chain.error().message;
  PipelineOptions bad_tracking;
  bad_tracking.algorithms.tracking.history_hits = 1;
  auto chain2 = FrameChain::create(*seq, bad_tracking);
  ASSERT_FALSE(chain2.ok());
  EXPECT_NE(chain2.error().message.find("history_hits"), std::string::npos)
      << chain2.error().message;
}

TEST_F(FrameChainTest, WithoutTheFlareFilterTheFlareStageDoesNotRun) {
  auto seq = sequence::load_sequence(root_ / "seq");
  ASSERT_TRUE(seq.ok());
  PipelineOptions off;
  off.lens_flare_filter = false;
  auto chain = FrameChain::create(*seq, off);
  ASSERT_TRUE(chain.ok());
  const core::MetaFeed feed = seq->make_meta_feed();
  FrameSet set = (*chain)->make_set(0);
  ASSERT_TRUE((*chain)->decode(set).ok());
  ASSERT_TRUE((*chain)->prepare(set, feed.at(set.utc_ns)).ok());
  ASSERT_EQ(set.cameras.size(), 1u);
  EXPECT_EQ(set.cameras[0].flare, nullptr);
  EXPECT_TRUE(set.cameras[0].flare_mask.empty());
  EXPECT_FALSE(set.cameras[0].sky.empty());  // the sky mask from the horizon at the pose
}

}  // namespace
}  // namespace aotrack::pipeline
