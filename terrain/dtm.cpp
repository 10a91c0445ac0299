#include "terrain/dtm.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>

#include "core/angles.h"
#include "core/geodesy.h"
#include "terrain/gdal_util.h"
#include "terrain/geoid.h"
#include "terrain/tile_cache.h"
#include "terrain/transform_grid.h"

namespace aotrack::terrain {

using detail::Tile;
using detail::TileKey;

namespace {

struct OgrCtDeleter {
  void operator()(OGRCoordinateTransformation* ct) const {
    OGRCoordinateTransformation::DestroyCT(ct);
  }
};
using OgrCtPtr = std::unique_ptr<OGRCoordinateTransformation, OgrCtDeleter>;

double unit_factor_of(const char* unit) {
  if (unit == nullptr) return 1.0;
  std::string u(unit);
  std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::tolower(c); });
  if (u == "ft" || u == "foot" || u == "feet" || u == "international foot") return 0.3048;
  if (u == "us-ft" || u == "us survey foot" || u == "ftus") return 1200.0 / 3937.0;
  return 1.0;
}

// Brings a longitude [deg] into [lon0, lon0 + 360).
inline double unwrap_lon(double lon_deg, double lon0_deg) {
  double d = lon_deg - lon0_deg;
  if (d < 0.0) d += 360.0;
  if (d >= 360.0) d -= 360.0;
  if (!(d >= 0.0 && d < 360.0)) {  // far outside [-180, 180]: rare, exact but slower
    d = std::fmod(d, 360.0);
    if (d < 0) d += 360.0;
  }
  return lon0_deg + d;
}

bool is_sidecar(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  auto ends_with = [&](const std::string& s) {
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  return ends_with(".aux.xml") || ends_with(".ovr") || ends_with(".msk") || ends_with(".md") ||
         ends_with(".txt") || ends_with(".prj") || ends_with(".tfw") || ends_with(".xml");
}

}  // namespace

namespace detail {
// One raster of the DTM.
struct Source {
  std::string path;
  std::unique_ptr<GDALDataset> ds;
  GDALRasterBand* band = nullptr;
  std::mutex read_mu;  // GDAL datasets are not thread-safe: one reader at a time
  int width = 0;
  int height = 0;
  double scale = 1.0;
  double offset = 0.0;
  double unit_factor = 1.0;
  bool has_nodata = false;
  double nodata = 0.0;
  double lat0 = 0, lat1 = 0, lon0 = 0, lon1 = 0;  // WGS84 bbox [deg]; lon unwrapped from lon0
  detail::TransformGrid grid;
  DtmSourceInfo info;
};
}  // namespace detail
using detail::Source;

struct Dtm::Impl {
  DtmOptions options;
  std::vector<std::unique_ptr<Source>> sources;  // finest first
  std::vector<DtmSourceInfo> infos;
  std::optional<Geoid> geoid;
  double lat0 = 90, lat1 = -90, lon0 = 180, lon1 = -180;
  double min_spacing_m = std::numeric_limits<double>::infinity();
  double max_height_m = -std::numeric_limits<double>::infinity();
  mutable detail::TileCache cache;
  mutable std::mutex error_mu;
  mutable std::string last_error;

  explicit Impl(const DtmOptions& o) : options(o), cache(o.cache_bytes) {}

  std::shared_ptr<const Tile> read_tile(int s, int tx, int ty) const;
  std::shared_ptr<const Tile> shared_tile(int s, int tx, int ty) const {
    const TileKey key = detail::tile_key(s, tx, ty);
    if (auto t = cache.find(key)) return t;
    return read_tile(s, tx, ty);
  }

