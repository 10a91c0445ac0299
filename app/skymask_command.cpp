// `aotrack skymask`: the sky mask of one camera at one pose, written as a PNG
// (255 sky, 128 margin band, 0 terrain), with a JSON summary on stdout.
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "config/camera_yaml.h"
#include "core/angles.h"
#include "sequence/frame_image.h"
#include "terrain/horizon.h"
#include "terrain/sky_mask.h"

namespace aotrack::app {

namespace {

struct SkyMaskArgs {
  std::string dtm;
  std::string camera;
  double hfov_deg = 0;
  int width = 0, height = 0;
  double lat_deg = 0, lon_deg = 0, alt_m = 0;
  double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  double margin_deg = 0.5;
  double step_deg = 0.1;
  double max_range_km = 100.0;
  double refraction = 0.0;
  std::string out;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

CommandAction add_skymask_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "skymask",
      "Sky mask of a camera at a pose from the DTM horizon (or, without --dtm, the ellipsoid's "
      "horizon): PNG with 255 sky, 128 margin band, 0 terrain; JSON summary on stdout");
  auto a = std::make_shared<SkyMaskArgs>();
  cmd->add_option("--dtm", a->dtm,
                  "DTM raster or directory (any GDAL format and CRS); without it the WGS84 "
                  "ellipsoid's horizon is used and the output says so")
      ->check(CLI::ExistingPath);
  auto* cam = cmd->add_option("--camera", a->camera,
                              "Camera file (config/cameras/*.yaml: intrinsics, distortion, mount)")
                  ->check(CLI::ExistingFile);
  auto* hfov = cmd->add_option("--hfov-deg", a->hfov_deg,
                               "Instead of --camera: ideal pinhole with this horizontal field of "
                               "view [deg], looking along the body x axis")
                   ->check(CLI::Range(1.0, 179.0));
  auto* w = cmd->add_option("--width", a->width, "Image width [px] (with --hfov-deg)")
                ->check(CLI::Range(1, 65536));
  auto* h = cmd->add_option("--height", a->height, "Image height [px] (with --hfov-deg)")
                ->check(CLI::Range(1, 65536));
  cam->excludes(hfov)->excludes(w)->excludes(h);
  hfov->needs(w)->needs(h);
  w->needs(hfov);
  h->needs(hfov);
  cmd->add_option("--lat", a->lat_deg, "Latitude [deg], WGS84")
      ->required()
      ->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--lon", a->lon_deg, "Longitude [deg]")
      ->required()
      ->check(CLI::Range(-180.0, 180.0));
  cmd->add_option("--alt", a->alt_m, "Altitude [m] in the DTM's vertical datum (MSL for SRTM/DTED)")
      ->required()
      ->check(CLI::Range(-1000.0, 100000.0));
  cmd->add_option("--roll", a->roll_deg, "Roll [deg] (ZYX Euler, NED -> body)")
      ->required()
      ->check(CLI::Range(-180.0, 180.0));
  cmd->add_option("--pitch", a->pitch_deg, "Pitch [deg]")
      ->required()
      ->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--yaw", a->yaw_deg, "Yaw = true heading [deg]")
      ->required()
      ->check(CLI::Range(-360.0, 360.0));
  cmd->add_option("--margin-deg", a->margin_deg, "Half-width of the margin band [deg]")
      ->check(CLI::Range(0.0, 30.0))
      ->capture_default_str();
  cmd->add_option("--step-deg", a->step_deg, "Azimuth step of the horizon profile [deg]")
      ->check(CLI::Range(0.01, 45.0))
      ->capture_default_str();
  cmd->add_option("--max-range-km", a->max_range_km, "Horizon search range [km]")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--refraction", a->refraction, "Refraction coefficient k")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output PNG")->required();
  return [a, cmd, cam, hfov]() {
    core::CameraModel model;
    if (cam->count() > 0) {
      auto spec = config::load_camera_yaml(a->camera);
      if (!spec) return usage_error(cmd->get_name(), "--camera: " + spec.error().message);
      model = spec->model();
    } else if (hfov->count() > 0) {
      model = core::CameraModel(
          core::Intrinsics::from_hfov(a->width, a->height, core::deg2rad(a->hfov_deg)),
          core::R_CB_from_mount(core::EulerZYX{}));
    } else {
      return usage_error(cmd->get_name(), "give --camera or --hfov-deg with --width and --height");
    }
    terrain::HorizonOptions ho;
    ho.azimuth_step_rad = core::deg2rad(a->step_deg);
    ho.max_range_m = a->max_range_km * 1e3;
    ho.refraction_k = a->refraction;
    const core::Geodetic pos = core::Geodetic::from_deg(a->lat_deg, a->lon_deg, a->alt_m);
    const auto t0 = std::chrono::steady_clock::now();
    core::Result<terrain::HorizonProfile> prof = core::Error{""};
    if (!a->dtm.empty()) {
      auto dtm = terrain::Dtm::open(a->dtm);
      if (!dtm) {
        std::cerr << "aotrack skymask: --dtm: " << dtm.error().message << '\n';
        return kExitFailure;
      }
      terrain::DtmSampler sampler = (*dtm)->sampler();
      prof = terrain::compute_horizon(sampler, pos, ho);
    } else {
      prof = terrain::ellipsoid_horizon(pos, ho);
    }
    if (!prof) return usage_error(cmd->get_name(), prof.error().message);
    const double horizon_ms = ms_since(t0);
    terrain::SkyMaskOptions mo;
    mo.margin_rad = core::deg2rad(a->margin_deg);
    auto masker = terrain::SkyMasker::create(model, mo);
    if (!masker) return usage_error(cmd->get_name(), masker.error().message);
    cv::Mat mask;
    const auto t1 = std::chrono::steady_clock::now();
    const terrain::SkyMaskStats st = masker->compute(
        *prof,
        core::R_BN_from_euler(core::EulerZYX::from_deg(a->roll_deg, a->pitch_deg, a->yaw_deg)),
        mask);
    const double mask_ms = ms_since(t1);
    if (auto s = sequence::write_frame_image(a->out, mask); !s) {
      std::cerr << "aotrack skymask: --out: " << s.error().message << '\n';
      return kExitFailure;
    }
    nlohmann::ordered_json j;
    j["out"] = a->out;
    j["width"] = mask.cols;
    j["height"] = mask.rows;
    j["horizon_source"] = st.from_ellipsoid ? "ellipsoid" : "dtm";
    j["sky_fraction"] = st.sky_fraction;
    j["margin_fraction"] = st.margin_fraction;
    j["terrain_fraction"] = st.terrain_fraction;
    j["partial_coverage_rays"] = st.partial_rays;
    j["horizon_rays"] = prof->rays.size();
    j["horizon_ms"] = horizon_ms;
    j["mask_ms"] = mask_ms;
    std::cout << j.dump(2) << '\n';
    return kExitOk;
  };
}

}  // namespace aotrack::app
