// `aotrack run`: the daemon. A staged real-time pipeline (core/frame_pipeline.h) over the
// detection chain (eval/frame_chain.h): replay of a recorded flight at real-time speed (or a
// speed factor, or as fast as possible), tracks out as JSON lines and UDP datagrams, status and
// metrics over HTTP on localhost, systemd notify, SIGTERM/SIGINT drain, SIGHUP reload.
#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <algorithm>
#include <fstream>
#include <thread>

#include "app/command.h"
#include "app/metrics_text.h"
#include "app/rate_limited_log.h"
#include "app/status_server.h"
#include "app/systemd_notifier.h"
#include "app/track_outputs.h"
#include "capture/replay_schedule.h"
#include "config/daemon_config.h"
#include "config/sequence_loader.h"
#include "core/angles.h"
#include "core/frame_pipeline.h"
#include "core/pacer.h"
#include "eval/eval_report.h"
#include "eval/frame_chain.h"
#include "eval/sequence_truth.h"
#include "eval/track_evaluation.h"

namespace aotrack::app {
namespace {

struct RunArgs {
  std::string config = "config/aotrack.yaml";
  std::string source;
  std::string speed;
  std::string tracks;
  std::string camera;
  std::string summary_json;
  bool no_flare_filter = false;
  bool sequential = false;
  std::int64_t max_frames = 0;
};

// Signals arrive on one thread (sigwait), never in the middle of a stage.
class SignalWatcher {
 public:
  SignalWatcher() {
    sigemptyset(&set_);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGUSR1}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);  // before any other thread starts
    thread_ = std::thread([this] {
      for (;;) {
        int sig = 0;
        if (sigwait(&set_, &sig) != 0) continue;
        if (sig == SIGUSR1) return;  // our own wake-up at exit
        if (sig == SIGHUP) {
          reload_.store(true);
        } else {
          stop_.store(true);
        }
      }
    });
  }
  ~SignalWatcher() {
    pthread_kill(thread_.native_handle(), SIGUSR1);
    thread_.join();
  }
  bool stop_requested() const { return stop_.load(); }
  bool take_reload() { return reload_.exchange(false); }

 private:
  sigset_t set_{};
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> reload_{false};
};

// The meta feed shared by the replay thread (pushes) and the prepare stage (reads).
class SharedMetaFeed {
 public:
  explicit SharedMetaFeed(core::MetaFeedOptions o) : feed_(o) {}
  void push_nav(const core::NavSample& s) {
    std::lock_guard<std::mutex> l(m_);
    feed_.push_nav(s);
  }
  void push_attitude(const core::AttitudeSample& s) {
    std::lock_guard<std::mutex> l(m_);
    feed_.push_attitude(s);
  }
  core::FrameMeta at(core::UtcNs t) const {
    std::lock_guard<std::mutex> l(m_);
    return feed_.at(t);
  }

 private:
  mutable std::mutex m_;
  core::MetaFeed feed_;
};

spdlog::level::level_enum level_of(const std::string& s) { return spdlog::level::from_str(s); }

