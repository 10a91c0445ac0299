// Cost of the sun position and the predicted flare line per frame.
#include <benchmark/benchmark.h>

#include "core/angles.h"
#include "core/rotation.h"
#include "flare/sun_in_camera.h"
#include "flare/sun_position.h"

namespace {

using namespace aotrack;

void BM_SunPosition(benchmark::State& state) {
  double jd = 2459817.1;
  const flare::SunObserver obs{46.95, 7.45, 2286.0};
  for (auto _ : state) {
    jd += 1e-6;  // one frame later, defeats caching
    benchmark::DoNotOptimize(flare::compute_sun_position(jd, 0.0, 69.2, obs, flare::Atmosphere{}));
  }
}
BENCHMARK(BM_SunPosition);

void BM_SunInCamera(benchmark::State& state) {
  const core::CameraModel cam(core::Intrinsics::from_hfov(3296, 2472, core::deg2rad(60)),
                              core::R_CB_from_mount({}));
  const Eigen::Matrix3d R_BN = core::R_BN_from_euler(core::EulerZYX::from_deg(3, 2, 245));
  const Eigen::Vector3d sun(0.3, -0.8, -0.5);
  for (auto _ : state) benchmark::DoNotOptimize(flare::sun_in_camera(sun.normalized(), R_BN, cam));
}
BENCHMARK(BM_SunInCamera);

}  // namespace