  // The query shared by Dtm::height and DtmSampler::height. get_tile(s, tx, ty) returns a tile.
  template <typename GetTile>
  HeightSample query(double lat_rad, double lon_rad, GetTile&& get_tile) const {
    const double lat = lat_rad * (180.0 / core::kPi);
    const double lon_raw = lon_rad * (180.0 / core::kPi);
    Coverage worst = Coverage::kOutside;
    const int T = options.tile_posts;
    for (std::size_t s = 0; s < sources.size(); ++s) {
      const Source& src = *sources[s];
      if (lat < src.lat0 || lat > src.lat1) continue;
      const double lon = unwrap_lon(lon_raw, src.lon0);
      if (lon > src.lon1) continue;
      const auto px = src.grid.lookup(lat, lon);
      if (!px) continue;
      // Posts sit at pixel centres.
      const double x = px->x - 0.5;
      const double y = px->y - 0.5;
      if (!(x >= 0.0 && y >= 0.0 && x <= src.width - 1 && y <= src.height - 1)) continue;
      int i = static_cast<int>(x);
      int j = static_cast<int>(y);
      if (i > src.width - 2) i = src.width - 2;
      if (j > src.height - 2) j = src.height - 2;
      const int tx = i / T;
      const int ty = j / T;
      const auto tile_ref = get_tile(static_cast<int>(s), tx, ty);  // keeps the tile alive
      const Tile& tile = *tile_ref;
      if (tile.failed) {
        worst = Coverage::kReadError;
        continue;
      }
      const int li = i - tile.x0;
      const int lj = j - tile.y0;
      const float z00 = tile.at(li, lj), z10 = tile.at(li + 1, lj);
      const float z01 = tile.at(li, lj + 1), z11 = tile.at(li + 1, lj + 1);
      if (std::isnan(z00) || std::isnan(z10) || std::isnan(z01) || std::isnan(z11)) {
        if (worst != Coverage::kReadError) worst = Coverage::kNoData;
        continue;
      }
      const double fx = x - i;
      const double fy = y - j;
      double h = (1.0 - fy) * ((1.0 - fx) * z00 + fx * z10) + fy * ((1.0 - fx) * z01 + fx * z11);
      if (geoid) h += geoid->undulation_m(lat_rad, lon_rad);
      return HeightSample{h, Coverage::kInside};
    }
    return HeightSample{0.0, worst};
  }
};

std::shared_ptr<const Tile> Dtm::Impl::read_tile(int s, int tx, int ty) const {
  Source& src = *sources[static_cast<std::size_t>(s)];
  const TileKey key = detail::tile_key(s, tx, ty);
  std::lock_guard lock(src.read_mu);
  if (auto t = cache.find(key)) return t;  // another thread read it while we waited
  const int T = options.tile_posts;
  auto tile = std::make_shared<Tile>();
  tile->x0 = tx * T;
  tile->y0 = ty * T;
  // One post of overlap with the next tile, so every cell lies wholly inside one tile.
  tile->w = std::min(T + 1, src.width - tile->x0);
  tile->h = std::min(T + 1, src.height - tile->y0);
  tile->z.resize(static_cast<std::size_t>(tile->w) * tile->h);
  detail::GdalErrorCapture errors;
  const CPLErr err = src.band->RasterIO(GF_Read, tile->x0, tile->y0, tile->w, tile->h,
                                        tile->z.data(), tile->w, tile->h, GDT_Float32, 0, 0);
  // Drop GDAL's own copy of the blocks: the Dtm's cache is the memory bound.
  src.band->FlushCache(false);
  if (err != CE_None) {
    tile->failed = true;
    tile->z.clear();
    tile->z.shrink_to_fit();
    std::lock_guard elock(error_mu);
    last_error = src.path + ": cannot read posts " + std::to_string(tile->x0) + ".." +
                 std::to_string(tile->x0 + tile->w - 1) + " x " + std::to_string(tile->y0) + ".." +
                 std::to_string(tile->y0 + tile->h - 1) + errors.suffix();
  } else {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const auto nodata_f = static_cast<float>(src.nodata);
    for (float& v : tile->z) {
      if (!std::isfinite(v) || (src.has_nodata && v == nodata_f)) {
        v = nan;
      } else {
        v = static_cast<float>((v * src.scale + src.offset) * src.unit_factor);
      }
    }
  }
  cache.count_read(tile->failed);
  return cache.insert(key, std::move(tile));
}

