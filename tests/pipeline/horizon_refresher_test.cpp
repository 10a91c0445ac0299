// The daemon's off-path horizon: the ellipsoid until the first DTM profile is in, then the DTM
// profile, served stale while its replacement is computed, then the new one. On the real Swiss
// DEM (skipped when ../shared/data is absent).
#include "pipeline/horizon_refresher.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "core/angles.h"

namespace aotrack::pipeline {
namespace {

const std::string kDem = std::string(AOTRACK_SHARED_DATA_DIR) + "/dem/switzerland_elev_1km_robinson.tif";

core::Geodetic bern(double north_m) {
  return {core::deg2rad(46.95 + north_m / 111'200.0), core::deg2rad(7.45), 3000.0};
}

// Polls at() until it serves a profile computed for `at` (up to 20 s: a loaded CI machine).
std::shared_ptr<const terrain::HorizonProfile> wait_for(HorizonRefresher& h, const core::Geodetic& at) {
  for (int i = 0; i < 2000; ++i) {
    auto p = h.at(at);
    if (p && !p->from_ellipsoid && std::abs(p->observer.lat_rad - at.lat_rad) < 1e-12) return p;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return nullptr;
}

TEST(HorizonRefresher, WithoutDtmServesTheEllipsoidHorizonAtOnce) {
  HorizonRefresher h(nullptr, terrain::HorizonOptions{});
  const auto p = h.at(bern(0));
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(p->from_ellipsoid);
  EXPECT_EQ(h.recomputations(), 0u);
}

TEST(HorizonRefresher, ServesTheEllipsoidThenTheDtmProfileThenRefreshesWhenStale) {
  if (!std::filesystem::exists(kDem)) GTEST_SKIP() << kDem << " absent";
  auto dtm = terrain::Dtm::open(kDem);
  ASSERT_TRUE(dtm) << dtm.error().message;
  HorizonRefresher h(*dtm, terrain::HorizonOptions{});

  const auto first = h.at(bern(0));  // nothing computed yet: the ellipsoid, at once
  ASSERT_NE(first, nullptr);
  EXPECT_TRUE(first->from_ellipsoid);

  const auto dem = wait_for(h, bern(0));
  ASSERT_NE(dem, nullptr) << "no DTM profile within 20 s";
  EXPECT_FALSE(dem->from_ellipsoid);
  EXPECT_EQ(h.recomputations(), 1u);
  // The same profile, exactly as terrain::compute_horizon gives it for that position.
  terrain::DtmSampler sampler(*dtm);
  const auto direct = terrain::compute_horizon(sampler, bern(0), terrain::HorizonOptions{});
  ASSERT_TRUE(direct);
  ASSERT_EQ(direct->rays.size(), dem->rays.size());
  for (std::size_t i = 0; i < dem->rays.size(); i += 97) {
    EXPECT_EQ(direct->rays[i].elevation_rad, dem->rays[i].elevation_rad) << i;
  }

  // A few metres on: still fresh, the same object.
  EXPECT_EQ(h.at(bern(5)), dem);
  // 600 m on (beyond max_move_m = 500 m): the stale profile is served at once, then the new one.
  const auto stale = h.at(bern(600));
  EXPECT_EQ(stale, dem);
  EXPECT_GE(h.stale_served(), 1u);
  const auto fresh = wait_for(h, bern(600));
  ASSERT_NE(fresh, nullptr);
  EXPECT_NE(fresh, dem);
  EXPECT_EQ(h.recomputations(), 2u);
  EXPECT_EQ(h.failures(), 0u);
}

}  // namespace
}  // namespace aotrack::pipeline
