// The DTM: loading GDAL rasters in any CRS, bilinear heights at WGS84 positions with coverage
// status, mosaics, the bounded cache, concurrent reads, bad input, and the EGM96 correction.
#include "terrain/dtm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <thread>

#include "core/angles.h"
#include "terrain/geoid.h"
#include "tests/terrain/dem_fixtures.h"

namespace aotrack::terrain {
namespace {

using core::deg2rad;
using test::shared_dem;

// A smooth test surface [m] of WGS84 position: a few km-scale waves.
double wavy(double lat_deg, double lon_deg) {
  return 1200.0 + 300.0 * std::sin(deg2rad(lat_deg) * 300.0) * std::cos(deg2rad(lon_deg) * 210.0) +
         80.0 * std::sin(deg2rad(lon_deg) * 900.0 + 0.3);
}

HeightSample at_deg(const Dtm& d, double lat, double lon) {
  return d.height(deg2rad(lat), deg2rad(lon));
}

// Every shared DEM: the height at a post's own WGS84 position (from an independent OGR
// transformation) is that post's value, to the tabulated transform's sub-0.03-px error times the
// local slope.
class RealDem : public ::testing::TestWithParam<const char*> {};

TEST_P(RealDem, HeightAtEveryCheckedPostIsThePost) {
  const std::string file = GetParam();
  if (!test::have_shared_dem(file)) GTEST_SKIP() << "shared DEM " << shared_dem(file) << " absent";
  auto dtm = Dtm::open(shared_dem(file));
  ASSERT_TRUE(dtm) << dtm.error().message;
  ASSERT_EQ((*dtm)->sources().size(), 1u);
  EXPECT_LT((*dtm)->sources()[0].transform_error_px, 0.03);
  const test::Posts posts = test::read_posts(shared_dem(file));
  ASSERT_GT(posts.w, 2);
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> ui(1, posts.w - 2), uj(1, posts.h - 2);
  DtmSampler s = (*dtm)->sampler();
  int checked = 0, nodata_seen = 0;
  double worst = 0.0;
  for (int n = 0; n < 4000; ++n) {
    const int i = ui(rng), j = uj(rng);
    double relief = 0.0;
    bool valid = true;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const double z = posts.at(i + di, j + dj);
        if (std::isnan(z))
          valid = false;
        else
          relief = std::max(relief, std::abs(z - posts.at(i, j)));
      }
    }
    const std::size_t k = static_cast<std::size_t>(j) * posts.w + i;
    const HeightSample h = s.height(deg2rad(posts.lat_deg[k]), deg2rad(posts.lon_deg[k]));
    if (std::isnan(posts.at(i, j))) {
      EXPECT_NE(h.coverage, Coverage::kInside) << "nodata post answered as inside";
      ++nodata_seen;
      continue;
    }
    if (!valid) continue;
    ASSERT_EQ(h.coverage, Coverage::kInside) << file << " post " << i << "," << j;
    EXPECT_NEAR(h.height_m, posts.at(i, j), 0.03 * relief + 0.01)
        << file << " post " << i << "," << j;
    worst = std::max(worst, std::abs(h.height_m - posts.at(i, j)));
    ++checked;
  }
  EXPECT_GT(checked, 500);
  std::printf("[ info ] %s: %d posts checked, worst |dh| %.4f m, %d nodata posts seen\n",
              file.c_str(), checked, worst, nodata_seen);
  // The same answers through the thread-safe entry point.
  EXPECT_EQ(
      (*dtm)
          ->height(deg2rad(posts.lat_deg[posts.w + 1]), deg2rad(posts.lon_deg[posts.w + 1]))
          .coverage,
      s.height(deg2rad(posts.lat_deg[posts.w + 1]), deg2rad(posts.lon_deg[posts.w + 1])).coverage);
}

INSTANTIATE_TEST_SUITE_P(SharedDems, RealDem,
                         ::testing::Values("n00_e006_3arc_v2.dt1", "cascades_srtm1_wgs84.tif",
                                           "mtsthelens_crater_10m_utm10n.tif",
                                           "switzerland_elev_1km_robinson.tif",
                                           "nz_elev_1km_nztm.tif"));