namespace {

core::Result<std::unique_ptr<Source>> open_source(const std::string& path,
                                                  const DtmOptions& options) {
  detail::GdalErrorCapture errors;
  auto src = std::make_unique<Source>();
  src->path = path;
  src->ds.reset(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!src->ds)
    return core::Error{"DTM " + path + ": not a raster GDAL can open" + errors.suffix()};
  GDALDataset& ds = *src->ds;
  if (ds.GetRasterCount() < 1) return core::Error{"DTM " + path + ": has no raster band"};
  src->width = ds.GetRasterXSize();
  src->height = ds.GetRasterYSize();
  if (src->width < 2 || src->height < 2) {
    return core::Error{"DTM " + path + ": needs at least 2 x 2 posts, has " +
                       std::to_string(src->width) + " x " + std::to_string(src->height)};
  }
  if (src->width > (1 << 24) || src->height > (1 << 24)) {
    return core::Error{"DTM " + path + ": larger than 16M posts on a side"};
  }
  src->band = ds.GetRasterBand(1);
  if (GDALDataTypeIsComplex(src->band->GetRasterDataType())) {
    return core::Error{"DTM " + path + ": complex-valued band"};
  }
  int ok = 0;
  src->nodata = src->band->GetNoDataValue(&ok);
  src->has_nodata = ok != 0;
  src->scale = src->band->GetScale(&ok);
  if (!ok) src->scale = 1.0;
  src->offset = src->band->GetOffset(&ok);
  if (!ok) src->offset = 0.0;
  src->unit_factor = unit_factor_of(src->band->GetUnitType());

  double gt[6];
  if (ds.GetGeoTransform(gt) != CE_None) {
    return core::Error{"DTM " + path +
                       ": has no geotransform (GCP-only rasters are not supported)"};
  }
  double inv[6];
  if (!GDALInvGeoTransform(gt, inv)) {
    return core::Error{"DTM " + path + ": geotransform is not invertible"};
  }
  const OGRSpatialReference* file_srs = ds.GetSpatialRef();
  if (file_srs == nullptr || file_srs->IsEmpty()) {
    return core::Error{"DTM " + path + ": has no coordinate reference system"};
  }
  OGRSpatialReference srs(*file_srs);
  if (srs.IsCompound()) srs.StripVertical();
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OgrCtPtr to_src(OGRCreateCoordinateTransformation(&wgs84, &srs));
  OgrCtPtr to_wgs(OGRCreateCoordinateTransformation(&srs, &wgs84));
  if (!to_src || !to_wgs) {
    return core::Error{"DTM " + path + ": no coordinate transformation between WGS84 and its CRS" +
                       errors.suffix()};
  }

  // WGS84 extent from posts along the raster's border (lon unwrapped along the loop).
  std::vector<double> bx, by;
  const int n_edge = 64;
  auto push = [&](double col, double row) {
    bx.push_back(gt[0] + col * gt[1] + row * gt[2]);
    by.push_back(gt[3] + col * gt[4] + row * gt[5]);
  };
  const double W = src->width, H = src->height;
  for (int k = 0; k < n_edge; ++k) push(W * k / n_edge, 0);
  for (int k = 0; k < n_edge; ++k) push(W, H * k / n_edge);
  for (int k = 0; k < n_edge; ++k) push(W - W * k / n_edge, H);
  for (int k = 0; k < n_edge; ++k) push(0, H - H * k / n_edge);
  std::vector<int> success(bx.size(), 0);
  to_wgs->Transform(static_cast<int>(bx.size()), bx.data(), by.data(), nullptr, success.data());
  double lat0 = 90, lat1 = -90, lon0 = 1e9, lon1 = -1e9;
  double prev_lon = std::numeric_limits<double>::quiet_NaN();
  int good = 0;
  for (std::size_t k = 0; k < bx.size(); ++k) {
    if (!success[k] || !std::isfinite(bx[k]) || !std::isfinite(by[k])) continue;
    double lon = bx[k];
    if (std::isfinite(prev_lon)) {
      while (lon - prev_lon > 180) lon -= 360;
      while (lon - prev_lon < -180) lon += 360;
    }
    prev_lon = lon;
    lat0 = std::min(lat0, by[k]);
    lat1 = std::max(lat1, by[k]);
    lon0 = std::min(lon0, lon);
    lon1 = std::max(lon1, lon);
    ++good;
  }
  if (good < 4) {
    return core::Error{"DTM " + path + ": its extent cannot be transformed to WGS84" +
                       errors.suffix()};
  }
  if (lon1 - lon0 > 359.0) {  // contains a pole
    lon0 = -180;
    lon1 = 180;
    if (lat1 > 0) lat1 = 90;
    if (lat0 < 0 && lat1 < 90) lat0 = -90;
  }
  while (lon0 >= 180) {
    lon0 -= 360;
    lon1 -= 360;
  }
  while (lon0 < -180) {
    lon0 += 360;
    lon1 += 360;
  }
  // A little margin so that the table covers the whole raster.
  const double mlat = 0.002 * (lat1 - lat0) + 1e-6, mlon = 0.002 * (lon1 - lon0) + 1e-6;
  src->lat0 = std::max(-90.0, lat0 - mlat);
  src->lat1 = std::min(90.0, lat1 + mlat);
  src->lon0 = lon0 - mlon;
  src->lon1 = std::min(src->lon0 + 360.0, lon1 + mlon);

  OGRCoordinateTransformation* ct = to_src.get();
  detail::ExactTransform exact = [ct, inv](std::vector<double>& x, std::vector<double>& y) {
    std::vector<double> lon(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      lon[k] = x[k];
      while (lon[k] >= 180.0) lon[k] -= 360.0;
    }
    std::vector<int> s(x.size(), 0);
    ct->Transform(static_cast<int>(x.size()), lon.data(), y.data(), nullptr, s.data());
    std::vector<bool> result(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double e = lon[k], n = y[k];
      x[k] = inv[0] + e * inv[1] + n * inv[2];
      y[k] = inv[3] + e * inv[4] + n * inv[5];
      result[k] = s[k] != 0;
    }
    return result;
  };
  // Table size: a few nodes per post at most; the error check usually stops far earlier.
  const std::size_t max_nodes =
      std::clamp<std::size_t>(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) / 4,
                              std::size_t{4096}, std::size_t{4} << 20);
  auto grid = detail::TransformGrid::build(exact, src->lat0, src->lat1, src->lon0, src->lon1,
                                           options.transform_tolerance_px, max_nodes);
  if (!grid) return core::Error{"DTM " + path + ": " + grid.error().message + errors.suffix()};
  src->grid = std::move(*grid);