int run(const RunArgs& a) {
  SignalWatcher signals;  // first: every thread created later inherits the blocked mask
  spdlog::set_default_logger(spdlog::stderr_color_mt("aotrack"));
  auto cfg_r = config::load_daemon_config(a.config);
  if (!cfg_r) return usage_error("run", "--config: " + cfg_r.error().message);
  config::DaemonConfig cfg = *cfg_r;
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
  if (a.no_flare_filter) cfg.lens_flare_filter = false;
  if (a.sequential) cfg.pipeline.sequential = true;
  spdlog::set_level(level_of(cfg.log_level));
  if (!cfg.source || cfg.source->location.empty()) {
    return usage_error("run", "--source: no frame source (give --source or `source:` in the config)");
  }
  if (cfg.source->kind != config::SourceKind::kReplay) {
    std::cerr << "aotrack run: source '" << (cfg.source->kind == config::SourceKind::kV4l2 ? "v4l2" : "aravis")
              << ":" << cfg.source->location
              << "': live cameras are not built into this version yet (replay only)\n";
    return kExitFailure;
  }
  std::cerr << "# aotrack run: effective configuration\n" << config::daemon_config_yaml(cfg) << "\n";

  // --- the recorded flight ---
  auto seq = config::load_sequence(cfg.source->location);
  if (!seq) {
    std::cerr << "aotrack run: " << seq.error().message << '\n';
    return kExitFailure;
  }
  for (const auto& w : seq->warnings) spdlog::warn("{}", w.to_string());
  eval::PipelineOptions popt;
  popt.lens_flare_filter = cfg.lens_flare_filter;
  popt.differencing = cfg.differencing;
  popt.use_dtm = true;
  if (a.max_frames > 0) popt.max_frames = a.max_frames;
  capture::ReplayOptions ropt;
  if (!a.camera.empty()) {
    ropt.camera = a.camera;
    auto& cams = seq->description.cameras;
    cams.erase(std::remove_if(cams.begin(), cams.end(),
                              [&](const core::CameraSpec& c) { return c.id != a.camera; }),
               cams.end());
    if (cams.empty()) return usage_error("run", "--camera: '" + a.camera + "' is not in the sequence");
  }
  auto chain_r = eval::FrameChain::create(*seq, popt);
  if (!chain_r) {
    std::cerr << "aotrack run: " << chain_r.error().message << '\n';
    return kExitFailure;
  }
  eval::FrameChain& chain = **chain_r;
  auto schedule = capture::build_replay_schedule(*seq, ropt);
  if (!schedule) {
    std::cerr << "aotrack run: " << schedule.error().message << '\n';
    return kExitFailure;
  }
  // Frame sets are driven by the first camera's frames; the others join by frame index.
  const std::string& lead_camera = seq->description.cameras[0].id;
  std::map<std::size_t, std::size_t> set_of_row;  // first camera's row -> set row
  for (std::size_t r = 0; r < chain.size(); ++r) set_of_row[r] = r;

  const auto& d = seq->description;
  SharedMetaFeed meta(core::MetaFeedOptions::from(d.nav ? &*d.nav : nullptr,
                                                  d.attitude ? &*d.attitude : nullptr));
  TrackOutputs outputs;
  if (auto s = outputs.open(cfg.outputs); !s) {
    std::cerr << "aotrack run: " << s.error().message << '\n';
    return kExitFailure;
  }
  std::optional<eval::SequenceTruth> truth;
  if (auto t = eval::SequenceTruth::load(seq->dir)) truth = std::move(*t);
  std::vector<tracking::TrackReport> all_reports;  // kept only to score against truth
  std::set<std::int64_t> announced;
  std::atomic<std::int64_t> active_tracks{0}, valid_tracks{0};
  RateLimitedLog rate_log;

  // --- stages ---
  core::SystemClock clock;
  core::PipelineStages<eval::FrameSet> st;
  st.decode = [&](core::PipelineFrame<eval::FrameSet>& f, std::string& err) {
    auto s = chain.decode(f.data);
    if (!s) err = s.error().message;
    return static_cast<bool>(s);
  };
  st.flare = [&](core::PipelineFrame<eval::FrameSet>& f) {
    if (auto s = chain.prepare(f.data, meta.at(f.data.utc_ns)); !s) {
      rate_log.warn("prepare", "frame " + std::to_string(f.data.frame_index) + ": " + s.error().message);
    }
  };
  st.detect_morph = [&](core::PipelineFrame<eval::FrameSet>& f) {
    if (auto s = chain.detect_morph(f.data); !s) rate_log.warn("morph", s.error().message);
  };
  st.detect_diff = [&](core::PipelineFrame<eval::FrameSet>& f) {
    if (auto s = chain.detect_diff(f.data); !s) rate_log.warn("diff", s.error().message);
  };
  // Fusion of the two detectors and across cameras runs inside the tracker (tracking/fusion.h).
  st.fuse = [](core::PipelineFrame<eval::FrameSet>&) {};
  st.track = [&](core::PipelineFrame<eval::FrameSet>& f) {
    auto r = chain.track(f.data);
    if (!r) {
      rate_log.warn("track", r.error().message);
      return;
    }
    outputs.write(*r);
    std::int64_t active = 0, valid = 0;
    for (const auto& tr : r->tracks) {
      if (tr.status != tracking::TrackStatus::kDeleted) ++active;
      if (!tr.valid) continue;
      ++valid;
      if (announced.insert(tr.id).second) {
        spdlog::info("track {} valid at frame {} ({}): azimuth {:.2f} deg, elevation {:.2f} deg, camera {}",
                     tr.id, tr.frame_index, core::format_utc(tr.utc_ns),
                     core::rad2deg(tr.azimuth_rad), core::rad2deg(tr.elevation_rad), tr.camera_id);
      }
    }
    active_tracks = active;
    valid_tracks = valid;
    if (truth) all_reports.insert(all_reports.end(), r->tracks.begin(), r->tracks.end());
  };
  st.sink = [&](const core::PipelineFrame<eval::FrameSet>& f) {
    if (f.ticket.fate == core::FrameFate::kFailed) {
      rate_log.warn("decode", "frame " + std::to_string(f.ticket.source_index) + " failed: " + f.ticket.failure);
    } else if (f.ticket.fate == core::FrameFate::kLate) {
      rate_log.warn("late", "frame " + std::to_string(f.ticket.source_index) + " dropped: late at " +
                                core::stage_name(f.ticket.late_at));
    }
  };
  st.dropped_at_input = [&](const core::FrameTicket& t) {
    rate_log.warn("input", "frame " + std::to_string(t.source_index) + " dropped at the input queue");
  };
  core::PipelineConfig pcfg = cfg.pipeline;
  if (cfg.source->speed == 0) pcfg.deadline_ns = 60'000'000'000;  // as fast as possible: no deadline
  core::FramePipeline<eval::FrameSet> pipeline(pcfg, st, clock);

  // --- service ---
  SystemdNotifier notifier;
  std::unique_ptr<StatusServer> server;
  auto service_status = [&] {
    ServiceStatus s;
    s.state = signals.stop_requested() ? "stopping" : "running";
    s.active_tracks = active_tracks.load();
    s.valid_tracks = valid_tracks.load();
    s.camera_connected = true;
    s.meta_fresh = true;
    s.dtm_available = chain.terrain_description().rfind("DTM", 0) == 0;
    return s;
  };
  if (cfg.status.enabled) {
    server = std::make_unique<StatusServer>(
        StatusServerConfig{cfg.status.bind_address, cfg.status.port},
        [&] { return prometheus_text(pipeline.report(), service_status()); },
        [&] { return status_json(pipeline.report(), service_status()).dump(2); });
    if (auto p = server->start(); !p) {
      spdlog::warn("{}; continuing without the status endpoint", p.error().message);
      server.reset();
    } else {
      spdlog::info("status on http://{}:{}/metrics and /status", cfg.status.bind_address, *p);
    }
  }
  notifier.ready("replaying " + seq->description.name);

  // --- replay ---
  core::RealSleeper sleeper;
  core::Pacer pacer(clock, sleeper, cfg.source->speed);
  // Meta runs ahead of the frames by this much, as on board where the 50-200 Hz attitude and the
  // GPS arrive while a frame is still being exposed and read out: the frame's own bracketing
  // samples are in the feed when its flare stage runs.
  constexpr std::int64_t kMetaLeadNs = 200'000'000;
  pacer.start(schedule->front().recorded_utc - kMetaLeadNs);
  auto last_watchdog = std::chrono::steady_clock::now();
  std::size_t frames_submitted = 0;
  bool stopped_early = false;
  std::vector<capture::ReplayEvent> events = *schedule;
  for (auto& e : events) {
    if (e.kind != capture::ReplayEvent::Kind::kFrame) e.recorded_utc -= kMetaLeadNs;
  }
  std::stable_sort(events.begin(), events.end(), [](const auto& x, const auto& y) {
    return x.recorded_utc < y.recorded_utc;
  });
  for (const capture::ReplayEvent& e : events) {
    if (signals.stop_requested()) {
      stopped_early = true;
      break;
    }
    if (signals.take_reload()) {
      notifier.reloading();
      auto re = config::load_daemon_config(a.config);
      if (re) {
        spdlog::set_level(level_of(re->log_level));
        spdlog::info("SIGHUP: reloaded {} (log_level {}); other changes need a restart", a.config,
                     re->log_level);
      } else {
        spdlog::error("SIGHUP: {} not reloaded: {}", a.config, re.error().message);
      }
      notifier.ready();
    }
    if (notifier.watchdog_interval() &&
        std::chrono::steady_clock::now() - last_watchdog > *notifier.watchdog_interval()) {
      notifier.watchdog();
      last_watchdog = std::chrono::steady_clock::now();
    }
    const core::UtcNs wall = pacer.wait_until(e.recorded_utc);
    switch (e.kind) {
      case capture::ReplayEvent::Kind::kNav:
        meta.push_nav(seq->nav[e.index]);
        break;
      case capture::ReplayEvent::Kind::kAttitude:
        meta.push_attitude(seq->attitude[e.index]);
        break;
      case capture::ReplayEvent::Kind::kFrame: {
        if (seq->description.cameras[e.camera].id != lead_camera) break;  // joins the lead's set
        const auto it = set_of_row.find(e.index);
        if (it == set_of_row.end()) break;  // beyond --max-frames
        if (cfg.source->speed == 0) {
          // As fast as possible: wait for room instead of dropping.
          while (pipeline.report().input_depth >= pcfg.input_queue_capacity) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));  // leave the cores to the stages
          }
        }
        pipeline.submit(chain.make_set(it->second), wall, e.index);
        ++frames_submitted;
        break;
      }
    }
  }
  notifier.stopping();
  pipeline.drain();
  outputs.flush();
  if (server) server->stop();

  // --- summary ---
  const core::PipelineReport rep = pipeline.report();
  nlohmann::json summary = status_json(rep, service_status());
  summary["sequence"] = seq->description.name;
  summary["stopped_early"] = stopped_early;
  summary["speed"] = cfg.source->speed;
  summary["track_lines"] = outputs.lines();
  summary["terrain"] = chain.terrain_description();
  if (truth) {
    const eval::TrackEvaluation ev = eval::evaluate_tracks(*truth, all_reports);
    nlohmann::json intr = nlohmann::json::array();
    for (const auto& i : ev.intruders) {
      nlohmann::json j{{"id", i.id}, {"frames_in_view", i.frames_in_view}};
      if (i.first) {
        j["first_track_distance_m"] = i.first->distance_m;
        j["first_track_ttc_s"] = i.first->ttc_s;
      } else {
        j["first_track_distance_m"] = nullptr;
      }
      intr.push_back(j);
    }
    summary["truth"] = {{"intruders", intr},
                        {"false_tracks", ev.false_tracks.size()},
                        {"flare_false_tracks", ev.flare_false_tracks}};
  }
  std::cerr << "# aotrack run: summary\n" << summary.dump(2) << '\n';
  if (!a.summary_json.empty()) {
    std::ofstream out(a.summary_json);
    out << summary.dump(2) << '\n';
    if (!out) std::cerr << "aotrack run: cannot write " << a.summary_json << '\n';
  }
  return kExitOk;
}

}  // namespace

CommandAction add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "The daemon: replay a recorded flight through the staged real-time pipeline");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("--config", a->config, "Daemon configuration (YAML)")->capture_default_str();
  cmd->add_option("--source", a->source,
                  "Frame source: replay:DIR (v4l2:/dev/videoN and aravis:NAME are not built yet)");
  cmd->add_option("--speed", a->speed, "Replay speed: realtime | max | a factor such as 2");
  cmd->add_option("--tracks", a->tracks, "Tracks as JSON lines to this file ('-' = stdout)");
  cmd->add_option("--camera", a->camera, "Replay only this camera of the sequence");
  cmd->add_option("--max-frames", a->max_frames, "Stop after this many frames (0 = all)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  cmd->add_option("--summary-json", a->summary_json, "Also write the closing summary here");
  cmd->add_flag("--no-flare-filter", a->no_flare_filter, "Run without the lens flare filter");
  cmd->add_flag("--sequential", a->sequential,
                "Deterministic mode: every stage on the calling thread, in order");
  return [a]() { return run(*a); };
}

}  // namespace aotrack::app