TEST(Dtm, CoverageStatusOutsideAndNodata) {
  if (!test::have_shared_dem("switzerland_elev_1km_robinson.tif"))
    GTEST_SKIP() << "shared DEM absent";
  auto dtm = Dtm::open(shared_dem("switzerland_elev_1km_robinson.tif"));
  ASSERT_TRUE(dtm) << dtm.error().message;
  const Dtm& d = **dtm;
  EXPECT_EQ(at_deg(d, 46.55, 7.98).coverage, Coverage::kInside);  // Bernese Oberland
  EXPECT_GT(at_deg(d, 46.55, 7.98).height_m, 2500.0);
  EXPECT_EQ(at_deg(d, 0.0, 0.0).coverage, Coverage::kOutside);
  EXPECT_EQ(at_deg(d, -46.55, 7.98).coverage, Coverage::kOutside);
  EXPECT_EQ(at_deg(d, 89.9, 7.98).coverage, Coverage::kOutside);
  EXPECT_EQ(at_deg(d, 46.55, 7.98 + 360.0).coverage, Coverage::kInside);  // longitude wraps
  EXPECT_EQ(at_deg(d, 46.55, 7.98 - 720.0).coverage, Coverage::kInside);
  EXPECT_NEAR(at_deg(d, 46.55, 7.98 + 360.0).height_m, at_deg(d, 46.55, 7.98).height_m, 1e-6);
  // Inside the raster but outside Switzerland the posts are NaN: nodata, not a height.
  const HeightSample milan = at_deg(d, 45.70, 9.60);
  EXPECT_EQ(milan.coverage, Coverage::kNoData);
  EXPECT_FALSE(milan.ok());
  EXPECT_EQ(milan.height_m, 0.0);
  EXPECT_FALSE(std::isnan(at_deg(d, std::nan(""), 7.0).height_m));
  EXPECT_NE(at_deg(d, std::nan(""), 7.0).coverage, Coverage::kInside);
  EXPECT_NE(at_deg(d, 46.5, std::numeric_limits<double>::infinity()).coverage, Coverage::kInside);
}

TEST(Dtm, BadInputGivesClearErrors) {
  const auto dir = test::temp_dir("bad");
  auto missing = Dtm::open((dir / "nope.tif").string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("nope.tif"), std::string::npos);
  EXPECT_NE(missing.error().message.find("no such file"), std::string::npos);
  EXPECT_FALSE(Dtm::open(""));

  auto empty = Dtm::open(dir.string());
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("no raster"), std::string::npos);

  {
    std::ofstream garbage(dir / "garbage.tif", std::ios::binary);
    for (int i = 0; i < 5000; ++i) garbage.put(static_cast<char>((i * 7919) & 0xFF));
  }
  auto corrupt = Dtm::open((dir / "garbage.tif").string());
  ASSERT_FALSE(corrupt);
  EXPECT_NE(corrupt.error().message.find("garbage.tif"), std::string::npos)
      << corrupt.error().message;

  // A raster without a CRS.
  {
    GDALAllRegister();
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
    std::unique_ptr<GDALDataset> ds(
        drv->Create((dir / "nocrs.tif").c_str(), 8, 8, 1, GDT_Float32, nullptr));
    double gt[6] = {0, 1, 0, 8, 0, -1};
    ds->SetGeoTransform(gt);
  }
  auto nocrs = Dtm::open((dir / "nocrs.tif").string());
  ASSERT_FALSE(nocrs);
  EXPECT_NE(nocrs.error().message.find("coordinate reference system"), std::string::npos);

  DtmOptions bad;
  bad.tile_posts = 3;
  bad.cache_bytes = 10;
  auto r = Dtm::open((dir / "nocrs.tif").string(), bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("tile_posts"), std::string::npos);
  EXPECT_NE(r.error().message.find("cache_bytes"), std::string::npos);
}