  // Post spacing at the centre, from ECEF distances between neighbouring posts.
  std::vector<double> cx{W / 2, W / 2 + 1, W / 2}, cy{H / 2, H / 2, H / 2 + 1};
  for (std::size_t k = 0; k < 3; ++k) {
    const double c = cx[k], r = cy[k];
    cx[k] = gt[0] + c * gt[1] + r * gt[2];
    cy[k] = gt[3] + c * gt[4] + r * gt[5];
  }
  std::vector<int> cs(3, 0);
  to_wgs->Transform(3, cx.data(), cy.data(), nullptr, cs.data());
  double spacing = 0;
  if (cs[0] && cs[1] && cs[2]) {
    const auto p0 = core::ecef_from_geodetic(core::Geodetic::from_deg(cy[0], cx[0], 0));
    const auto p1 = core::ecef_from_geodetic(core::Geodetic::from_deg(cy[1], cx[1], 0));
    const auto p2 = core::ecef_from_geodetic(core::Geodetic::from_deg(cy[2], cx[2], 0));
    spacing = std::min((p1 - p0).norm(), (p2 - p0).norm());
  }
  if (!(spacing > 0) || !std::isfinite(spacing)) {
    return core::Error{"DTM " + path + ": cannot determine its post spacing"};
  }

