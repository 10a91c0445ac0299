// `aotrack flare`: lens flare detection on one image. With the frame's time, position and
// attitude the direction comes from the sun; without them from the image (the sun blob when the
// sun is in the frame, else the sweep). A single image cannot be verified over time, so every
// candidate on the final line is reported (FlareConfig::declare_unverified).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "app/command.h"
#include "app/flare_json.h"
#include "app/frame_meta_options.h"
#include "config/camera_yaml.h"
#include "core/angles.h"
#include "core/rotation.h"
#include "flare/flare_detector.h"
#include "flare/sun_for_frame.h"
#include "sequence/frame_image.h"

namespace aotrack::app {

namespace {

struct FlareOptions {
  std::string image;
  std::string camera;
  double hfov_deg = 60.0;
  FrameMetaOptions meta;
  double mount_roll_deg = 0.0, mount_pitch_deg = 0.0, mount_yaw_deg = 0.0;
  std::string mask_out;
  std::string overlay_out;
  int overlay_width = 800;
  std::optional<double> window_px;
};

int run_flare(const std::string& name, const FlareOptions& o, const CLI::App& cmd) {
  auto image = sequence::read_frame_image(o.image, sequence::FrameDepth::k8);
  if (!image) return usage_error(name, "--image: " + image.error().message);
  const cv::Mat& img = *image;
  if (const std::string e = core::check_image_size(img.cols, img.rows); !e.empty()) {
    return usage_error(name, "--image: " + o.image + ": " + e);
  }

  core::CameraModel camera;
  if (!o.camera.empty()) {
    auto spec = config::load_camera_yaml(o.camera);
    if (!spec) return usage_error(name, "--camera: " + spec.error().message);
    if (spec->intrinsics.width != img.cols || spec->intrinsics.height != img.rows) {
      return usage_error(name, "--camera: camera is " + std::to_string(spec->intrinsics.width) +
                                   "x" + std::to_string(spec->intrinsics.height) +
                                   " but the image is " + std::to_string(img.cols) + "x" +
                                   std::to_string(img.rows));
    }
    camera = spec->model();
  } else {
    const core::Intrinsics k =
        core::Intrinsics::from_hfov(img.cols, img.rows, core::deg2rad(o.hfov_deg));
    camera = core::CameraModel(k, core::R_CB_from_mount(core::EulerZYX::from_deg(
                                      o.mount_roll_deg, o.mount_pitch_deg, o.mount_yaw_deg)));
  }

  auto meta = parse_frame_meta(cmd, o.meta);
  if (!meta) return usage_error(name, meta.error().message);
  std::optional<flare::SunInCamera> sun;
  if (*meta) {
    const FrameMeta& m = **meta;
    sun = flare::sun_for_frame(m.utc, flare::SunObserver{m.lat_deg, m.lon_deg, m.alt_m}, m.R_BN,
                               camera);
  }

  flare::FlareConfig cfg;
  cfg.declare_unverified = true;
  if (o.window_px) cfg.window_width_px = *o.window_px * cfg.reference_width_px / img.cols;
  auto detector = flare::FlareDetector::create(cfg);
  if (!detector) return usage_error(name, detector.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  auto result = detector->detect(img, camera, sun, nullptr);
  const double time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!result) {
    std::cerr << "aotrack " << name << ": " << result.error().message << '\n';
    return kExitFailure;
  }
  nlohmann::json j = flare_result_json(*result, time_ms);
  j["image"] = o.image;
  j["image_size"] = {img.cols, img.rows};
  if (sun) {
    j["sun"] = {{"alpha_predicted_deg", core::rad2deg(sun->line.alpha_rad)},
                {"in_image", sun->image.in_image},
                {"off_axis_deg", core::rad2deg(sun->off_axis_rad)}};
  }
  if (!o.mask_out.empty()) {
    cv::Mat mask;
    flare::render_flare_mask(result->mask, mask);
    if (!cv::imwrite(o.mask_out, mask)) {
      std::cerr << "aotrack " << name << ": --mask: cannot write " << o.mask_out << '\n';
      return kExitFailure;
    }
  }
  if (!o.overlay_out.empty()) {
    const cv::Mat ov = flare::draw_flare_overlay(img, *result, std::min(o.overlay_width, img.cols));
    if (!cv::imwrite(o.overlay_out, ov, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
      std::cerr << "aotrack " << name << ": --overlay: cannot write " << o.overlay_out << '\n';
      return kExitFailure;
    }
  }
  std::cout << j.dump(2) << '\n';
  return kExitOk;
}

}  // namespace

CommandAction add_flare_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "flare", "Lens flare detection on one image: flare direction, flares and mask as JSON");
  auto o = std::make_shared<FlareOptions>();
  cmd->add_option("--image", o->image, "Image file (PNG, PGM or TIFF; colour is converted to mono)")
      ->required();
  auto* cam = cmd->add_option("--camera", o->camera,
                              "Camera file (config/cameras/*.yaml): intrinsics and mount");
  cmd->add_option("--hfov-deg", o->hfov_deg,
                  "Without --camera: horizontal field of view of an ideal pinhole with the "
                  "principal point at the image centre [deg]")
      ->check(CLI::Range(1.0, 170.0))
      ->capture_default_str()
      ->excludes(cam);
  add_frame_meta_options(cmd, o->meta);
  for (auto [flag, ref, what] : {std::tuple{"--mount-roll", &o->mount_roll_deg, "roll"},
                                 std::tuple{"--mount-pitch", &o->mount_pitch_deg, "pitch"},
                                 std::tuple{"--mount-yaw", &o->mount_yaw_deg, "yaw"}}) {
    cmd->add_option(
           flag, *ref,
           std::string("Without --camera: camera mount ") + what + " against the body [deg]")
        ->check(CLI::Range(-180.0, 180.0))
        ->capture_default_str()
        ->excludes(cam);
  }
  cmd->add_option("--window-px", o->window_px,
                  "Lens flare window width w at this image size [px]; default 120 px at 3296 px "
                  "width, scaled with the width")
      ->check(CLI::Range(4.0, 2000.0));
  cmd->add_option("--mask", o->mask_out, "Write the flare mask (8-bit PNG, 255 = flare)");
  cmd->add_option("--overlay", o->overlay_out,
                  "Write a downscaled overlay PNG: window, line, candidates, flares");
  cmd->add_option("--overlay-width", o->overlay_width, "Overlay width [px]")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  return [cmd, o]() { return run_flare(cmd->get_name(), *o, *cmd); };
}

}  // namespace aotrack::app
