// `aotrack horizon`: the terrain horizon around a position from a DTM, as JSON.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "core/angles.h"
#include "terrain/horizon.h"

namespace aotrack::app {

namespace {

struct HorizonArgs {
  std::string dtm;
  double lat_deg = 0, lon_deg = 0, alt_m = 0;
  double step_deg = 1.0;
  double max_range_km = 100.0;
  double refraction = 0.0;
  bool egm96 = false;
};

}  // namespace

CommandAction add_horizon_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "horizon",
      "Terrain horizon around a position: for each azimuth the elevation of the highest DTM "
      "point (relative to the local horizontal plane, normal to the WGS84 ellipsoid) and its "
      "distance, as a JSON array");
  auto a = std::make_shared<HorizonArgs>();
  cmd->add_option("--dtm", a->dtm,
                  "DTM: a raster GDAL reads (GeoTIFF, DTED, .hgt, VRT, any CRS) or a directory "
                  "of rasters forming a mosaic")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--lat", a->lat_deg, "Observer latitude [deg], WGS84")
      ->required()
      ->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--lon", a->lon_deg, "Observer longitude [deg], east positive")
      ->required()
      ->check(CLI::Range(-180.0, 180.0));
  cmd->add_option("--alt", a->alt_m,
                  "Observer altitude [m] in the DTM's vertical datum (MSL for SRTM/DTED; above "
                  "the WGS84 ellipsoid with --egm96)")
      ->required()
      ->check(CLI::Range(-1000.0, 100000.0));
  cmd->add_option("--step-deg", a->step_deg, "Azimuth step [deg]")
      ->check(CLI::Range(0.01, 45.0))
      ->capture_default_str();
  cmd->add_option("--max-range-km", a->max_range_km, "Maximum surface distance searched [km]")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--refraction", a->refraction,
                  "Refraction coefficient k (0 = straight rays; about 0.13 by day)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--egm96", a->egm96,
                "Convert DTM heights from EGM96 (MSL) to WGS84 ellipsoidal heights with PROJ's "
                "egm96_15.gtx grid (fails if the grid is not installed)");
  return [a]() {
    terrain::DtmOptions dopt;
    if (a->egm96) dopt.vertical = terrain::VerticalDatum::kEllipsoidEgm96;
    auto dtm = terrain::Dtm::open(a->dtm, dopt);
    if (!dtm) {
      std::cerr << "aotrack horizon: --dtm: " << dtm.error().message << '\n';
      return kExitFailure;
    }
    terrain::HorizonOptions o;
    o.azimuth_step_rad = core::deg2rad(a->step_deg);
    o.max_range_m = a->max_range_km * 1e3;
    o.refraction_k = a->refraction;
    terrain::DtmSampler sampler = (*dtm)->sampler();
    auto prof = terrain::compute_horizon(
        sampler, core::Geodetic::from_deg(a->lat_deg, a->lon_deg, a->alt_m), o);
    if (!prof) {
      std::cerr << "aotrack horizon: " << prof.error().message << '\n';
      return kExitUsage;
    }
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const terrain::HorizonRay& r : prof->rays) {
      const bool known = r.distance_m > 0;
      nlohmann::ordered_json j;
      j["azimuth_deg"] = core::rad2deg(r.azimuth_rad);
      j["elevation_deg"] =
          known ? nlohmann::ordered_json(core::rad2deg(r.elevation_rad)) : nlohmann::ordered_json();
      j["distance_m"] = known ? nlohmann::ordered_json(r.distance_m) : nlohmann::ordered_json();
      j["coverage"] = std::string(terrain::to_string(r.coverage));
      j["covered_m"] = r.covered_m;
      j["ellipsoid_elevation_deg"] = core::rad2deg(r.ellipsoid_rad);
      out.push_back(std::move(j));
    }
    std::cout << out.dump(1) << '\n';
    return kExitOk;
  };
}

}  // namespace aotrack::app