TEST(Dtm, TruncatedFileGivesReadErrorStatusNotACrash) {
  const auto dir = test::temp_dir("trunc");
  const std::string full = (dir / "full.tif").string();
  test::write_geographic_dem(full, 10.0, 11.0, 20.0, 21.0, 1.0 / 600, wavy);
  const auto size = std::filesystem::file_size(full);
  const std::string cut = (dir / "cut.tif").string();
  {
    std::ifstream in(full, std::ios::binary);
    std::vector<char> bytes(size);
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    // Keep the header and the first part of the data; drop the rest.
    std::ofstream out(cut, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(size * 4 / 10));
  }
  auto dtm = Dtm::open(cut);
  if (!dtm) {
    EXPECT_NE(dtm.error().message.find("cut.tif"), std::string::npos);
    SUCCEED() << "open refused the truncated file: " << dtm.error().message;
    return;
  }
  int read_errors = 0, inside = 0;
  for (double lat = 10.01; lat < 11.0; lat += 0.05) {
    const HeightSample h = at_deg(**dtm, lat, 20.5);
    read_errors += h.coverage == Coverage::kReadError;
    inside += h.coverage == Coverage::kInside;
    if (h.coverage == Coverage::kInside) {
      EXPECT_NEAR(h.height_m, wavy(lat, 20.5), 5.0);
    }
  }
  EXPECT_GT(read_errors, 0);
  EXPECT_NE((*dtm)->last_error().find("cut.tif"), std::string::npos) << (*dtm)->last_error();
  EXPECT_GT((*dtm)->cache_stats().read_errors, 0u);
}

// The same surface written in five CRSs agrees at the same WGS84 places: a swapped axis or a
// wrong datum would be off by hundreds of metres; bilinear interpolation of this surface at
// 100 m posts is good to ~0.1 m.
TEST(Dtm, SamePlaceThroughDifferentProjectionsAgrees) {
  const auto dir = test::temp_dir("crs");
  // Region around 46.5 N, 8.0 E, about 20 x 20 km, written in each CRS with a margin.
  struct Crs {
    std::string def;
    double x0, y0;  // upper-left corner in CRS units
    double step;    // post spacing in CRS units
    int n;
  };
  // Corners computed from (45.35 N .. 46.65 N, 7.8 E .. 8.2 E) into each CRS below.
  auto corner = [](const std::string& def, double lat, double lon, double* x, double* y) {
    OGRSpatialReference wgs = test::srs_from("EPSG:4326");
    OGRSpatialReference dst = test::srs_from(def);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &dst));
    *x = lon;
    *y = lat;
    ASSERT_TRUE(ct->Transform(1, x, y));
  };
  std::vector<std::string> paths;
  const std::vector<std::string> defs = {"EPSG:32632", "EPSG:2056", "ESRI:54030", "EPSG:3035"};
  for (std::size_t c = 0; c < defs.size(); ++c) {
    double cx = 0, cy = 0;
    corner(defs[c], 46.5, 8.0, &cx, &cy);
    const double step = 100.0;
    const int n = 300;  // 30 km square around the centre
    const std::string path = (dir / std::to_string(c)).string() + ".tif";
    test::write_dem(path, n, n, defs[c],
                    {cx - 0.5 * n * step, step, 0, cy + 0.5 * n * step, 0, -step}, wavy);
    paths.push_back(path);
  }
  const std::string geo = (dir / "geo.tif").string();
  test::write_geographic_dem(geo, 46.3, 46.7, 7.7, 8.3, 0.001, wavy);
  paths.push_back(geo);
  std::vector<std::shared_ptr<const Dtm>> dtms;
  for (const auto& p : paths) {
    auto d = Dtm::open(p);
    ASSERT_TRUE(d) << d.error().message;
    dtms.push_back(*d);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ulat(46.45, 46.55), ulon(7.93, 8.07);
  double worst = 0.0;
  for (int n = 0; n < 400; ++n) {
    const double lat = ulat(rng), lon = ulon(rng);
    const double truth = wavy(lat, lon);
    for (std::size_t c = 0; c < dtms.size(); ++c) {
      const HeightSample h = at_deg(*dtms[c], lat, lon);
      ASSERT_EQ(h.coverage, Coverage::kInside) << paths[c];
      EXPECT_NEAR(h.height_m, truth, 0.3) << paths[c] << " at " << lat << "," << lon;
      worst = std::max(worst, std::abs(h.height_m - truth));
    }
  }
  std::printf("[ info ] 5 CRSs (UTM 32N, LV95, Robinson, LAEA, geographic): worst |dh| %.3f m\n",
              worst);
}

