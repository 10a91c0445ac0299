// `aotrack detect`: the flare pre-filter and both detectors on one frame (the differencing
// detector only with --previous), printed as JSON, optionally drawn into an overlay PNG.
// Without meta the flare direction comes from the image (flare/) and the sky region from the
// image-only horizon estimate (detectors/horizon_estimate.h). Without per-frame attitudes the
// rotation between --previous and --image is taken as identity and refined from the images.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/command.h"
#include "config/camera_yaml.h"
#include "core/angles.h"
#include "core/camera.h"
#include "detectors/differencing_detector.h"
#include "detectors/horizon_estimate.h"
#include "detectors/morphological_detector.h"
#include "flare/flare_detector.h"

namespace aotrack::app {
namespace {

struct DetectOptions {
  std::string image;
  std::string previous;
  std::string camera;
  double hfov_deg = 67.8;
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

int run_detect(const std::string& name, const DetectOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const cv::Mat image = cv::imread(o.image, cv::IMREAD_GRAYSCALE);
  if (image.empty()) return usage_error(name, "--image: cannot read " + o.image);
  cv::Mat previous;
  if (!o.previous.empty()) {
    previous = cv::imread(o.previous, cv::IMREAD_GRAYSCALE);
    if (previous.empty()) return usage_error(name, "--previous: cannot read " + o.previous);
    if (previous.size() != image.size()) {
      return usage_error(name, "--previous: size differs from --image");
    }
  }
  core::CameraModel camera;
  if (!o.camera.empty()) {
    auto spec = config::load_camera_yaml(o.camera);
    if (!spec) return usage_error(name, "--camera: " + spec.error().message);
    if (spec->intrinsics.width != image.cols || spec->intrinsics.height != image.rows) {
      return usage_error(name, "--camera: its size differs from the image's");
    }
    camera = core::CameraModel(spec->intrinsics, core::R_CB_from_mount(spec->mount));
  } else {
    camera = core::CameraModel(
        core::Intrinsics::from_hfov(image.cols, image.rows, core::deg2rad(o.hfov_deg)),
        Eigen::Matrix3d::Identity());
  }
  nlohmann::json out;
  nlohmann::json notes = nlohmann::json::array();

  // Flare pre-filter (image-only direction: no meta on this command).
  cv::Mat flare_mask;
  if (o.no_flare) {
    out["flare"] = nullptr;
    notes.push_back("flare filter off (--no-flare-filter)");
  } else {
    flare::FlareConfig cfg;
    cfg.declare_unverified = true;  // one frame: nothing to verify over time
    auto fd = flare::FlareDetector::create(cfg);
    if (!fd) return usage_error(name, fd.error().message);
    auto fr = fd->detect(image, camera, std::nullopt, nullptr);
    if (!fr) {
      std::cerr << "aotrack " << name << ": flare: " << fr.error().message << '\n';
      return kExitFailure;
    }
    fr->mask.render(flare_mask);
    nlohmann::json flares = nlohmann::json::array();
    for (const auto& f : fr->flares) {
      flares.push_back({{"x", f.centre_px.x()}, {"y", f.centre_px.y()}, {"radius_px", f.radius_px}});
    }
    out["flare"] = {{"alpha_deg", core::rad2deg(fr->alpha_rad)},
                    {"method", std::string(flare::method_name(fr->method))},
                    {"flares", flares}};
  }

  // Sky region from the image.
  cv::Mat sky;
  const detectors::HorizonEstimate horizon = detectors::estimate_sky_mask(image, sky);
  out["horizon"] = {{"method", horizon.method},
                    {"row_at_centre_px", horizon.row_at_centre},
                    {"slope", horizon.slope}};
  notes.push_back("sky region from the image-only horizon estimate (no meta, no DTM)");

  std::vector<core::Detection> all;
  const detectors::MorphologicalDetector morph{detectors::MorphologicalParams{}};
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
                          {"removed_by_flare_mask", rm->removed_by_flare_mask}};
  if (!previous.empty()) {
    const detectors::DifferencingDetector diff{detectors::DifferencingParams{}};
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
      const cv::Scalar col = d.detector == core::DetectorId::kMorphological
                                 ? cv::Scalar(0, 0, 255)
                                 : cv::Scalar(0, 255, 0);
      cv::circle(vis, {static_cast<int>(d.centroid_px.x()), static_cast<int>(d.centroid_px.y())},
                 r, col, 3);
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
      "detect", "Flare pre-filter and both detectors on one frame, as JSON (no meta: image-only)");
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
  cmd->add_flag("--no-flare-filter", o->no_flare, "Skip the flare pre-filter");
  cmd->add_option("--overlay", o->overlay,
                  "Write a downscaled PNG: detections (red morphological, green differencing), "
                  "flare mask (orange), horizon (blue)");
  cmd->add_option("--overlay-width", o->overlay_width, "Overlay width [px]")
      ->check(CLI::Range(100, 8000))
      ->capture_default_str();
  return [cmd, o]() { return run_detect(cmd->get_name(), *o); };
}

}  // namespace aotrack::app
