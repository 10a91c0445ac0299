// `aotrack run`: the daemon (app/daemon.h). A staged real-time pipeline (runtime/) over the
// detection chain (pipeline/frame_chain.h), fed by a recorded flight replayed at real-time speed
// (or a speed factor, or as fast as possible) or by a live camera (V4L2, Aravis) with live meta
// over UDP; tracks out as JSON lines and UDP datagrams, status and metrics over HTTP on
// localhost, systemd notify, SIGTERM/SIGINT drain, SIGHUP reload of the tunables. This file
// merges the command line into the configuration and runs the daemon.
#include <malloc.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "app/command.h"
#include "app/daemon.h"
#include "app/signal_watcher.h"
#include "config/daemon_config.h"

namespace aotrack::app {
namespace {

struct RunArgs {
  std::string config = "config/aotrack.yaml";
  std::string source;
  std::string speed;
  std::string tracks;
  std::string camera;
  std::string summary_json;
  std::string preview_dir;
  int status_port = -1;     // -1: the file's
  int preview_every_n = 0;  // 0: the file's
  bool no_flare_filter = false;
  bool sequential = false;
  std::int64_t max_frames = 0;
};

// Frames are multi-megabyte buffers allocated and freed at the frame rate. By default glibc
// maps and unmaps each one, so every frame pays thousands of page faults to zero fresh pages
// (docs/results.md, the daemon at 8 MP). Freed memory stays in the process heap instead; the
// heap then holds the peak working set.
void keep_frame_memory_mapped() {
  ::mallopt(M_MMAP_THRESHOLD, 256 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
  ::mallopt(M_TOP_PAD, 256 << 20);
  // One heap for every thread: what the warm-up touched is what the pipeline's workers get,
  // instead of each worker's own arena faulting in its pages on the first frames.
  ::mallopt(M_ARENA_MAX, 1);
}

// The configuration file with the command line's overrides; a usage error names the argument.
std::optional<int> merge_command_line(const RunArgs& a, DaemonOptions& o) {
  auto cfg_r = config::load_daemon_config(a.config);
  if (!cfg_r) return usage_error("run", "--config: " + cfg_r.error().message);
  o.file_config = *cfg_r;
  o.config = *cfg_r;
  config::DaemonConfig& cfg = o.config;
  if (!a.source.empty()) {
    auto s = config::parse_source(a.source);
    if (!s) return usage_error("run", "--source: " + s.error().message);
    const double speed = cfg.source ? cfg.source->speed : 1.0;
    cfg.source = *s;
    cfg.source->speed = speed;
  }
  if (!a.speed.empty()) {
    auto v = config::parse_speed(a.speed);
    if (!v) return usage_error("run", "--speed: " + v.error().message);
    if (!cfg.source) return usage_error("run", "--speed: needs a source");
    cfg.source->speed = *v;
  }
  if (!a.tracks.empty()) cfg.outputs.tracks_file = a.tracks;
  if (!a.preview_dir.empty()) cfg.outputs.preview_dir = a.preview_dir;
  if (a.preview_every_n > 0) cfg.outputs.preview_every_n = a.preview_every_n;
  if (a.status_port >= 0) {
    cfg.status.enabled = true;
    cfg.status.port = a.status_port;
  }
  if (a.no_flare_filter) cfg.lens_flare_filter = false;
  if (a.sequential) cfg.pipeline.sequential = true;
  if (!cfg.source || cfg.source->location.empty()) {
    return usage_error("run",
                       "--source: no frame source (give --source or `source:` in the config)");
  }
  if (cfg.source->kind != config::SourceKind::kReplay && !a.camera.empty()) {
    return usage_error("run", "--camera: only for a replay source");
  }
  o.config_file = a.config;
  o.source_text = a.source;
  o.camera = a.camera;
  o.max_frames = a.max_frames;
  o.no_flare_filter = a.no_flare_filter;
  return std::nullopt;
}

int run(const RunArgs& a) {
  SignalWatcher signals;  // first: every thread created later inherits the blocked mask
  keep_frame_memory_mapped();
  spdlog::set_default_logger(spdlog::stderr_color_mt("aotrack"));
  DaemonOptions options;
  if (auto usage = merge_command_line(a, options)) return *usage;
  spdlog::set_level(spdlog::level::from_str(options.config.log_level));
  std::cerr << "# aotrack run: effective configuration\n"
            << config::daemon_config_yaml(options.config) << "\n";

  auto daemon = Daemon::open(options, signals);
  if (!daemon) {
    const std::string& why = daemon.error().message;
    if (why.rfind("--camera:", 0) == 0) return usage_error("run", why);
    std::cerr << "aotrack run: " << why << '\n';
    return kExitFailure;
  }
  (*daemon)->serve();
  (*daemon)->log_suppressed();
  const nlohmann::json summary = (*daemon)->summary();
  std::cerr << "# aotrack run: summary\n" << summary.dump(2) << '\n';
  int rc = kExitOk;
  if (!a.summary_json.empty()) {
    std::ofstream out(a.summary_json);
    out << summary.dump(2) << '\n';
    out.close();
    if (!out) {
      std::cerr << "aotrack run: cannot write " << a.summary_json << '\n';
      rc = kExitFailure;
    }
  }
  for (const std::string& p : (*daemon)->problems()) {
    std::cerr << "aotrack run: " << p << '\n';
    rc = kExitFailure;
  }
  return rc;
}

}  // namespace

CommandAction add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run",
      "The daemon: a live camera or a recorded flight through the staged real-time pipeline");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("--config", a->config, "Daemon configuration (YAML)")->capture_default_str();
  cmd->add_option(
      "--source", a->source,
      "Frame source: replay:DIR | v4l2:/dev/videoN | aravis:NAME (camera name or serial)");
  cmd->add_option("--speed", a->speed, "Replay speed: realtime | max | a factor such as 2");
  cmd->add_option("--tracks", a->tracks, "Tracks as JSON lines to this file ('-' = stdout)");
  cmd->add_option("--camera", a->camera, "Replay only this camera of the sequence");
  cmd->add_option("--max-frames", a->max_frames,
                  "Stop after this many frames (0 = all; live: frames captured)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  cmd->add_option("--summary-json", a->summary_json, "Also write the closing summary here");
  cmd->add_option("--preview-dir", a->preview_dir,
                  "Write annotated previews (PNG) here (outputs.preview_dir)");
  cmd->add_option("--preview-every", a->preview_every_n,
                  "A preview of every N-th frame (outputs.preview_every_n)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--status-port", a->status_port,
                  "Serve the live page, /status and /metrics on this port (status.port; 0 = any "
                  "free port, said in the log)")
      ->check(CLI::Range(0, 65535));
  cmd->add_flag("--no-flare-filter", a->no_flare_filter, "Run without the lens flare filter");
  cmd->add_flag("--sequential", a->sequential,
                "Deterministic mode: every stage on the calling thread, in order");
  return [a]() { return run(*a); };
}

}  // namespace aotrack::app