// A real DEM reprojected with GDAL's warper (bilinear) into another CRS gives the same heights at
// the same places, to the double interpolation's error.
TEST(Dtm, RealDemReprojectedWithGdalWarpAgrees) {
  const std::string file = "mtsthelens_crater_10m_utm10n.tif";
  if (!test::have_shared_dem(file)) GTEST_SKIP() << "shared DEM absent";
  const auto dir = test::temp_dir("warp");
  const std::string out = (dir / "geo.tif").string();
  {
    GDALAllRegister();
    GDALDatasetH src = GDALOpen(shared_dem(file).c_str(), GA_ReadOnly);
    ASSERT_NE(src, nullptr);
    const char* argv[] = {"-t_srs", "EPSG:4326", "-r",     "bilinear",
                          "-tr",    "0.0001",    "0.0001", nullptr};
    GDALWarpAppOptions* o = GDALWarpAppOptionsNew(const_cast<char**>(argv), nullptr);
    int err = 0;
    GDALDatasetH dst = GDALWarp(out.c_str(), nullptr, 1, &src, o, &err);
    GDALWarpAppOptionsFree(o);
    ASSERT_NE(dst, nullptr);
    GDALClose(dst);
    GDALClose(src);
  }
  auto a = Dtm::open(shared_dem(file));
  auto b = Dtm::open(out);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_NE((*a)->sources()[0].crs_name, (*b)->sources()[0].crs_name);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ulat(46.19, 46.22), ulon(-122.20, -122.175);
  std::vector<double> diffs;
  for (int n = 0; n < 1000; ++n) {
    const double lat = ulat(rng), lon = ulon(rng);
    const HeightSample ha = at_deg(**a, lat, lon), hb = at_deg(**b, lat, lon);
    if (!ha.ok() || !hb.ok()) continue;
    diffs.push_back(std::abs(ha.height_m - hb.height_m));
  }
  ASSERT_GT(diffs.size(), 500u);
  std::sort(diffs.begin(), diffs.end());
  const double median = diffs[diffs.size() / 2], p99 = diffs[diffs.size() * 99 / 100];
  std::printf("[ info ] Mt St Helens UTM vs gdalwarp'd EPSG:4326: median |dh| %.3f m, p99 %.3f m\n",
              median, p99);
  // A one-post (10 m) shift on these crater slopes would give tens of metres.
  EXPECT_LT(median, 0.5);
  EXPECT_LT(p99, 4.0);
}

TEST(Dtm, DirectoryAndVrtMosaicsMatchTheSingleRaster) {
  const auto dir = test::temp_dir("mosaic");
  const double step = 1.0 / 1200;  // 3"
  const std::string whole = (dir / "whole.tif").string();
  test::write_geographic_dem(whole, 45.0, 46.0, 7.0, 8.0, step, wavy);
  // Four quarter tiles sharing their edge posts, as DTED and SRTM tiles do.
  const auto tiles = dir / "tiles";
  std::filesystem::create_directories(tiles);
  std::vector<std::string> tile_paths;
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      const std::string p = (tiles / std::to_string(10 * a + b)).string() + ".tif";
      test::write_geographic_dem(p, 45.0 + 0.5 * a, 45.5 + 0.5 * a, 7.0 + 0.5 * b, 7.5 + 0.5 * b,
                                 step, wavy);
      tile_paths.push_back(p);
    }
  }
  {
    std::ofstream readme(tiles / "README.txt");
    readme << "not a raster\n";
  }
  const std::string vrt = (dir / "mosaic.vrt").string();
  {
    std::vector<const char*> names;
    for (const auto& p : tile_paths) names.push_back(p.c_str());
    int err = 0;
    GDALDatasetH v = GDALBuildVRT(vrt.c_str(), static_cast<int>(names.size()), nullptr,
                                  names.data(), nullptr, &err);
    ASSERT_NE(v, nullptr);
    GDALClose(v);
  }
  auto d_whole = Dtm::open(whole);
  auto d_dir = Dtm::open(tiles.string());
  auto d_vrt = Dtm::open(vrt);
  ASSERT_TRUE(d_whole) << d_whole.error().message;
  ASSERT_TRUE(d_dir) << d_dir.error().message;
  ASSERT_TRUE(d_vrt) << d_vrt.error().message;
  EXPECT_EQ((*d_dir)->sources().size(), 4u);
  EXPECT_EQ((*d_vrt)->sources()[0].driver, "VRT");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ulat(45.001, 45.999), ulon(7.001, 7.999);
  for (int n = 0; n < 2000; ++n) {
    double lat = ulat(rng), lon = ulon(rng);
    if (n < 40) lat = 45.5 + (n - 20) * 1e-5;  // right across the seams
    if (n >= 40 && n < 80) lon = 7.5 + (n - 60) * 1e-5;
    const HeightSample w = at_deg(**d_whole, lat, lon);
    ASSERT_TRUE(w.ok());
    for (const auto* d : {&*d_dir, &*d_vrt}) {
      const HeightSample h = at_deg(**d, lat, lon);
      ASSERT_TRUE(h.ok()) << lat << "," << lon;
      EXPECT_NEAR(h.height_m, w.height_m, 1e-3) << lat << "," << lon;
    }
  }
  EXPECT_EQ(at_deg(**d_dir, 46.2, 7.5).coverage, Coverage::kOutside);
}

