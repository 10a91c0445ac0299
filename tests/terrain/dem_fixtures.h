#pragma once
// Test helpers for terrain/: synthetic DEMs written as GeoTIFFs through GDAL (any CRS, posts
// from a height function of WGS84 lat/lon), an independent reader of every post of a raster with
// its WGS84 position, and temp-directory handling. Independent of terrain/'s own code paths: the
// reader uses its own OGR transformation and GDAL reads, not the Dtm.

#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace aotrack::test {

inline std::filesystem::path temp_dir(const std::string& name) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path p =
      std::filesystem::path(::testing::TempDir()) /
      ("aotrack_terrain_" + std::string(info ? info->name() : "x") + "_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline std::string shared_dem(const std::string& file) {
  return std::string(AOTRACK_SHARED_DATA_DIR) + "/dem/" + file;
}
inline bool have_shared_dem(const std::string& file) {
  return std::filesystem::exists(shared_dem(file));
}

inline OGRSpatialReference srs_from(const std::string& def) {
  OGRSpatialReference s;
  s.SetFromUserInput(def.c_str());
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}

// Writes a Float32 GeoTIFF of w x h posts in CRS `crs_def` (e.g. "EPSG:32632") with geotransform
// gt; post (i, j) sits at the centre of pixel (i, j) and gets height f(lat_deg, lon_deg) of its
// WGS84 position (NaN -> nodata -9999).
inline void write_dem(const std::string& path, int w, int h, const std::string& crs_def,
                      const std::array<double, 6>& gt,
                      const std::function<double(double, double)>& f) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(drv, nullptr);
  std::unique_ptr<GDALDataset> ds(drv->Create(path.c_str(), w, h, 1, GDT_Float32, nullptr));
  ASSERT_NE(ds, nullptr);
  double g[6];
  std::copy(gt.begin(), gt.end(), g);
  ds->SetGeoTransform(g);
  OGRSpatialReference srs = srs_from(crs_def);
  ds->SetSpatialRef(&srs);
  OGRSpatialReference wgs = srs_from("EPSG:4326");
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&srs, &wgs));
  ASSERT_NE(ct, nullptr);
  std::vector<double> xs(static_cast<std::size_t>(w) * h), ys(xs.size());
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double c = i + 0.5, r = j + 0.5;
      xs[j * w + i] = g[0] + c * g[1] + r * g[2];
      ys[j * w + i] = g[3] + c * g[4] + r * g[5];
    }
  }
  ASSERT_TRUE(ct->Transform(static_cast<int>(xs.size()), xs.data(), ys.data()));
  std::vector<float> z(xs.size());
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double v = f(ys[k], xs[k]);
    z[k] = std::isnan(v) ? -9999.0f : static_cast<float>(v);
  }
  GDALRasterBand* b = ds->GetRasterBand(1);
  b->SetNoDataValue(-9999.0);
  ASSERT_EQ(b->RasterIO(GF_Write, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0), CE_None);
}

// A geographic (EPSG:4326) DEM covering [lat0, lat1] x [lon0, lon1] with posts every step_deg.
inline void write_geographic_dem(const std::string& path, double lat0, double lat1, double lon0,
                                 double lon1, double step_deg,
                                 const std::function<double(double, double)>& f) {
  const int w = static_cast<int>(std::round((lon1 - lon0) / step_deg)) + 1;
  const int h = static_cast<int>(std::round((lat1 - lat0) / step_deg)) + 1;
  write_dem(path, w, h, "EPSG:4326",
            {lon0 - 0.5 * step_deg, step_deg, 0, lat1 + 0.5 * step_deg, 0, -step_deg}, f);
}

// Every post of band 1 of a raster with its WGS84 position, read with GDAL and transformed with
// OGR directly (independent of terrain/). Heights NaN where nodata.
struct Posts {
  int w = 0, h = 0;
  std::vector<double> lat_deg, lon_deg, z;
  double at(int i, int j) const { return z[static_cast<std::size_t>(j) * w + i]; }
};

inline Posts read_posts(const std::string& path) {
  GDALAllRegister();
  Posts p;
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER));
  if (!ds) return p;
  p.w = ds->GetRasterXSize();
  p.h = ds->GetRasterYSize();
  double g[6];
  ds->GetGeoTransform(g);
  OGRSpatialReference srs(*ds->GetSpatialRef());
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRSpatialReference wgs = srs_from("EPSG:4326");
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&srs, &wgs));
  const std::size_t n = static_cast<std::size_t>(p.w) * p.h;
  p.lon_deg.resize(n);
  p.lat_deg.resize(n);
  for (int j = 0; j < p.h; ++j) {
    for (int i = 0; i < p.w; ++i) {
      const double c = i + 0.5, r = j + 0.5;
      p.lon_deg[j * p.w + i] = g[0] + c * g[1] + r * g[2];
      p.lat_deg[j * p.w + i] = g[3] + c * g[4] + r * g[5];
    }
  }
  std::vector<int> ok(n, 0);
  ct->Transform(static_cast<int>(n), p.lon_deg.data(), p.lat_deg.data(), nullptr, ok.data());
  std::vector<float> z(n);
  GDALRasterBand* b = ds->GetRasterBand(1);
  if (b->RasterIO(GF_Read, 0, 0, p.w, p.h, z.data(), p.w, p.h, GDT_Float32, 0, 0) != CE_None) {
    return Posts{};
  }
  int has_nd = 0;
  const double nd = b->GetNoDataValue(&has_nd);
  p.z.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool bad = !ok[k] || !std::isfinite(z[k]) || (has_nd && z[k] == static_cast<float>(nd));
    p.z[k] = bad ? std::numeric_limits<double>::quiet_NaN() : z[k];
  }
  return p;
}

}  // namespace aotrack::test
