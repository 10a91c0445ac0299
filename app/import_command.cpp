// `aotrack import g1000 LOG.csv --out DIR` and `aotrack import ulog FILE.ulg --out DIR`: a real
// flight log -> a meta-only sequence (nav.csv, attitude.csv, sequence.yaml).
// `aotrack import video FILE --out DIR`: a camera's video alone -> a one-camera sequence.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/command.h"
#include "capture/log_import.h"
#include "capture/video_import.h"
#include "config/camera_yaml.h"
#include "core/angles.h"

namespace aotrack::app {

namespace {

struct ImportOptions {
  std::string input;
  std::string out;
  std::string name;
  bool overwrite = false;
};

void add_common(CLI::App& sub, ImportOptions& o, const char* what) {
  sub.add_option("input", o.input, what)->required()->check(CLI::ExistingFile);
  sub.add_option("--out", o.out, "Output sequence directory (created; must be empty)")->required();
  sub.add_option("--name", o.name, "Sequence name in sequence.yaml; default: the input's stem");
  sub.add_flag("--overwrite", o.overwrite, "Replace files in a non-empty --out directory");
}

int finish(const std::string& cmd, const ImportOptions& o,
           core::Result<capture::ImportedMeta> meta) {
  if (!meta) {
    std::cerr << "aotrack " << cmd << ": " << meta.error().message << '\n';
    return kExitFailure;
  }
  for (const auto& w : meta->warnings) std::cerr << w.to_string() << '\n';
  const std::string name = o.name.empty() ? std::filesystem::path(o.input).stem().string() : o.name;
  auto s = capture::write_meta_sequence(*meta, o.out, name, o.overwrite);
  if (!s) {
    std::cerr << "aotrack " << cmd << ": " << s.error().message << '\n';
    return kExitFailure;
  }
  std::cout << "imported " << meta->source << " -> " << o.out << ": " << meta->nav.size()
            << " nav samples, " << meta->attitude.size() << " attitude samples";
  if (!meta->nav.empty()) {
    std::cout << ", " << core::format_utc(meta->nav.front().utc_ns) << " .. "
              << core::format_utc(meta->nav.back().utc_ns);
  }
  std::cout << ", best fix " << meta->best_fix << '\n';
  if (meta->rows_without_position > 0 || meta->rows_without_attitude > 0 ||
      meta->rows_rejected > 0 || meta->gps_without_fix > 0) {
    std::cout << "skipped: " << meta->rows_without_position << " rows without position, "
              << meta->rows_without_attitude << " without attitude, " << meta->gps_without_fix
              << " GPS records without fix, " << meta->rows_rejected << " unusable\n";
  }
  return kExitOk;
}

struct VideoOptions {
  std::string input, out, name, camera, start_utc = "2000-01-01T00:00:00Z", labels;
  double hfov_deg = 30.0;
  std::optional<double> fps;
  bool overwrite = false;
};

int import_video(const VideoOptions& v) {
  capture::VideoImportOptions o;
  o.video = v.input;
  o.out = v.out;
  o.name = v.name;
  o.hfov_deg = v.hfov_deg;
  o.fps = v.fps;
  o.overwrite = v.overwrite;
  if (!v.labels.empty()) o.labels = v.labels;
  auto t = core::parse_utc(v.start_utc);
  if (!t) return usage_error("import video", "--start-utc: " + t.error().message);
  o.start_utc = *t;
  if (!v.camera.empty()) {
    auto cam = config::load_camera_yaml(v.camera);
    if (!cam) return usage_error("import video", "--camera: " + cam.error().message);
    o.camera = *cam;
  }
  auto r = capture::import_video(o);
  if (!r) {
    std::cerr << "aotrack import video: " << r.error().message << '\n';
    return kExitFailure;
  }
  std::cout << "imported " << v.input << " -> " << v.out << ": " << r->frames << " frames, "
            << r->width << "x" << r->height << " at " << r->fps << " fps";
  if (!v.labels.empty()) std::cout << ", " << r->boxes << " labelled boxes";
  std::cout << '\n';
  if (r->boxes_outside > 0) {
    std::cerr << "warning: " << r->boxes_outside << " labelled boxes are for frames past the "
              << "video's last frame (" << r->frames - 1 << ")\n";
  }
  return kExitOk;
}

}  // namespace

CommandAction add_import_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "import",
      "Import a real flight log (Garmin G1000 CSV, PX4 ULog) as a meta-only sequence, or a "
      "camera's video as a sequence without meta");
  cmd->require_subcommand(1);
  auto g = std::make_shared<ImportOptions>();
  auto u = std::make_shared<ImportOptions>();
  auto* g1000 = cmd->add_subcommand(
      "g1000",
      "Garmin G1000 CSV log: local time + UTCOfst -> UTC, HDG + MagVar -> true heading, "
      "AltGPS (ellipsoid) or AltMSL in ft -> m; rows without position are skipped");
  add_common(*g1000, *g, "G1000 CSV log file");
  auto* ulog = cmd->add_subcommand(
      "ulog", "PX4 ULog: vehicle_attitude and vehicle_gps_position, put on UTC by the GPS time");
  add_common(*ulog, *u, "PX4 .ulg file");
  auto v = std::make_shared<VideoOptions>();
  auto* video = cmd->add_subcommand(
      "video",
      "A camera's video alone (no nav, no attitude) as a one-camera sequence, with labelled "
      "boxes as truth/boxes.csv");
  video->add_option("input", v->input, "Video file (any format Debian's OpenCV decodes)")
      ->required()
      ->check(CLI::ExistingFile);
  video->add_option("--out", v->out, "Output sequence directory (created; must be empty)")
      ->required();
  video->add_option("--name", v->name, "Sequence name; default: the video's stem");
  auto* hfov = video->add_option("--hfov-deg", v->hfov_deg,
                                 "Horizontal field of view of an ideal pinhole [deg]")
                   ->check(CLI::Range(1.0, 179.0))
                   ->capture_default_str();
  video->add_option("--camera", v->camera, "Camera file (config/cameras/*.yaml) instead")
      ->check(CLI::ExistingFile)
      ->excludes(hfov);
  video->add_option("--fps", v->fps, "Frame rate; default: the video's own")
      ->check(CLI::Range(0.001, 10000.0));
  video->add_option("--start-utc", v->start_utc, "Time of the first frame, ISO-8601 with zone")
      ->capture_default_str();
  video->add_option("--labels", v->labels,
                    "Boxes: frame_index,object_id,class,x,y,width,height or "
                    "frame,label,x,y,width,height (Svanstrom et al.)")
      ->check(CLI::ExistingFile);
  video->add_flag("--overwrite", v->overwrite, "Replace files in a non-empty --out directory");
  return [g1000, ulog, video, g, u, v]() {
    if (g1000->parsed()) return finish("import g1000", *g, capture::import_g1000_csv(g->input));
    if (ulog->parsed()) return finish("import ulog", *u, capture::import_ulog(u->input));
    if (video->parsed()) return import_video(*v);
    return usage_error("import", "expected a subcommand: g1000, ulog or video");
  };
}

}  // namespace aotrack::app