TEST(Dtm, FinerSourceWinsWhereMosaicSourcesOverlap) {
  const auto dir = test::temp_dir("overlap");
  test::write_geographic_dem((dir / "coarse.tif").string(), 45.0, 46.0, 7.0, 8.0, 0.01,
                             [](double, double) { return 100.0; });
  test::write_geographic_dem((dir / "fine.tif").string(), 45.4, 45.6, 7.4, 7.6, 0.001,
                             [](double, double) { return 500.0; });
  auto d = Dtm::open(dir.string());
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_NEAR(at_deg(**d, 45.5, 7.5).height_m, 500.0, 1e-6);
  EXPECT_NEAR(at_deg(**d, 45.2, 7.2).height_m, 100.0, 1e-6);
  EXPECT_NEAR((*d)->min_post_spacing_m(), 78.0, 2.0);  // 0.001 deg of longitude at 45.5 N
}

TEST(Dtm, CacheStaysWithinItsBoundAndAnswersTheSame) {
  const auto dir = test::temp_dir("cache");
  const std::string path = (dir / "dem.tif").string();
  test::write_geographic_dem(path, 45.0, 46.0, 7.0, 8.0, 1.0 / 1200, wavy);  // 1201^2 posts
  DtmOptions small;
  small.cache_bytes = std::size_t{1} << 20;
  small.tile_posts = 64;
  auto a = Dtm::open(path, small);
  auto b = Dtm::open(path);
  ASSERT_TRUE(a && b);
  DtmSampler sa = (*a)->sampler(), sb = (*b)->sampler();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ulat(45.001, 45.999), ulon(7.001, 7.999);
  std::size_t peak = 0;
  for (int n = 0; n < 3000; ++n) {
    const double lat = deg2rad(ulat(rng)), lon = deg2rad(ulon(rng));
    const HeightSample ha = sa.height(lat, lon);
    ASSERT_TRUE(ha.ok());
    ASSERT_EQ(ha.height_m, sb.height(lat, lon).height_m);
    peak = std::max(peak, (*a)->cache_stats().bytes);
  }
  const DtmCacheStats st = (*a)->cache_stats();
  EXPECT_LE(peak, small.cache_bytes);
  EXPECT_GT(st.evictions, 0u);
  EXPECT_GT(st.reads, st.tiles);  // tiles were evicted and read again
  EXPECT_EQ(st.read_errors, 0u);
  std::printf("[ info ] 1 MiB cache: peak %zu bytes, %zu tiles, %llu reads, %llu evictions\n", peak,
              st.tiles, static_cast<unsigned long long>(st.reads),
              static_cast<unsigned long long>(st.evictions));
}

