// Both detectors on one 8 MP frame (3296 x 2472, the paper's cameras): the morphological sky
// detector (with and without its coarse pyramid levels), the differencing detector (with and
// without the image refinement of the IMU registration), both together, the image-only sky
// region, and the strip-parallel top-hat against cv::morphologyEx.
// The scene: sky with cumulus over the upper 55 %, textured terrain below, six intruders, a
// small camera rotation between the frames and an IMU error on top (tests/detectors/).
//
// CPU time is the process's (all threads: MeasureProcessCPUTime); wall time is reported too.
// Arguments: the TBB arena size (1 or 2 threads). Run:
//   build/bin/bench_detectors --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <oneapi/tbb/task_arena.h>

#include <memory>
#include <opencv2/imgproc.hpp>

#include "detectors/differencing_detector.h"
#include "detectors/horizon_estimate.h"
#include "detectors/morphological_detector.h"
#include "detectors/strip_morphology.h"
#include "tests/detectors/rotating_scene.h"

namespace {

using namespace aotrack;

// Untimed frames before the timed ones: the detectors' states allocate their buffers and fault
// their pages in on the first frames (~0.2 s on this machine), which a running camera stream
// pays once; without them, a short run's mean carries that start-up (12 timed frames: 52 ms
// instead of 34 ms for both detectors).
constexpr int kWarmUpFrames = 3;

struct Frames {
  core::CameraModel camera;
  cv::Mat previous;
  cv::Mat current;
  cv::Mat sky;           // of the current frame
  cv::Mat sky_previous;  // of the previous frame
  Eigen::Matrix3d R_imu;
};

const Frames& frames() {
  static const Frames f = [] {
    test::SceneSpec s;
    s.width = 3296;
    s.height = 2472;
    s.clouds = true;
    s.terrain = true;
    s.horizon_row = 0.55;
    s.seed = 3;
    const test::RotatingScene scene(s, 120);
    const Eigen::Matrix3d R = test::small_rotation(0.004, -0.006, 0.003);
    cv::Mat a, b, sa, sb;
    scene.view(Eigen::Matrix3d::Identity(), 0.0, a, sa);
    scene.view(R, 1.0, b, sb);
    const Eigen::Matrix3d H = detectors::infinite_homography(scene.camera, R);
    for (int i = 0; i < 6; ++i) {
      const cv::Point2d c(300.0 + 500 * i, i % 2 == 0 ? 500.0 : 1800.0);
      const Eigen::Vector2d q = detectors::apply_homography(H.inverse(), {c.x - 8, c.y});
      test::draw_aircraft(b, c, 6.0,
                          b.at<float>(static_cast<int>(c.y), static_cast<int>(c.x)) - 40);
      test::draw_aircraft(a, {q.x(), q.y()}, 6.0,
                          a.at<float>(static_cast<int>(q.y()), static_cast<int>(q.x())) - 40);
    }
    Frames out;
    out.camera = scene.camera;
    out.previous = test::finish_frame(a, 2.0, 1);
    out.current = test::finish_frame(b, 2.0, 2);
    out.sky = sb;
    out.sky_previous = sa;
    out.R_imu = test::small_rotation(0.0012, 0.0015, 0.0004) * R;
    return out;
  }();
  return f;
}

void BM_Morphological(benchmark::State& state) {
  const Frames& f = frames();
  const bool sky_only = state.range(1) != 0;
  detectors::MorphologicalParams params;
  params.pyramid_levels = static_cast<int>(state.range(2));
  const detectors::MorphologicalDetector det{params};
  detectors::MorphologicalState st;
  std::vector<core::Detection> out;
  oneapi::tbb::task_arena arena(static_cast<int>(state.range(0)));
  const auto frame = [&] {
    arena.execute([&] {
      auto r = det.detect(f.current, sky_only ? f.sky : cv::Mat(), cv::Mat(), f.camera, st, out);
      benchmark::DoNotOptimize(r);
    });
  };
  for (int i = 0; i < kWarmUpFrames; ++i) frame();
  for (auto _ : state) frame();
  state.counters["detections"] = static_cast<double>(out.size());
}
BENCHMARK(BM_Morphological)
    ->ArgsProduct({{1, 2}, {0, 1}, {0, 4}})
    ->ArgNames({"threads", "sky_mask", "pyramid"})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Differencing(benchmark::State& state) {
  const Frames& f = frames();
  detectors::DifferencingParams p;
  if (state.range(1) == 0) p.registration.method = detectors::RefineMethod::kNone;
  const detectors::DifferencingDetector det{p};
  detectors::DifferencingState st;
  std::vector<core::Detection> out;
  oneapi::tbb::task_arena arena(static_cast<int>(state.range(0)));
  // No frame ids: the pyramids of both frames are built every call (in a stream the previous
  // frame's comes from the cache, which saves one pyramid, ~1-2 ms).
  const auto frame = [&] {
    arena.execute([&] {
      const detectors::DiffFrame prev{f.previous, cv::Mat(), cv::Mat(), -1};
      const detectors::DiffFrame cur{f.current, cv::Mat(), f.sky, -1};
      auto r = det.detect(cur, prev, f.camera, f.R_imu, st, out);
      benchmark::DoNotOptimize(r);
    });
  };
  for (int i = 0; i < kWarmUpFrames; ++i) frame();
  for (auto _ : state) frame();
  state.counters["detections"] = static_cast<double>(out.size());
}
// The image-only sky region (frames without a pose: detectors/horizon_estimate.h).
void BM_HorizonEstimate(benchmark::State& state) {
  const Frames& f = frames();
  cv::Mat mask;
  for (auto _ : state) {
    auto e = detectors::estimate_sky_mask(f.current, mask);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_HorizonEstimate)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

BENCHMARK(BM_Differencing)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "refine"})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Both detectors per frame. stream:0 builds the registration pyramids of both frames every call
// (no frame ids); stream:1 is a camera stream: the two frames alternate as current and previous
// (the rotation inverted), with frame ids, so the previous frame's pyramid comes from the cache
// as in the pipeline.
void BM_BothDetectors(benchmark::State& state) {
  const Frames& f = frames();
  const bool stream = state.range(1) != 0;
  const detectors::MorphologicalDetector morph{detectors::MorphologicalParams{}};
  const detectors::DifferencingDetector diff{detectors::DifferencingParams{}};
  detectors::MorphologicalState ms;
  detectors::DifferencingState ds;
  std::vector<core::Detection> a;
  std::vector<core::Detection> b;
  oneapi::tbb::task_arena arena(static_cast<int>(state.range(0)));
  std::int64_t id = 0;
  const auto frame = [&] {
    const bool swap = stream && id % 2 == 1;
    const cv::Mat& cur_image = swap ? f.previous : f.current;
    const cv::Mat& prev_image = swap ? f.current : f.previous;
    const cv::Mat& cur_sky = swap ? f.sky_previous : f.sky;
    const Eigen::Matrix3d R = swap ? Eigen::Matrix3d(f.R_imu.transpose()) : f.R_imu;
    arena.execute([&] {
      auto r1 = morph.detect(cur_image, cur_sky, cv::Mat(), f.camera, ms, a);
      const detectors::DiffFrame prev{prev_image, cv::Mat(), cv::Mat(), stream ? id : -1};
      const detectors::DiffFrame cur{cur_image, cv::Mat(), cur_sky, stream ? id + 1 : -1};
      auto r2 = diff.detect(cur, prev, f.camera, R, ds, b);
      benchmark::DoNotOptimize(r1);
      benchmark::DoNotOptimize(r2);
    });
    ++id;
  };
  // The steady state of a camera stream: the first frames allocate the states' buffers and
  // fault their pages in (BM_BothDetectorsFirstFrame measures that start-up).
  for (int i = 0; i < kWarmUpFrames; ++i) frame();
  for (auto _ : state) frame();
  state.counters["detections"] = static_cast<double>(a.size() + b.size());
}
BENCHMARK(BM_BothDetectors)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "stream"})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The first frame of a stream: both detectors with fresh states (buffers allocated, the
// registration's pyramids of both frames built), what a daemon pays once per camera at start.
void BM_BothDetectorsFirstFrame(benchmark::State& state) {
  const Frames& f = frames();
  const detectors::MorphologicalDetector morph{detectors::MorphologicalParams{}};
  const detectors::DifferencingDetector diff{detectors::DifferencingParams{}};
  std::vector<core::Detection> a;
  std::vector<core::Detection> b;
  oneapi::tbb::task_arena arena(1);
  for (auto _ : state) {
    detectors::MorphologicalState ms;
    detectors::DifferencingState ds;
    arena.execute([&] {
      auto r1 = morph.detect(f.current, f.sky, cv::Mat(), f.camera, ms, a);
      const detectors::DiffFrame prev{f.previous, cv::Mat(), cv::Mat(), 0};
      const detectors::DiffFrame cur{f.current, cv::Mat(), f.sky, 1};
      auto r2 = diff.detect(cur, prev, f.camera, f.R_imu, ds, b);
      benchmark::DoNotOptimize(r1);
      benchmark::DoNotOptimize(r2);
    });
  }
  state.counters["detections"] = static_cast<double>(a.size() + b.size());
}
BENCHMARK(BM_BothDetectorsFirstFrame)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The black top-hat (15 x 15 rectangle) over the whole frame: OpenCV's serial call against the
// strip-parallel one (bit-identical; tests/detectors/strip_morphology_test.cpp).
void BM_BlackTopHat(benchmark::State& state) {
  const Frames& f = frames();
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(15, 15));
  detectors::StripMorphology sm;
  cv::Mat out;
  oneapi::tbb::task_arena arena(static_cast<int>(state.range(0)));
  const bool strips = state.range(1) != 0;
  for (auto _ : state) {
    arena.execute([&] {
      if (strips) {
        sm.apply(f.current, out, cv::MORPH_BLACKHAT, k, 19);
      } else {
        cv::morphologyEx(f.current, out, cv::MORPH_BLACKHAT, k);
      }
    });
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_BlackTopHat)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "strips"})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