  // Exact maximum for rasters small enough to scan at open; a physical bound otherwise. Either
  // way every post (small rasters) or the last row (large ones) is read once here, so that a
  // truncated or corrupt file fails to open instead of answering every later query with a read
  // error behind a healthy-looking DTM.
  double max_h = 9000.0;
  if (static_cast<double>(src->width) * src->height <= 64e6) {
    double mm[2] = {0, 0};
    detail::GdalErrorCapture scan;
    const CPLErr err = GDALComputeRasterMinMax(src->band, FALSE, mm);
    src->band->FlushCache(false);
    // A raster of nodata only (an ocean tile) was read in full: not an error.
    const bool all_nodata = scan.messages().find("no valid pixels") != std::string::npos;
    if (err != CE_None && !all_nodata) {
      return core::Error{"DTM " + path + ": cannot read its posts (truncated or corrupt file?)" +
                         scan.suffix()};
    }
    if (std::isfinite(mm[0]) && std::isfinite(mm[1])) {
      max_h = std::max(mm[0] * src->scale + src->offset, mm[1] * src->scale + src->offset) *
              src->unit_factor;
    }
  } else {
    std::vector<float> row(static_cast<std::size_t>(src->width));
    const CPLErr err = src->band->RasterIO(GF_Read, 0, src->height - 1, src->width, 1, row.data(),
                                           src->width, 1, GDT_Float32, 0, 0);
    src->band->FlushCache(false);
    if (err != CE_None) {
      return core::Error{"DTM " + path + ": cannot read its last row of posts (truncated or " +
                         "corrupt file?)" + errors.suffix()};
    }
  }
  DtmSourceInfo& info = src->info;
  info.max_height_m = max_h;
  info.path = path;
  info.driver = ds.GetDriver() ? ds.GetDriver()->GetDescription() : "";
  info.crs_name = srs.GetName() ? srs.GetName() : "";
  info.width = src->width;
  info.height = src->height;
  info.post_spacing_m = spacing;
  info.lat_min_deg = src->lat0;
  info.lat_max_deg = src->lat1;
  info.lon_min_deg = src->lon0;
  info.lon_max_deg = src->lon1;
  info.transform_error_px = src->grid.achieved_error_px();
  info.has_nodata = src->has_nodata;
  info.nodata = src->nodata;
  return src;
}

}  // namespace

std::string DtmOptions::validate() const {
  std::ostringstream e;
  if (cache_bytes < (std::size_t{1} << 20)) e << "cache_bytes " << cache_bytes << " below 1 MiB; ";
  if (tile_posts < 16 || tile_posts > 4096)
    e << "tile_posts " << tile_posts << " outside 16..4096; ";
  if (!(transform_tolerance_px > 0) || transform_tolerance_px > 1) {
    e << "transform_tolerance_px " << transform_tolerance_px << " outside (0, 1]; ";
  }
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

core::Result<std::shared_ptr<const Dtm>> Dtm::open(const std::string& path,
                                                   const DtmOptions& options) {
  if (const std::string v = options.validate(); !v.empty()) {
    return core::Error{"DTM options: " + v};
  }
  detail::ensure_gdal_registered();
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) return core::Error{"DTM path is empty"};
  if (!fs::exists(path, ec) && path.rfind("/vsi", 0) != 0) {
    return core::Error{"DTM " + path + ": no such file or directory"};
  }
  auto impl = std::make_unique<Impl>(options);
  if (options.vertical == VerticalDatum::kEllipsoidEgm96) {
    auto g = Geoid::open_egm96();
    if (!g) return core::Error{"DTM " + path + ": " + g.error().message};
    impl->geoid = std::move(*g);
  }
  std::vector<std::string> files;
  if (fs::is_directory(path, ec)) {
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      if (!entry.is_regular_file(ec) || is_sidecar(entry.path())) continue;
      detail::GdalErrorCapture quiet;
      if (GDALIdentifyDriver(entry.path().c_str(), nullptr) == nullptr) continue;
      files.push_back(entry.path().string());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
      return core::Error{"DTM directory " + path + ": contains no raster GDAL reads"};
  } else {
    files.push_back(path);
  }
  for (const std::string& f : files) {
    auto src = open_source(f, options);
    if (!src) return src.error();
    impl->sources.push_back(std::move(*src));
  }
  std::stable_sort(impl->sources.begin(), impl->sources.end(), [](const auto& a, const auto& b) {
    return a->info.post_spacing_m < b->info.post_spacing_m;
  });
  for (const auto& s : impl->sources) {
    impl->infos.push_back(s->info);
    impl->lat0 = std::min(impl->lat0, s->lat0);
    impl->lat1 = std::max(impl->lat1, s->lat1);
    impl->lon0 = std::min(impl->lon0, s->lon0);
    impl->lon1 = std::max(impl->lon1, s->lon1);
    impl->min_spacing_m = std::min(impl->min_spacing_m, s->info.post_spacing_m);
    impl->max_height_m = std::max(impl->max_height_m, s->info.max_height_m);
  }
  if (impl->geoid) impl->max_height_m += 90.0;  // EGM96 N is below +86 m everywhere
  return std::shared_ptr<const Dtm>(new Dtm(std::move(impl)));
}

