// terrain/: horizon profile, 8 MP sky mask, height queries and ray-terrain intersection.
// Real DEMs from ../shared/data/dem (skipped with a message when absent).
//
//   build-<you>/bin/bench_terrain --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "core/angles.h"
#include "core/rotation.h"
#include "terrain/horizon.h"
#include "terrain/ray_terrain.h"
#include "terrain/sky_mask.h"

namespace {

using namespace aotrack;

std::string dem(const char* f) { return std::string(AOTRACK_SHARED_DATA_DIR) + "/dem/" + f; }

std::shared_ptr<const terrain::Dtm> open_or_skip(benchmark::State& state, const char* file) {
  const std::string p = dem(file);
  if (!std::filesystem::exists(p)) {
    state.SkipWithError(("shared DEM absent: " + p).c_str());
    return nullptr;
  }
  auto d = terrain::Dtm::open(p);
  if (!d) {
    state.SkipWithError(d.error().message.c_str());
    return nullptr;
  }
  return *d;
}

struct Place {
  const char* file;
  double lat, lon, alt;
};
// Over the Swiss Plateau near Bern (the G1000 flight's area), São Tomé, the Cascades.
const Place kPlaces[] = {{"switzerland_elev_1km_robinson.tif", 46.95, 7.45, 2500.0},
                         {"n00_e006_3arc_v2.dt1", 0.25, 6.60, 2500.0},
                         {"cascades_srtm1_wgs84.tif", 47.85, -121.50, 1500.0}};

// Args: place index, azimuth step [millidegrees].
void BM_Horizon(benchmark::State& state) {
  const Place& p = kPlaces[state.range(0)];
  auto d = open_or_skip(state, p.file);
  if (!d) return;
  terrain::DtmSampler s = d->sampler();
  terrain::HorizonOptions o;
  o.azimuth_step_rad = core::deg2rad(state.range(1) / 1000.0);
  o.max_range_m = 100e3;
  const core::Geodetic obs = core::Geodetic::from_deg(p.lat, p.lon, p.alt);
  auto warm = terrain::compute_horizon(s, obs, o);  // tiles into the cache
  std::uint64_t samples = 0;
  for (auto _ : state) {
    auto prof = terrain::compute_horizon(s, obs, o);
    samples = prof->samples;
    benchmark::DoNotOptimize(prof->rays.data());
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.SetLabel(p.file);
}
BENCHMARK(BM_Horizon)
    ->Args({0, 100})
    ->Args({0, 250})
    ->Args({0, 1000})
    ->Args({1, 100})
    ->Args({1, 250})
    ->Args({2, 250})
    ->Unit(benchmark::kMillisecond);

// The 8 MP sky mask (3296 x 2472, 60 deg hfov) from the Swiss horizon at 0.1 deg; the attitude
// changes every frame (roll and pitch oscillate, heading turns). Arg: 1 = with lens distortion.
void BM_SkyMask8MP(benchmark::State& state) {
  auto d = open_or_skip(state, kPlaces[0].file);
  if (!d) return;
  terrain::DtmSampler s = d->sampler();
  terrain::HorizonOptions o;
  o.azimuth_step_rad = core::deg2rad(0.1);
  auto prof = terrain::compute_horizon(s, core::Geodetic::from_deg(46.6, 7.9, 2500.0), o);
  core::Intrinsics k = core::Intrinsics::from_hfov(3296, 2472, core::deg2rad(60));
  if (state.range(0) == 1) k.distortion = {-0.2, 0.05, 0.0005, -0.0005, 0.0};
  auto masker = terrain::SkyMasker::create(
      core::CameraModel(k, core::R_CB_from_mount(core::EulerZYX::from_deg(0, 0, -20))));
  cv::Mat mask;
  int frame = 0;
  double exact = 0;
  for (auto _ : state) {
    const double t = 0.1 * frame++;
    const core::EulerZYX e =
        core::EulerZYX::from_deg(8 * std::sin(t), 3 * std::cos(0.7 * t), 150 + 2 * t);
    const auto st = masker->compute(*prof, core::R_BN_from_euler(e), mask);
    exact += static_cast<double>(st.exact_pixels);
    benchmark::DoNotOptimize(mask.data);
  }
  state.counters["exact_px"] = exact / std::max(1, frame);
  state.counters["cell_px"] = masker->cell_px();
}
BENCHMARK(BM_SkyMask8MP)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The amortised per-frame cost in flight: one camera at 10 Hz on an aircraft flying at 60 m/s
// and 2500 m over the Swiss Plateau (heading 240 deg, as the G1000 flight), with the horizon
// kept by a HorizonCache (recompute after moving min(500 m, max_error x nearest horizon
// distance); the default max_error is 2 mrad) and the 8 MP mask every frame.
void BM_SkyMaskFlight(benchmark::State& state) {
  auto d = open_or_skip(state, kPlaces[0].file);
  if (!d) return;
  terrain::HorizonOptions o;
  o.azimuth_step_rad = core::deg2rad(state.range(0) / 1000.0);
  terrain::HorizonCache::Reuse reuse;
  reuse.max_error_rad = state.range(1) * 1e-6;
  terrain::HorizonCache cache(d, o, reuse);
  auto masker = terrain::SkyMasker::create(
      core::CameraModel(core::Intrinsics::from_hfov(3296, 2472, core::deg2rad(60)),
                        core::R_CB_from_mount(core::EulerZYX{})));
  const core::LocalNed start(core::Geodetic::from_deg(46.95, 7.45, 2500.0));
  const Eigen::Vector3d v_ned(60.0 * std::cos(core::deg2rad(240)),
                              60.0 * std::sin(core::deg2rad(240)), 0);
  cv::Mat mask;
  int frame = 0;
  double exact = 0;
  for (auto _ : state) {
    const double t = 0.1 * frame++;
    const core::Geodetic pos = start.geodetic_from_ned(t * v_ned);
    auto prof = cache.at(pos);
    const core::EulerZYX e = core::EulerZYX::from_deg(3 * std::sin(t), 2 + std::cos(0.5 * t), 240);
    const auto st = masker->compute(**prof, core::R_BN_from_euler(e), mask);
    exact += static_cast<double>(st.exact_pixels);
    benchmark::DoNotOptimize(st.sky_fraction);
  }
  state.counters["exact_px"] = exact / std::max(1, frame);
  state.counters["frames_per_horizon"] =
      static_cast<double>(frame) /
      static_cast<double>(std::max<std::uint64_t>(1, cache.recomputations()));
}
// Args: horizon azimuth step [millidegrees], re-use error bound max_error_rad [microradians].
BENCHMARK(BM_SkyMaskFlight)
    ->Args({100, 2000})
    ->Args({250, 2000})
    ->Args({100, 4000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(600);

void BM_HeightSampler(benchmark::State& state) {
  auto d = open_or_skip(state, kPlaces[1].file);
  if (!d) return;
  terrain::DtmSampler s = d->sampler();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, double>> pts;
  // A walk (like a ray march): consecutive points near each other.
  double lat = 0.3, lon = 6.5;
  for (int i = 0; i < 4096; ++i) {
    lat = std::clamp(lat + 0.0005 * (u(rng) - 0.5), 0.01, 0.99);
    lon = std::clamp(lon + 0.0005 * (u(rng) - 0.5), 6.01, 6.99);
    pts.emplace_back(core::deg2rad(lat), core::deg2rad(lon));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.height(pts[i].first, pts[i].second));
    i = (i + 1) & 4095;
  }
}
BENCHMARK(BM_HeightSampler);

void BM_HeightLocked(benchmark::State& state) {
  auto d = open_or_skip(state, kPlaces[1].file);
  if (!d) return;
  std::size_t i = 0;
  for (auto _ : state) {
    const double f = (i++ & 1023) / 1024.0;
    benchmark::DoNotOptimize(d->height(core::deg2rad(0.2 + 0.1 * f), core::deg2rad(6.5 + 0.1 * f)));
  }
}
BENCHMARK(BM_HeightLocked);

void BM_RayTerrain(benchmark::State& state) {
  auto d = open_or_skip(state, kPlaces[0].file);
  if (!d) return;
  terrain::DtmSampler s = d->sampler();
  const core::Geodetic obs = core::Geodetic::from_deg(46.95, 7.45, 2500.0);
  int n = 0, hits = 0;
  for (auto _ : state) {
    const double az = core::deg2rad(37.0 * n++);
    const double el = core::deg2rad(-2.0);
    const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              -std::sin(el));
    const auto hit = terrain::intersect_terrain(s, obs, dir);
    hits += hit.status == terrain::RayStatus::kHit;
    benchmark::DoNotOptimize(hit.distance_m);
  }
  state.counters["hit_fraction"] = static_cast<double>(hits) / std::max(1, n);
}
BENCHMARK(BM_RayTerrain)->Unit(benchmark::kMicrosecond);

}  // namespace
