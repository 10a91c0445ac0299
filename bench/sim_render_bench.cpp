// Renderer speed: one camera frame of the simulator at 1024x768 and at the nose pod's 8 MP
// (3296x2472), flat ground and the Swiss DEM, with clouds, the sun and its flare in view and one
// intruder, against the simulator's targets (docs/simulator.md).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>

#include "core/angles.h"
#include "sim/aircraft_shape.h"
#include "sim/renderer.h"
#include "terrain/dtm.h"

namespace {

using namespace aotrack;
using namespace aotrack::sim;

const core::Geodetic kOwn = core::Geodetic::from_deg(46.95, 7.7, 2300.0);

const RenderTerrain& flat_terrain() {
  static const RenderTerrain t = RenderTerrain::flat(kOwn, 450.0);
  return t;
}

const RenderTerrain* dem_terrain() {
  static std::optional<RenderTerrain> t;
  static bool tried = false;
  if (!tried) {
    tried = true;
    const std::string dem =
        std::string(AOTRACK_BENCH_SHARED_DATA) + "/dem/switzerland_elev_1km_robinson.tif";
    if (std::filesystem::exists(dem)) {
      auto dtm = terrain::Dtm::open(dem);
      if (dtm) {
        terrain::DtmSampler s = (*dtm)->sampler();
        t = RenderTerrain::from_heights(
            kOwn, 500.0, 360,
            [&s](double la, double lo) -> std::optional<double> {
              const auto h = s.height(la, lo);
              if (!h.ok()) return std::nullopt;
              return h.height_m;
            },
            450.0);
      }
    }
  }
  return t ? &*t : nullptr;
}

void render_frame(benchmark::State& state, const RenderTerrain& terrain) {
  const int w = static_cast<int>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  Environment env;
  env.clouds.cover = 0.3;
  env.clouds.base_alt_m = 3500.0;
  env.flare.strength = 1.5;
  SensorModel sensor;
  const Renderer r(env, sensor, terrain, 1);
  core::CameraSpec c;
  c.id = "right";
  c.intrinsics = core::Intrinsics::from_hfov(w, h, core::deg2rad(60.0));
  c.mount = core::EulerZYX::from_deg(0, -3, 25);
  const PreparedCamera cam(c);
  FrameInput in;
  in.ownship_ecef = core::ecef_from_geodetic(kOwn);
  in.R_NE = core::R_NE(kOwn.lat_rad, kOwn.lon_rad);
  in.R_BN = core::R_BN_from_euler(core::EulerZYX::from_deg(2.0, 2.0, 243.0));
  const double e = core::deg2rad(15.9), az = core::deg2rad(268.7);
  in.sun_ned = {std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), -std::sin(e)};
  const AircraftShape shape = make_aircraft_shape(Intruder::Shape::kLowWing, 11.0);
  AircraftInFrame a;
  a.id = "A";
  a.shape = &shape;
  a.wingspan_m = 11.0;
  const core::LocalNed ned(kOwn);
  a.centre_ecef = ned.ecef_from_ned(Eigen::Vector3d(-900, -1500, 60));
  for (auto& p : a.pos_ecef) p = a.centre_ecef;
  in.aircraft.push_back(a);
  std::int64_t k = 0;
  for (auto _ : state) {
    in.frame_index = k++;
    RenderedFrame f = r.render(in, cam, 1, false);
    benchmark::DoNotOptimize(f.image.data);
  }
  state.counters["Mpx"] = w * h / 1e6;
}

void BM_RenderFlat(benchmark::State& state) { render_frame(state, flat_terrain()); }
void BM_RenderDem(benchmark::State& state) {
  const RenderTerrain* t = dem_terrain();
  if (t == nullptr) {
    state.SkipWithError("Swiss DEM not found in the shared data");
    return;
  }
  render_frame(state, *t);
}

BENCHMARK(BM_RenderFlat)
    ->Args({1024, 768})
    ->Args({3296, 2472})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderDem)
    ->Args({1024, 768})
    ->Args({3296, 2472})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
