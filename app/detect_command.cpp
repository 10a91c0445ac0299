// `aotrack detect`: the flare pre-filter and both detectors on one frame (the differencing
// detector only with --previous), printed as JSON, optionally drawn into an overlay PNG.
// With the frame's meta (--utc --lat --lon --alt --roll --pitch --yaw) the flare direction comes
// from the sun and the sky region from the horizon at the pose: the DTM's with --dtm, else the
// ellipsoid's. Without meta the flare direction comes from the image (flare/) and the sky region
// from the image-only horizon estimate (detectors/horizon_estimate.h). The rotation between
// --previous and --image is unknown (one attitude): identity, refined from the images.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/command.h"
#include "app/flare_json.h"
#include "app/frame_meta_options.h"
#include "config/algorithm_config.h"
#include "config/camera_yaml.h"
#include "core/angles.h"
#include "core/camera.h"
#include "core/rotation.h"
#include "detectors/differencing_detector.h"
#include "detectors/horizon_estimate.h"
#include "detectors/morphological_detector.h"
#include "flare/flare_detector.h"
#include "flare/sun_for_frame.h"
#include "sequence/frame_image.h"
#include "terrain/dtm.h"
#include "terrain/horizon.h"
#include "terrain/sky_mask.h"

namespace aotrack::app {
namespace {

struct DetectOptions {
  std::string image;
  std::string previous;
  std::string camera;
  double hfov_deg = 67.8;
  FrameMetaOptions meta;
  std::string dtm;
  std::string config;  // flare:, detectors: sections (config/algorithm_config.h)
  bool no_flare = false;
  std::string overlay;
  int overlay_width = 900;
};

nlohmann::json detections_json(const std::vector<core::Detection>& dets) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& d : dets) {
    a.push_back({{"x", d.centroid_px.x()},
                 {"y", d.centroid_px.y()},
                 {"size_px", d.size_px},
                 {"area_px", d.area_px},
                 {"contrast", d.contrast},
                 {"polarity", std::string(core::polarity_name(d.polarity))},
                 {"detector", std::string(core::detector_name(d.detector))},
                 {"score", d.score}});
  }
  return a;
}

// The sky region at the frame's pose: 255 where the horizon (DTM or ellipsoid) leaves sky.
core::Status sky_from_pose(const FrameMeta& meta, const std::string& dtm_path,
                           const core::CameraModel& camera, cv::Mat& sky, nlohmann::json& out) {
  core::Result<terrain::HorizonProfile> profile = core::Error{""};
  if (!dtm_path.empty()) {
    auto dtm = terrain::Dtm::open(dtm_path);
    if (!dtm) return core::Error{"--dtm: " + dtm.error().message};
    terrain::DtmSampler sampler = (*dtm)->sampler();
    profile = terrain::compute_horizon(sampler, meta.position, terrain::HorizonOptions{});
  } else {
    profile = terrain::ellipsoid_horizon(meta.position, terrain::HorizonOptions{});
  }
  if (!profile) return core::Error{"horizon: " + profile.error().message};
  auto masker = terrain::SkyMasker::create(camera, terrain::SkyMaskOptions{});
  if (!masker) return core::Error{"sky mask: " + masker.error().message};
  cv::Mat raw;
  const terrain::SkyMaskStats st = masker->compute(*profile, meta.R_BN, raw);
  cv::compare(raw, terrain::kMaskSky, sky, cv::CMP_EQ);
  out = {{"method", dtm_path.empty() ? "ellipsoid" : "dtm"},
         {"sky_fraction", st.sky_fraction},
         {"margin_fraction", st.margin_fraction},
         {"terrain_fraction", st.terrain_fraction}};
  return core::ok_status();
}