Dtm::Dtm(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Dtm::~Dtm() = default;

HeightSample Dtm::height(double lat_rad, double lon_rad) const {
  return impl_->query(lat_rad, lon_rad,
                      [this](int s, int tx, int ty) { return impl_->shared_tile(s, tx, ty); });
}

DtmSampler Dtm::sampler() const { return DtmSampler(shared_from_this()); }

VerticalDatum Dtm::vertical_datum() const { return impl_->options.vertical; }
const std::vector<DtmSourceInfo>& Dtm::sources() const { return impl_->infos; }
double Dtm::min_post_spacing_m() const { return impl_->min_spacing_m; }
double Dtm::max_height_m() const { return impl_->max_height_m; }
double Dtm::lat_min_deg() const { return impl_->lat0; }
double Dtm::lat_max_deg() const { return impl_->lat1; }
double Dtm::lon_min_deg() const { return impl_->lon0; }
double Dtm::lon_max_deg() const { return impl_->lon1; }
DtmCacheStats Dtm::cache_stats() const { return impl_->cache.stats(); }
std::string Dtm::last_error() const {
  std::lock_guard lock(impl_->error_mu);
  return impl_->last_error;
}

// ---- sampler --------------------------------------------------------------------------------

struct DtmSampler::Memo {
  std::array<TileKey, kMemoTiles> keys{};
  std::array<std::shared_ptr<const Tile>, kMemoTiles> tiles{};
  int last = 0;
  int next = 0;
};

DtmSampler::DtmSampler(std::shared_ptr<const Dtm> dtm)
    : dtm_(std::move(dtm)), memo_(std::make_unique<Memo>()) {
  memo_->keys.fill(~TileKey{0});
}
DtmSampler::DtmSampler(DtmSampler&&) noexcept = default;
DtmSampler& DtmSampler::operator=(DtmSampler&&) noexcept = default;
DtmSampler::~DtmSampler() = default;

HeightSample DtmSampler::height(double lat_rad, double lon_rad) {
  const Dtm::Impl& impl = dtm_->impl();
  Memo& m = *memo_;
  return impl.query(lat_rad, lon_rad, [&](int s, int tx, int ty) -> const Tile* {
    const TileKey key = detail::tile_key(s, tx, ty);
    if (m.keys[m.last] == key) return m.tiles[m.last].get();
    for (int k = 0; k < kMemoTiles; ++k) {
      if (m.keys[k] == key) {
        m.last = k;
        return m.tiles[k].get();
      }
    }
    const int slot = m.next;
    m.next = (m.next + 1) % kMemoTiles;
    m.tiles[slot] = impl.shared_tile(s, tx, ty);
    m.keys[slot] = key;
    m.last = slot;
    return m.tiles[slot].get();
  });
}

}  // namespace aotrack::terrain
