#pragma once
// A digital terrain model read through GDAL: one raster, a directory of rasters or a VRT mosaic,
// in any coordinate reference system GDAL/PROJ know. Heights are queried at WGS84 latitude and
// longitude by bilinear interpolation between posts, with a coverage status on every answer.
//
// Coordinates: queries are WGS84 geodetic (radians). Each source's CRS is reached through an
// OGR coordinate transformation (axis order forced to lon/lat, easting/northing with
// OAMS_TRADITIONAL_GIS_ORDER), tabulated once at open on a lat/lon grid fine enough that the
// interpolated raster position is within `transform_tolerance_px` of PROJ's exact answer
// (checked at every grid cell's centre and edge midpoints; the achieved figure is reported).
//
// Heights: as stored (metres; feet are converted when the band's unit says so), i.e. MSL for
// SRTM and DTED (EGM96), unless `vertical` asks for EGM96 -> WGS84-ellipsoid correction, which
// needs PROJ's egm96_15.gtx grid (Debian: proj-data). Without the grid, open() fails with a
// message saying so; the correction is never silently skipped.
//
// Posts: GDAL's geotransform maps pixel corners; a post sits at its pixel's centre. A query is
// inside a source when its four surrounding posts exist and are valid; a source's outermost
// half pixel therefore counts as outside, and a cell touching a nodata post is nodata (up to one
// post spacing is lost at the edge of a void). Where several sources overlap, the finest one
// with valid posts answers.
//
// Memory: posts are read in square tiles into a cache owned by the Dtm (no globals) whose size
// is bounded by `cache_bytes` (least recently used tiles are evicted). Tiles a DtmSampler still
// holds stay alive until it lets go of them (at most DtmSampler::kMemoTiles per sampler).
// GDAL's own block cache is flushed for the band after each tile read, so GDAL keeps no second
// copy (its process-wide cache setting is left alone).
//
// Threading: a Dtm is immutable after open() except for its cache, which is guarded by a mutex;
// every const method may be called from any number of threads at once. A DtmSampler is a cheap
// per-thread query handle (it memoises recently used tiles without locking): use one per thread;
// it is not safe to share one sampler between threads.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/result.h"
#include "terrain/coverage.h"

namespace aotrack::terrain {

enum class VerticalDatum {
  kAsStored,        // heights as in the file (MSL/EGM96 for SRTM and DTED)
  kEllipsoidEgm96,  // stored EGM96 heights + EGM96 undulation N -> heights above WGS84
};

struct DtmOptions {
  std::size_t cache_bytes = std::size_t{256} << 20;  // bound on cached tiles [bytes]
  int tile_posts = 256;                              // tile edge [posts], 16..4096
  VerticalDatum vertical = VerticalDatum::kAsStored;
  double transform_tolerance_px = 0.02;  // bound on the tabulated-transform error [px]
  // Every violated constraint, named; empty when valid.
  std::string validate() const;
};

struct HeightSample {
  double height_m = 0.0;  // [m] in Dtm::vertical_datum(); 0 when !known(coverage)
  Coverage coverage = Coverage::kOutside;
  bool ok() const { return known(coverage); }
};

// What open() found about one raster source.
struct DtmSourceInfo {
  std::string path;
  std::string driver;         // GDAL short name: GTiff, DTED, SRTMHGT, VRT, ...
  std::string crs_name;       // the CRS's name as PROJ reports it
  int width = 0;              // [posts]
  int height = 0;             // [posts]
  double post_spacing_m = 0;  // approximate ground distance between posts at the centre [m]
  double lat_min_deg = 0, lat_max_deg = 0, lon_min_deg = 0, lon_max_deg = 0;  // WGS84 bbox
  double transform_error_px = 0;  // achieved tabulated-transform error (max over checks) [px]
  bool has_nodata = false;
  double nodata = 0;
  double max_height_m = 9000;  // see Dtm::max_height_m()
};

struct DtmCacheStats {
  std::size_t bytes = 0;   // currently cached [bytes]
  std::size_t tiles = 0;   // currently cached
  std::uint64_t hits = 0;  // shared-cache lookups answered from memory
  std::uint64_t misses = 0;
  std::uint64_t reads = 0;        // tiles read from disk
  std::uint64_t read_errors = 0;  // tiles that could not be read
  std::uint64_t evictions = 0;
};

class DtmSampler;

class Dtm : public std::enable_shared_from_this<Dtm> {
 public:
  // Opens `path`: a raster file GDAL reads (GeoTIFF, DTED, .hgt, VRT, ...) or a directory whose
  // readable rasters (not recursive) form a mosaic. Fails with a message naming the path and the
  // reason (missing, not a raster, no CRS, transform impossible, geoid grid absent, ...).
  static core::Result<std::shared_ptr<const Dtm>> open(const std::string& path,
                                                       const DtmOptions& options = {});
  ~Dtm();
  Dtm(const Dtm&) = delete;
  Dtm& operator=(const Dtm&) = delete;

  // Height at a WGS84 position (radians). Thread-safe; takes the cache lock on each call, so a
  // hot loop should use a sampler instead.
  HeightSample height(double lat_rad, double lon_rad) const;

  // A per-thread query handle sharing this Dtm's cache (it keeps the Dtm alive).
  DtmSampler sampler() const;

  VerticalDatum vertical_datum() const;
  const std::vector<DtmSourceInfo>& sources() const;
  // Smallest post spacing over the sources [m]: the natural step for ray marching.
  double min_post_spacing_m() const;
  // Upper bound on every height in the DTM [m]: the exact maximum of each source of up to 64 M
  // posts (computed at open), 9000 m for larger ones.
  double max_height_m() const;
  // WGS84 bounding box of all sources [deg].
  double lat_min_deg() const;
  double lat_max_deg() const;
  double lon_min_deg() const;
  double lon_max_deg() const;

  DtmCacheStats cache_stats() const;
  // The most recent read error's message (GDAL's text and the file), empty if none.
  std::string last_error() const;

  struct Impl;  // internal; public only so that the sampler in the .cpp can reach it
  const Impl& impl() const { return *impl_; }

 private:
  explicit Dtm(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Per-thread height queries against one Dtm. Cheap to create and to move; not thread-safe.
class DtmSampler {
 public:
  static constexpr int kMemoTiles = 16;

  explicit DtmSampler(std::shared_ptr<const Dtm> dtm);
  DtmSampler(DtmSampler&&) noexcept;
  DtmSampler& operator=(DtmSampler&&) noexcept;
  ~DtmSampler();

  HeightSample height(double lat_rad, double lon_rad);
  const Dtm& dtm() const { return *dtm_; }

  struct Memo;  // internal

 private:
  std::shared_ptr<const Dtm> dtm_;
  std::unique_ptr<Memo> memo_;
};

}  // namespace aotrack::terrain
