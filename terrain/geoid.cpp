#include "terrain/geoid.h"

#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/angles.h"
#include "terrain/gdal_util.h"

namespace aotrack::terrain {

core::Result<Geoid> Geoid::open_egm96() {
  char** paths = OSRGetPROJSearchPaths();
  std::string searched;
  std::string found;
  for (char** p = paths; p != nullptr && *p != nullptr; ++p) {
    if (!searched.empty()) searched += ", ";
    searched += *p;
    for (const char* name : {"egm96_15.gtx", "us_nga_egm96_15.tif"}) {
      const std::filesystem::path candidate = std::filesystem::path(*p) / name;
      std::error_code ec;
      if (found.empty() && std::filesystem::is_regular_file(candidate, ec)) {
        found = candidate.string();
      }
    }
  }
  CSLDestroy(paths);
  if (found.empty()) {
    return core::Error{
        "EGM96 geoid correction unavailable: neither egm96_15.gtx nor "
        "us_nga_egm96_15.tif is in PROJ's search paths (" +
        searched + "); on Debian install the package proj-data"};
  }
  return open_file(found);
}

core::Result<Geoid> Geoid::open_file(const std::string& path) {
  detail::ensure_gdal_registered();
  detail::GdalErrorCapture errors;
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) return core::Error{"geoid grid " + path + ": cannot open" + errors.suffix()};
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None || gt[2] != 0 || gt[4] != 0 || ds->GetRasterCount() < 1) {
    return core::Error{"geoid grid " + path + ": needs a north-up geotransform and one band"};
  }
  Geoid g;
  g.path_ = path;
  g.nx_ = ds->GetRasterXSize();
  g.ny_ = ds->GetRasterYSize();
  if (g.nx_ < 2 || g.ny_ < 2) return core::Error{"geoid grid " + path + ": fewer than 2x2 posts"};
  g.dlon_deg_ = gt[1];
  g.dlat_deg_ = gt[5];
  g.lon0_deg_ = gt[0] + 0.5 * gt[1];
  g.lat0_deg_ = gt[3] + 0.5 * gt[5];
  const double cols_per_360 = 360.0 / std::abs(g.dlon_deg_);
  if (std::abs(cols_per_360 - std::round(cols_per_360)) < 1e-6 &&
      g.nx_ >= static_cast<int>(std::round(cols_per_360))) {
    g.wraps_ = true;
    g.wrap_cols_ = static_cast<int>(std::round(cols_per_360));
  }
  auto data = std::make_shared<std::vector<float>>(static_cast<std::size_t>(g.nx_) * g.ny_);
  if (ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, g.nx_, g.ny_, data->data(), g.nx_, g.ny_,
                                     GDT_Float32, 0, 0) != CE_None) {
    return core::Error{"geoid grid " + path + ": read failed" + errors.suffix()};
  }
  g.n_ = std::move(data);
  return g;
}

double Geoid::undulation_m(double lat_rad, double lon_rad) const {
  const double lat = core::rad2deg(lat_rad);
  const double lon = core::rad2deg(lon_rad);
  double fx = (lon - lon0_deg_) / dlon_deg_;
  double fy = (lat - lat0_deg_) / dlat_deg_;
  int i = 0, i1 = 0;
  double tx = 0.0;
  if (wraps_) {
    fx = std::fmod(fx, wrap_cols_);
    if (fx < 0) fx += wrap_cols_;
    i = std::min(static_cast<int>(fx), wrap_cols_ - 1);
    i1 = (i + 1) % wrap_cols_;  // across the seam back to column 0
    tx = fx - i;
  } else {
    fx = std::clamp(fx, 0.0, nx_ - 1.0);
    i = std::min(static_cast<int>(fx), nx_ - 2);
    i1 = i + 1;
    tx = fx - i;
  }
  fy = std::clamp(fy, 0.0, ny_ - 1.0);
  const int j = std::min(static_cast<int>(fy), ny_ - 2);
  const double ty = fy - j;
  const std::vector<float>& n = *n_;
  auto at = [&](int x, int y) {
    return static_cast<double>(n[static_cast<std::size_t>(y) * nx_ + x]);
  };
  return (1 - ty) * ((1 - tx) * at(i, j) + tx * at(i1, j)) +
         ty * ((1 - tx) * at(i, j + 1) + tx * at(i1, j + 1));
}

}  // namespace aotrack::terrain
