#pragma once
// The daemon's configuration (`aotrack run --config FILE`): one YAML file, validated before any
// thread starts. Unknown keys and out-of-range values are errors naming the file, line, key and
// allowed range. Layout and defaults: config/aotrack.yaml (the shipped, documented default).
//
// Tunable parameters (reloaded on SIGHUP without a restart) are marked "tunable" below; the rest
// need a restart because they size threads, sockets or queues.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "config/algorithm_config.h"
#include "core/camera_spec.h"
#include "core/result.h"
#include "runtime/pipeline_config.h"

namespace aotrack::config {

struct DaemonCamera {
  std::string id;
  std::filesystem::path file;  // camera model (config/cameras/*.yaml), relative to the config
  core::CameraSpec spec;       // loaded from `file`
};

enum class SourceKind { kReplay, kV4l2, kAravis };

struct SourceConfig {
  SourceKind kind = SourceKind::kReplay;
  std::string location;  // replay: sequence directory; v4l2: /dev/videoN; aravis: camera name
  // Replay speed: 1 = real time, X = X times faster, 0 = as fast as possible.
  double speed = 1.0;
};
// "replay:DIR", "v4l2:/dev/video0", "aravis:NAME"; the error names the accepted forms.
core::Result<SourceConfig> parse_source(const std::string& text);
core::Result<double> parse_speed(const std::string& text);  // realtime | max | X > 0

// Settings of a live camera (v4l2: and aravis: sources); replay ignores them. The daemon maps
// them onto the capture module's V4L2 and Aravis settings.
struct LiveCameraConfig {
  int width = 0;   // 0: the camera model's width (frames must match the model)
  int height = 0;  // 0: the camera model's height
  int roi_x = 0;   // Aravis: offset of the region of interest on the sensor [px]
  int roi_y = 0;
  // auto | GREY | Y16 | YUYV | MJPG (V4L2); auto | Mono8 | Mono16 (Aravis). 16-bit -> 8 by >> 8.
  std::string pixel_format = "auto";
  double frame_rate_hz = 10.0;
  double exposure_us = 0.0;       // 0: leave the camera's setting
  std::optional<double> gain_db;  // unset: leave the camera's setting
  int buffers = 4;                // driver / stream buffers
  int reconnect_ms = 1000;        // retry interval after the camera went away
  int packet_size = 1400;         // GigE Vision stream packet size [bytes]; 0: negotiate
  bool fake_interface = false;    // Aravis: also list the in-process Fake camera (Fake_1)
};

struct MetaInputConfig {
  std::string bind_address = "127.0.0.1";
  int nmea_port = -1;      // -1: off
  int attitude_port = -1;  // -1: off
  double max_age_s = 1.0;  // older meta is stale -> image-only flare direction (read at start)
  // A sample stamped further than this from its arrival (ahead or behind) is rejected.
  double max_time_offset_s = 3.0;
};

struct OutputConfig {
  std::optional<std::filesystem::path> tracks_file;  // JSON lines; "-" = stdout
  std::optional<std::string> udp_address;            // "host:port" for track datagrams
  std::optional<std::filesystem::path> preview_dir;  // annotated PNGs
  int preview_every_n = 10;                          // tunable
};

struct StatusConfig {
  bool enabled = true;
  std::string bind_address = "127.0.0.1";
  int port = 8078;
  // The live page's previews (GET /preview/<camera>.jpg): encoded at most this often per camera
  // (0: no previews), this wide, at this JPEG quality.
  double preview_fps = 4.0;
  int preview_width = 800;
  int preview_jpeg_quality = 75;
};

struct DaemonConfig {
  std::filesystem::path file;  // where it was loaded from
  std::vector<DaemonCamera> cameras;
  std::optional<SourceConfig> source;  // overridden by --source
  LiveCameraConfig camera_source;
  runtime::PipelineConfig pipeline;
  MetaInputConfig meta;
  std::optional<std::filesystem::path> dtm;
  bool lens_flare_filter = true;  // tunable
  bool differencing = true;       // tunable
  OutputConfig outputs;
  StatusConfig status;
  std::string log_level = "info";  // tunable: trace | debug | info | warn | error
  // flare:, detectors:, fusion:, tracking: (config/algorithm_config.h); need a restart.
  AlgorithmConfig algorithms;
};

core::Result<DaemonConfig> load_daemon_config(const std::filesystem::path& file);
core::Result<DaemonConfig> parse_daemon_config(const std::string& text, const std::string& name,
                                               const std::filesystem::path& base_dir);
// The effective configuration as YAML (printed at start-up).
std::string daemon_config_yaml(const DaemonConfig& c);

}  // namespace aotrack::config