TEST(Dtm, ConcurrentReadersGetTheSequentialAnswers) {
  const auto dir = test::temp_dir("threads");
  const std::string path = (dir / "dem.tif").string();
  test::write_geographic_dem(path, 45.0, 46.0, 7.0, 8.0, 1.0 / 600, wavy);
  DtmOptions o;
  o.cache_bytes = std::size_t{1} << 20;  // small, so that threads evict each other's tiles
  o.tile_posts = 32;
  auto d = Dtm::open(path, o);
  ASSERT_TRUE(d);
  std::vector<std::pair<double, double>> pts;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ulat(45.001, 45.999), ulon(7.001, 7.999);
  for (int n = 0; n < 6000; ++n) pts.emplace_back(deg2rad(ulat(rng)), deg2rad(ulon(rng)));
  std::vector<double> expected;
  for (auto [la, lo] : pts) expected.push_back((*d)->height(la, lo).height_m);
  std::vector<double> got_a(pts.size()), got_b(pts.size());
  std::thread ta([&] {
    DtmSampler s = (*d)->sampler();
    for (std::size_t k = 0; k < pts.size(); ++k)
      got_a[k] = s.height(pts[k].first, pts[k].second).height_m;
  });
  std::thread tb([&] {
    for (std::size_t k = pts.size(); k-- > 0;)
      got_b[k] = (*d)->height(pts[k].first, pts[k].second).height_m;
  });
  ta.join();
  tb.join();
  EXPECT_EQ(got_a, expected);
  EXPECT_EQ(got_b, expected);
}

TEST(Geoid, Egm96MatchesProjOrSaysUnavailable) {
  auto g = Geoid::open_egm96();
  if (!g) {
    EXPECT_NE(g.error().message.find("unavailable"), std::string::npos);
    DtmOptions o;
    o.vertical = VerticalDatum::kEllipsoidEgm96;
    const auto dir = test::temp_dir("geoid");
    test::write_geographic_dem((dir / "d.tif").string(), 0, 1, 0, 1, 0.01, wavy);
    auto d = Dtm::open((dir / "d.tif").string(), o);
    ASSERT_FALSE(d);
    EXPECT_NE(d.error().message.find("unavailable"), std::string::npos);
    GTEST_SKIP() << "EGM96 grid absent: " << g.error().message;
  }
  // PROJ's own vertical transformation (EGM96 height -> WGS84 ellipsoidal height) at points over
  // the world; it reads the same grid, so the two must agree closely.
  OGRSpatialReference src = test::srs_from("EPSG:4326+5773");
  OGRSpatialReference dst = test::srs_from("EPSG:4979");
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&src, &dst));
  ASSERT_NE(ct, nullptr);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ulat(-89.0, 89.0), ulon(-180.0, 180.0);
  double worst = 0.0;
  for (int n = 0; n < 300; ++n) {
    double lon = ulon(rng), lat = ulat(rng), z = 0.0;
    const double lat0 = lat, lon0 = lon;
    ASSERT_TRUE(ct->Transform(1, &lon, &lat, &z));
    const double mine = g->undulation_m(deg2rad(lat0), deg2rad(lon0));
    EXPECT_NEAR(mine, z, 0.05) << lat0 << "," << lon0;
    worst = std::max(worst, std::abs(mine - z));
  }
  std::printf("[ info ] EGM96 from %s vs PROJ: worst |dN| %.4f m\n", g->path().c_str(), worst);
  EXPECT_GT(g->undulation_m(deg2rad(-8.0), deg2rad(147.0)), 75.0);
  // The documented extremes: about +85 m (New Guinea) and -107 m (south of India).
  EXPECT_LT(g->undulation_m(deg2rad(4.7), deg2rad(78.8)), -95.0);

  // A Dtm asked for ellipsoidal heights adds N to the stored heights.
  const auto dir = test::temp_dir("geoid");
  test::write_geographic_dem((dir / "d.tif").string(), 46, 47, 7, 8, 0.01, wavy);
  DtmOptions o;
  o.vertical = VerticalDatum::kEllipsoidEgm96;
  auto ell = Dtm::open((dir / "d.tif").string(), o);
  auto msl = Dtm::open((dir / "d.tif").string());
  ASSERT_TRUE(ell && msl);
  EXPECT_EQ((*ell)->vertical_datum(), VerticalDatum::kEllipsoidEgm96);
  const double n_here = g->undulation_m(deg2rad(46.5), deg2rad(7.5));
  EXPECT_NEAR(at_deg(**ell, 46.5, 7.5).height_m - at_deg(**msl, 46.5, 7.5).height_m, n_here, 1e-9);
  EXPECT_GT(n_here, 40.0);  // roughly 47-50 m over Switzerland
  EXPECT_LT(n_here, 60.0);

  EXPECT_FALSE(Geoid::open_file("/nonexistent/egm.gtx"));
}

}  // namespace
}  // namespace aotrack::terrain
