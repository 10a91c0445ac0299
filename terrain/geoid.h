#pragma once
// EGM96 geoid undulation N (height of the geoid above the WGS84 ellipsoid), read from PROJ's
// grid egm96_15.gtx (15' posts; Debian package proj-data installs it in /usr/share/proj).
// Ellipsoidal height = orthometric (MSL/EGM96) height + N.
//
// The grid is located through PROJ's search paths (OSRGetPROJSearchPaths: PROJ_DATA, the
// compiled-in /usr/share/proj, ...). When it is absent, open_egm96() fails with a message that
// says so and lists the paths searched: the correction is then unavailable, never zero.
//
// Threading: immutable after open; undulation_m() may be called from any thread.

#include <memory>
#include <string>
#include <vector>

#include "core/result.h"

namespace aotrack::terrain {

class Geoid {
 public:
  // Finds and loads the EGM96 grid (about 4 MB in memory).
  static core::Result<Geoid> open_egm96();
  // Loads a geoid grid from an explicit path (any GDAL-readable geographic grid of N in metres).
  static core::Result<Geoid> open_file(const std::string& path);

  // N at a WGS84 position (radians) by bilinear interpolation [m].
  double undulation_m(double lat_rad, double lon_rad) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int nx_ = 0, ny_ = 0;
  double lon0_deg_ = 0, lat0_deg_ = 0;           // centre of post (0, 0)
  double dlon_deg_ = 0, dlat_deg_ = 0;           // post steps (dlat negative for north-up grids)
  bool wraps_ = false;                           // covers 360 deg of longitude
  int wrap_cols_ = 0;                            // posts per 360 deg when wraps_
  std::shared_ptr<const std::vector<float>> n_;  // row-major N [m]
};

}  // namespace aotrack::terrain