int run_detect(const std::string& name, const DetectOptions& o, const CLI::App& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  auto frame = sequence::read_frame_image(o.image, sequence::FrameDepth::k8);
  if (!frame) return usage_error(name, "--image: " + frame.error().message);
  const cv::Mat image = std::move(*frame);
  if (const std::string e = core::check_image_size(image.cols, image.rows); !e.empty()) {
    return usage_error(name, "--image: " + o.image + ": " + e);
  }
  cv::Mat previous;
  if (!o.previous.empty()) {
    auto prev = sequence::read_frame_image(o.previous, sequence::FrameDepth::k8);
    if (!prev) return usage_error(name, "--previous: " + prev.error().message);
    previous = std::move(*prev);
    if (previous.size() != image.size()) {
      return usage_error(name, "--previous: " + o.previous + " is " +
                                   std::to_string(previous.cols) + "x" +
                                   std::to_string(previous.rows) + " but --image is " +
                                   std::to_string(image.cols) + "x" + std::to_string(image.rows));
    }
  }
  config::AlgorithmConfig algorithms;
  if (!o.config.empty()) {
    auto loaded = config::load_algorithm_config(o.config);
    if (!loaded) return usage_error(name, "--config: " + loaded.error().message);
    algorithms = std::move(*loaded);
  }
  auto meta = parse_frame_meta(cmd, o.meta);
  if (!meta) return usage_error(name, meta.error().message);
  if (!o.dtm.empty() && !*meta) {
    return usage_error(name,
                       "--dtm needs the frame's meta (--utc --lat --lon --alt --roll "
                       "--pitch --yaw): the horizon depends on the pose");
  }
  core::CameraModel camera;
  if (!o.camera.empty()) {
    auto spec = config::load_camera_yaml(o.camera);
    if (!spec) return usage_error(name, "--camera: " + spec.error().message);
    if (spec->intrinsics.width != image.cols || spec->intrinsics.height != image.rows) {
      return usage_error(name, "--camera: its size differs from the image's");
    }
    camera = spec->model();
  } else {
    camera = core::CameraModel(
        core::Intrinsics::from_hfov(image.cols, image.rows, core::deg2rad(o.hfov_deg)),
        core::R_CB_from_mount(core::EulerZYX{}));  // looking along the body x axis
  }
  nlohmann::json out;
  nlohmann::json notes = nlohmann::json::array();

  // Flare pre-filter: the direction from the sun with meta, else from the image.
  cv::Mat flare_mask;
  if (o.no_flare) {
    out["flare"] = nullptr;
    notes.push_back("flare filter off (--no-flare-filter)");
  } else {
    flare::FlareConfig cfg = algorithms.flare;
    cfg.declare_unverified = true;  // one frame: nothing to verify over time
    auto fd = flare::FlareDetector::create(cfg);
    if (!fd) return usage_error(name, fd.error().message);
    std::optional<flare::SunInCamera> sun;
    if (*meta) {
      const FrameMeta& m = **meta;
      sun = flare::sun_for_frame(m.utc, flare::SunObserver{m.lat_deg, m.lon_deg, m.alt_m}, m.R_BN,
                                 camera);
    }
    const auto f0 = std::chrono::steady_clock::now();
    auto fr = fd->detect(image, camera, sun, nullptr);
    const double flare_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count();
    if (!fr) {
      std::cerr << "aotrack " << name << ": flare: " << fr.error().message << '\n';
      return kExitFailure;
    }
    flare::render_flare_mask(fr->mask, flare_mask);
    out["flare"] = flare_result_json(*fr, flare_ms);
  }

  // Sky region: from the horizon at the pose with meta, else from the image.
  cv::Mat sky;
  if (*meta) {
    nlohmann::json horizon;
    if (auto st = sky_from_pose(**meta, o.dtm, camera, sky, horizon); !st) {
      std::cerr << "aotrack " << name << ": " << st.error().message << '\n';
      return kExitFailure;
    }
    out["horizon"] = horizon;
  } else {
    const detectors::HorizonEstimate horizon = detectors::estimate_sky_mask(image, sky);
    out["horizon"] = {{"method", "image"},
                      {"estimate", horizon.method},
                      {"row_at_centre_px", horizon.row_at_centre},
                      {"slope", horizon.slope}};
    notes.push_back("sky region from the image-only horizon estimate (no meta)");
  }

  std::vector<core::Detection> all;
  const detectors::MorphologicalDetector morph{algorithms.detectors.morphological};
  detectors::MorphologicalState ms;
  std::vector<core::Detection> dm;
  auto rm = morph.detect(image, sky, flare_mask, camera, ms, dm);
  if (!rm) {
    std::cerr << "aotrack " << name << ": " << rm.error().message << '\n';
    return kExitFailure;
  }
  all.insert(all.end(), dm.begin(), dm.end());
  out["morphological"] = {{"detections", dm.size()},
                          {"rejected_clutter", rm->rejected_clutter},
                          {"rejected_size", rm->rejected_size},
                          {"rejected_isolation", rm->rejected_isolation},
                          {"rejected_tethered", rm->rejected_tethered},
                          {"rejected_diffuse", rm->rejected_diffuse},
                          {"removed_by_flare_mask", rm->removed_by_flare_mask},
                          {"pyramid_levels_run", rm->levels_run},
                          {"pyramid_detections", rm->coarse_detections},
                          {"pyramid_replaced", rm->coarse_replaced}};
  if (!previous.empty()) {
    const detectors::DifferencingDetector diff{algorithms.detectors.differencing};
    detectors::DifferencingState ds;
    std::vector<core::Detection> dd;
    const detectors::DiffFrame cur{image, flare_mask, sky, 2};
    const detectors::DiffFrame prev{previous, cv::Mat(), cv::Mat(), 1};
    auto rd = diff.detect(cur, prev, camera, Eigen::Matrix3d::Identity(), ds, dd);
    if (!rd) {
      std::cerr << "aotrack " << name << ": " << rd.error().message << '\n';
      return kExitFailure;
    }
    all.insert(all.end(), dd.begin(), dd.end());
    out["differencing"] = {{"detections", dd.size()},
                           {"registration", rd->registration.method},
                           {"registration_note", rd->registration.note},
                           {"correction_px", rd->registration.correction_px}};
    notes.push_back("rotation between the frames unknown: identity, refined from the images");
  } else {
    out["differencing"] = nullptr;
  }
  out["detections"] = detections_json(all);
  out["sky_fraction"] = rm->sky_fraction;
  out["time_ms"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out["notes"] = notes;

  if (!o.overlay.empty()) {
    cv::Mat vis;
    cv::cvtColor(image, vis, cv::COLOR_GRAY2BGR);
    cv::Mat edge;
    cv::Canny(sky, edge, 50, 150);
    vis.setTo(cv::Scalar(255, 160, 0), edge);
    if (!flare_mask.empty()) {
      std::vector<std::vector<cv::Point>> c;
      cv::findContours(flare_mask, c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      cv::drawContours(vis, c, -1, cv::Scalar(0, 200, 255), 3);
    }
    for (const auto& d : all) {
      const int r = std::max(12, static_cast<int>(d.size_px));
      const cv::Scalar col = d.detector == core::DetectorId::kMorphological ? cv::Scalar(0, 0, 255)
                                                                            : cv::Scalar(0, 255, 0);
      cv::circle(vis, {static_cast<int>(d.centroid_px.x()), static_cast<int>(d.centroid_px.y())}, r,
                 col, 3);
    }
    const double s = std::min(1.0, static_cast<double>(o.overlay_width) / vis.cols);
    cv::Mat small;
    cv::resize(vis, small, cv::Size(), s, s, cv::INTER_AREA);
    if (!cv::imwrite(o.overlay, small)) {
      std::cerr << "aotrack " << name << ": cannot write " << o.overlay << '\n';
      return kExitFailure;
    }
  }
  std::cout << out.dump(2) << '\n';
  return kExitOk;
}

}  // namespace

CommandAction add_detect_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "detect",
      "Flare pre-filter and both detectors on one frame, as JSON (without meta: image-only)");
  auto o = std::make_shared<DetectOptions>();
  cmd->add_option("--image", o->image, "8-bit frame (PNG, ...), converted to grey")->required();
  cmd->add_option("--previous", o->previous,
                  "The previous frame of the same camera: runs the differencing detector");
  auto* cam = cmd->add_option("--camera", o->camera, "Camera YAML (config/cameras/*.yaml)");
  cmd->add_option("--hfov-deg", o->hfov_deg,
                  "Horizontal field of view of an ideal pinhole when no --camera [deg]")
      ->check(CLI::Range(1.0, 179.0))
      ->capture_default_str()
      ->excludes(cam);
  add_frame_meta_options(cmd, o->meta);
  cmd->add_option("--config", o->config,
                  "YAML with flare: and detectors: sections (docs/configuration.md), or a daemon "
                  "configuration; the flare stage always declares unverified flares here")
      ->check(CLI::ExistingFile);
  cmd->add_option("--dtm", o->dtm,
                  "DTM raster or directory (any GDAL format) for the sky region; needs the meta "
                  "options. With meta but without --dtm the ellipsoid's horizon is used")
      ->check(CLI::ExistingPath);
  cmd->add_flag("--no-flare-filter", o->no_flare, "Skip the flare pre-filter");
  cmd->add_option("--overlay", o->overlay,
                  "Write a downscaled PNG: detections (red morphological, green differencing), "
                  "flare mask (orange), horizon (blue)");
  cmd->add_option("--overlay-width", o->overlay_width, "Overlay width [px]")
      ->check(CLI::Range(100, 8000))
      ->capture_default_str();
  return [cmd, o]() { return run_detect(cmd->get_name(), *o, *cmd); };
}

}  // namespace aotrack::app
