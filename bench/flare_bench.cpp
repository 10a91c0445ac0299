// Cost of the lens flare stage per 8 MP frame (3296 x 2472, the paper's camera) on synthetic
// frames with a known ghost chain, on one OpenCV thread (the stage runs on one core):
//   - sun path with an exact line (one pass) and with a 2.5 deg roll error (refinement passes);
//   - the sun path at several window angles (the strip is wider for diagonal lines);
//   - the image-only path with the sun outside and inside the frame.
// The per-pass counters (iterations) come with each result; the sun path also without the coarse
// pass for large faint ghosts. Also the real AOT frames
// (2448 x 2048) when ../shared/data is present.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/angles.h"
#include "flare/flare_detector.h"
#include "tests/flare/synthetic_flare_frame.h"

namespace {

using namespace aotrack;

struct Fixture {
  test::SyntheticScene scene;
  cv::Mat image;
};

Fixture make_fixture(double alpha_deg, double sun_distance_px, double sun_radius_px) {
  Fixture f;
  f.scene.alpha_rad = core::deg2rad(alpha_deg);
  f.scene.sun_distance_px = sun_distance_px;
  f.scene.sun_disk_radius_px = sun_radius_px;
  f.scene.ghosts = test::ghost_chain();
  f.image = test::render_scene(f.scene);
  return f;
}

flare::FlareDetector make_detector(bool coarse_pass = true) {
  cv::setNumThreads(1);
  flare::FlareConfig cfg;
  cfg.declare_unverified = true;
  if (!coarse_pass) cfg.coarse_downsample = 1;
  return std::move(flare::FlareDetector::create(cfg)).value();
}

void run(benchmark::State& state, const Fixture& f, const std::optional<flare::SunInCamera>& sun,
         bool coarse_pass = true) {
  auto det = make_detector(coarse_pass);
  const core::CameraModel cam = f.scene.camera();
  int iterations = 0;
  int frames = 0;
  for (auto _ : state) {
    auto r = det.detect(f.image, cam, sun, nullptr);
    benchmark::DoNotOptimize(r);
    iterations += r->iterations;
    ++frames;
  }
  state.counters["passes"] = static_cast<double>(iterations) / std::max(1, frames);
}

// One fixture per window angle (rendered once).
const Fixture& fixture_at(int alpha_deg) {
  static std::map<int, Fixture> fixtures;
  auto it = fixtures.find(alpha_deg);
  if (it == fixtures.end()) it = fixtures.emplace(alpha_deg, make_fixture(alpha_deg, 2200, 0)).first;
  return it->second;
}

void BM_FlareSunExact(benchmark::State& state) {
  const Fixture& f = fixture_at(static_cast<int>(state.range(0)));
  run(state, f, test::sun_with_error(f.scene, 0.0));
}
BENCHMARK(BM_FlareSunExact)->Arg(35)->Arg(45)->Arg(90)->Arg(170)->Unit(benchmark::kMillisecond);

// The same without the coarse pass for large faint ghosts (FlareConfig::coarse_downsample = 1):
// the difference is that pass's cost.
void BM_FlareSunExactWithoutCoarsePass(benchmark::State& state) {
  const Fixture& f = fixture_at(static_cast<int>(state.range(0)));
  run(state, f, test::sun_with_error(f.scene, 0.0), false);
}
BENCHMARK(BM_FlareSunExactWithoutCoarsePass)->Arg(35)->Arg(90)->Unit(benchmark::kMillisecond);

void BM_FlareSunRollError2p5deg(benchmark::State& state) {
  static const Fixture f = make_fixture(35, 2200, 0);
  run(state, f, test::sun_with_error(f.scene, core::deg2rad(2.5)));
}
BENCHMARK(BM_FlareSunRollError2p5deg)->Unit(benchmark::kMillisecond);

void BM_FlareSunInImage(benchmark::State& state) {
  static const Fixture f = make_fixture(35, 1000, 70);
  run(state, f, test::sun_with_error(f.scene, core::deg2rad(1.0)));
}
BENCHMARK(BM_FlareSunInImage)->Unit(benchmark::kMillisecond);

void BM_FlareImageOnly(benchmark::State& state) {
  static const Fixture f = make_fixture(35, 2200, 0);
  run(state, f, std::nullopt);
}
BENCHMARK(BM_FlareImageOnly)->Unit(benchmark::kMillisecond);

void BM_FlareImageOnlySunInFrame(benchmark::State& state) {
  static const Fixture f = make_fixture(35, 1000, 70);
  run(state, f, std::nullopt);
}
BENCHMARK(BM_FlareImageOnlySunInFrame)->Unit(benchmark::kMillisecond);

// The real AOT frames (5 MP), image path (they have no meta) and the refinement alone from the
// image path's answer (what the sun path costs on that content).
void BM_FlareAot(benchmark::State& state, const char* name, bool image_path) {
  const std::filesystem::path file =
      std::filesystem::path(AOTRACK_SHARED_DATA_DIR) / "aot" / (std::string(name) + ".png");
  const cv::Mat img = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) {
    state.SkipWithError("AOT frame not found (../shared/data/aot)");
    return;
  }
  auto det = make_detector();
  const core::CameraModel cam(core::Intrinsics::from_hfov(img.cols, img.rows, core::deg2rad(67.8)),
                              Eigen::Matrix3d::Identity());
  const auto first = det.detect(img, cam, std::nullopt, nullptr);
  int iterations = 0;
  int frames = 0;
  for (auto _ : state) {
    auto r = image_path ? det.detect(img, cam, std::nullopt, nullptr)
                        : det.refine_from(img, cam, first->alpha_rad, flare::FlareMethod::kSun,
                                          {first->sun_px, first->sun_radius_px, 0}, nullptr);
    benchmark::DoNotOptimize(r);
    iterations += r->iterations;
    ++frames;
  }
  state.counters["passes"] = static_cast<double>(iterations) / std::max(1, frames);
}
BENCHMARK_CAPTURE(BM_FlareAot, sun_heli_a_image, "sun_heli_a", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FlareAot, sun_heli_a_refine, "sun_heli_a", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FlareAot, sun_coast_image, "sun_coast", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FlareAot, sun_coast_refine, "sun_coast", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FlareAot, mountains_image, "mountains", true)->Unit(benchmark::kMillisecond);

}  // namespace
