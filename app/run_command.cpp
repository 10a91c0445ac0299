// `aotrack run`: the daemon. A staged real-time pipeline (runtime/frame_pipeline.h) over the
// detection chain (pipeline/frame_chain.h), fed by a recorded flight replayed at real-time speed (or
// a speed factor, or as fast as possible) or by a live camera (V4L2, Aravis) with live meta over
// UDP; tracks out as JSON lines and UDP datagrams, status and metrics over HTTP on localhost,
// systemd notify, SIGTERM/SIGINT drain, SIGHUP reload of the tunables.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "app/command.h"
#include "pipeline/horizon_refresher.h"
#include "app/live_source.h"
#include "app/metrics_text.h"
#include "app/preview_writer.h"
#include "app/rate_limited_log.h"
#include "app/run_feed.h"
#include "pipeline/shared_meta_feed.h"
#include "app/signal_watcher.h"
#include "app/status_server.h"
#include "app/systemd_notifier.h"
#include "app/track_outputs.h"
#include "capture/replay_schedule.h"
#include "capture/udp_meta_input.h"
#include "config/daemon_config.h"
#include "config/sequence_loader.h"
#include "core/angles.h"
#include "runtime/frame_pipeline.h"
#include "eval/eval_report.h"
#include "pipeline/frame_chain.h"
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

spdlog::level::level_enum level_of(const std::string& s) { return spdlog::level::from_str(s); }

// The frames' description for a live source: the configured camera (the first of the
// config's cameras) and the config's DTM, as a sequence without frame tables.
config::LoadedSequence live_description(const config::DaemonConfig& cfg) {
  config::LoadedSequence seq;
  seq.dir = cfg.file.parent_path();
  seq.description.name = "live";
  seq.description.cameras.push_back(cfg.cameras.front().spec);
  if (cfg.dtm) seq.description.dtm = *cfg.dtm;
  return seq;
}

// Frames are multi-megabyte buffers allocated and freed at the frame rate. By default glibc
// maps and unmaps each one, so every frame pays thousands of page faults to zero fresh pages
// (8 MP, one camera in real time: end-to-end p50 71 -> 55 ms, p90 126 -> 69 ms with this).
// Freed memory stays in the process heap instead; the heap then holds the peak working set.
void keep_frame_memory_mapped() {
  ::mallopt(M_MMAP_THRESHOLD, 256 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
  ::mallopt(M_TOP_PAD, 256 << 20);
  // One heap for every thread: what the warm-up touched is what the pipeline's workers get,
  // instead of each worker's own arena faulting in its pages on the first frames.
  ::mallopt(M_ARENA_MAX, 1);
}

int run(const RunArgs& a) {
  SignalWatcher signals;  // first: every thread created later inherits the blocked mask
  keep_frame_memory_mapped();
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
  const bool live = cfg.source->kind != config::SourceKind::kReplay;
  if (live && !a.camera.empty()) return usage_error("run", "--camera: only for a replay source");
  std::cerr << "# aotrack run: effective configuration\n" << config::daemon_config_yaml(cfg) << "\n";

  // --- the frames: a recorded flight, or a live camera ---
  config::LoadedSequence seq;
  if (live) {
    seq = live_description(cfg);
  } else {
    auto loaded = config::load_sequence(cfg.source->location);
    if (!loaded) {
      std::cerr << "aotrack run: " << loaded.error().message << '\n';
      return kExitFailure;
    }
    seq = std::move(*loaded);
    for (const auto& w : seq.warnings) spdlog::warn("{}", w.to_string());
  }
  pipeline::PipelineOptions popt;
  popt.lens_flare_filter = cfg.lens_flare_filter;
  popt.differencing = cfg.differencing;
  popt.algorithms = cfg.algorithms;
  popt.use_dtm = true;
  popt.continue_without_unreadable_dtm = true;  // degraded (ellipsoid horizon), not stopped
  if (a.max_frames > 0 && !live) popt.max_frames = a.max_frames;
  capture::ReplayOptions ropt;
  if (!a.camera.empty()) {
    ropt.camera = a.camera;
    auto& cams = seq.description.cameras;
    cams.erase(std::remove_if(cams.begin(), cams.end(),
                              [&](const core::CameraSpec& c) { return c.id != a.camera; }),
               cams.end());
    if (cams.empty()) return usage_error("run", "--camera: '" + a.camera + "' is not in the sequence");
  }
  auto chain_r = live ? pipeline::FrameChain::create_live(seq, popt) : pipeline::FrameChain::create(seq, popt);
  if (!chain_r) {
    std::cerr << "aotrack run: " << chain_r.error().message << '\n';
    return kExitFailure;
  }
  pipeline::FrameChain& chain = **chain_r;
  // A DTM was configured but could not be read: the chain runs on the ellipsoid.
  const bool dtm_unreadable = !seq.description.dtm.empty() && !chain.dtm();
  if (dtm_unreadable) {
    spdlog::error("{}; running degraded: ellipsoid horizon for the sky mask and ground filter",
                  chain.terrain_description());
  }
  {  // the first-frame costs (buffers, lazy initialisation) now, not on the first deadlines
    const auto w0 = std::chrono::steady_clock::now();
    if (auto w = chain.warm_up(); !w) {
      std::cerr << "aotrack run: " << w.error().message << '\n';
      return kExitFailure;
    }
    spdlog::info("warm-up: {:.0f} ms", std::chrono::duration<double, std::milli>(
                                           std::chrono::steady_clock::now() - w0).count());
  }
  // Paced runs (live, or replay at a real-time speed) recompute the terrain horizon off the
  // frame path; --speed max keeps the in-place, deterministic horizon of the evaluation.
  std::unique_ptr<pipeline::HorizonRefresher> horizon;
  if (live || cfg.source->speed > 0) {
    horizon = std::make_unique<pipeline::HorizonRefresher>(chain.dtm(), chain.horizon_options());
    chain.set_horizon_source([h = horizon.get()](const core::Geodetic& g) { return h->at(g); });
  }
  std::vector<capture::ReplayEvent> schedule;
  std::unique_ptr<capture::FrameSource> camera;
  const core::CameraSpec& model = seq.description.cameras.front();
  if (live) {
    auto src = open_live_source(*cfg.source, cfg.camera_source, model.intrinsics.width,
                                model.intrinsics.height);
    if (!src) {
      std::cerr << "aotrack run: " << src.error().message << '\n';
      return kExitFailure;
    }
    camera = std::move(*src);
    spdlog::info("camera {}", camera->describe());
  } else {
    auto sched = capture::build_replay_schedule(seq, ropt);
    if (!sched) {
      std::cerr << "aotrack run: " << sched.error().message << '\n';
      return kExitFailure;
    }
    schedule = std::move(*sched);
  }

  // --- meta: the recording's streams (replayed beside the frames), or live UDP inputs ---
  const auto& d = seq.description;
  core::MetaFeedOptions mopt =
      core::MetaFeedOptions::from(d.nav ? &*d.nav : nullptr, d.attitude ? &*d.attitude : nullptr);
  // Live: the newest sample is held this long past its time (the next one is not in yet).
  if (live) mopt.edge_tolerance_ns = static_cast<std::int64_t>(cfg.meta.max_age_s * 1e9);
  pipeline::SharedMetaFeed meta(mopt);
  RateLimitedLog rate_log;
  core::SystemClock clock;
  std::unique_ptr<capture::UdpMetaInput> meta_input;
  if (live && (cfg.meta.nmea_port >= 0 || cfg.meta.attitude_port >= 0)) {
    capture::UdpMetaInputConfig ucfg;
    ucfg.bind_address = cfg.meta.bind_address;
    ucfg.nmea_port = cfg.meta.nmea_port;
    ucfg.attitude_port = cfg.meta.attitude_port;
    capture::UdpMetaInput::Sink sink;
    sink.nav = [&](const core::NavSample& s) { meta.push_nav(s); };
    sink.attitude = [&](const core::AttitudeSample& s) { meta.push_attitude(s); };
    sink.error = [&](const std::string& e) { rate_log.warn("meta", "meta datagram rejected: " + e); };
    meta_input = std::make_unique<capture::UdpMetaInput>(ucfg, sink, clock);
    if (auto s = meta_input->start(); !s) {
      std::cerr << "aotrack run: " << s.error().message << '\n';
      return kExitFailure;
    }
    spdlog::info("live meta: NMEA on udp {}:{}, attitude on udp {}:{}", ucfg.bind_address,
                 meta_input->nmea_port(), ucfg.bind_address, meta_input->attitude_port());
  } else if (live) {
    spdlog::warn("no live meta input configured (meta.nmea_udp_port / attitude_udp_port): the "
                 "flare direction is image-only and there is no sky mask");
  }

  TrackOutputs outputs;
  if (auto s = outputs.open(cfg.outputs); !s) {
    std::cerr << "aotrack run: " << s.error().message << '\n';
    return kExitFailure;
  }
  std::unique_ptr<PreviewWriter> preview;
  if (cfg.outputs.preview_dir) {
    preview = std::make_unique<PreviewWriter>(*cfg.outputs.preview_dir, cfg.outputs.preview_every_n);
    if (auto s = preview->start(); !s) {
      std::cerr << "aotrack run: " << s.error().message << '\n';
      return kExitFailure;
    }
  }
  std::optional<eval::SequenceTruth> truth;
  if (!live) {
    if (auto t = eval::SequenceTruth::load(seq.dir)) truth = std::move(*t);
  }
  std::vector<tracking::TrackReport> all_reports;  // kept only to score against truth
  std::set<std::int64_t> announced;
  std::atomic<std::int64_t> active_tracks{0}, valid_tracks{0};
  std::atomic<bool> last_meta_valid{false};
  std::atomic<int> last_flare_method{-1};
  std::atomic<int> last_attitude_aided{-1};  // -1: no frame with attitude yet
  std::atomic<double> last_attitude_sigma_deg{0.0};

  // --- stages ---
  runtime::PipelineStages<pipeline::FrameSet> st;
  st.decode = [&](runtime::PipelineFrame<pipeline::FrameSet>& f, std::string& err) {
    auto s = chain.decode(f.data);
    if (!s) err = s.error().message;
    return static_cast<bool>(s);
  };
  st.flare = [&](runtime::PipelineFrame<pipeline::FrameSet>& f) {
    if (auto s = chain.prepare(f.data, meta.at(f.data.utc_ns)); !s) {
      rate_log.warn("prepare", "frame " + std::to_string(f.data.frame_index) + ": " + s.error().message);
    }
    last_meta_valid = f.data.meta.valid();
    for (const auto& cf : f.data.cameras) {
      if (cf.flare) last_flare_method = static_cast<int>(cf.flare->method);
    }
  };
  st.detect_morph = [&](runtime::PipelineFrame<pipeline::FrameSet>& f) {
    if (auto s = chain.detect_morph(f.data); !s) rate_log.warn("morph", s.error().message);
  };
  st.detect_diff = [&](runtime::PipelineFrame<pipeline::FrameSet>& f) {
    if (auto s = chain.detect_diff(f.data); !s) rate_log.warn("diff", s.error().message);
  };
  // Fusion of the two detectors and across cameras runs inside the tracker (tracking/fusion.h).
  st.fuse = [](runtime::PipelineFrame<pipeline::FrameSet>&) {};
  st.track = [&](runtime::PipelineFrame<pipeline::FrameSet>& f) {
    auto r = chain.track(f.data);
    if (!r) {
      rate_log.warn("track", r.error().message);
      return;
    }
    outputs.write(*r);
    if (preview) preview->offer(f.data, *r);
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
    if (r->stats.attitude_valid) {
      last_attitude_sigma_deg = r->stats.attitude_sigma_deg;
      last_attitude_aided = r->stats.attitude_aided ? 1 : 0;
    }
    if (truth) all_reports.insert(all_reports.end(), r->tracks.begin(), r->tracks.end());
  };
  st.sink = [&](const runtime::PipelineFrame<pipeline::FrameSet>& f) {
    if (f.ticket.fate == runtime::FrameFate::kFailed) {
      rate_log.warn("decode", "frame " + std::to_string(f.ticket.source_index) + " failed: " + f.ticket.failure);
    } else if (f.ticket.fate == runtime::FrameFate::kLate) {
      spdlog::debug("frame {} late at {}", f.ticket.source_index, runtime::stage_name(f.ticket.late_at));
      rate_log.warn("late", "frame " + std::to_string(f.ticket.source_index) + " dropped: late at " +
                                runtime::stage_name(f.ticket.late_at));
    }
  };
  st.dropped_at_input = [&](const runtime::FrameTicket& t) {
    rate_log.warn("input", "frame " + std::to_string(t.source_index) + " dropped at the input queue");
  };
  runtime::PipelineConfig pcfg = cfg.pipeline;
  if (!live && cfg.source->speed == 0) pcfg.deadline_ns = 60'000'000'000;  // as fast as possible
  runtime::FramePipeline<pipeline::FrameSet> pipeline(pcfg, st, clock);

  // --- service ---
  SystemdNotifier notifier;
  std::unique_ptr<StatusServer> server;
  LiveFeedCounters live_counters;
  auto service_status = [&] {
    ServiceStatus s;
    s.state = signals.stop_requested() ? "stopping" : "running";
    s.active_tracks = active_tracks.load();
    s.valid_tracks = valid_tracks.load();
    s.camera_connected = camera ? camera->stats().connected : true;
    s.meta_fresh = last_meta_valid.load();
    s.dtm_available = chain.dtm() != nullptr;
    if (const int m = last_flare_method.load(); m >= 0) {
      s.flare_method = std::string(flare::method_name(static_cast<flare::FlareMethod>(m)));
    }
    if (const int aided = last_attitude_aided.load(); aided >= 0) {
      s.attitude_aided = aided == 1;
      s.attitude_sigma_deg = last_attitude_sigma_deg.load();
    }
    if (camera) {
      const capture::SourceStats cs = camera->stats();
      s.camera = CameraCounters{cs.frames, cs.lost, cs.errors, cs.reconnects,
                                live_counters.size_mismatch.load()};
      if (!cs.connected) s.faults.push_back("camera disconnected; reconnecting");
    }
    if (meta_input) {
      const auto& mc = meta_input->counters();
      s.meta = MetaCounters{mc.datagrams.load(), mc.nav_samples.load(), mc.attitude_samples.load(),
                            mc.parse_errors.load()};
    } else if (live) {
      s.faults.push_back("no live meta input configured");
    }
    if (s.active_tracks >= 0 && !s.meta_fresh && pipeline.report().completed > 0) {
      s.faults.push_back("meta missing or stale: image-only flare direction, no sky mask");
    }
    if (!s.dtm_available) {
      s.faults.push_back(dtm_unreadable ? chain.terrain_description()
                                        : "no DTM: ellipsoid horizon");
    }
    if (!s.faults.empty() && s.state == "running") s.state = "degraded";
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
  notifier.ready(live ? "capturing from " + camera->describe()
                      : "replaying " + seq.description.name);

  // SIGHUP: the tunables (config/aotrack.yaml marks them) take effect without a restart.
  auto last_watchdog = std::chrono::steady_clock::now();
  auto service_tick = [&] {
    if (signals.take_reload()) {
      notifier.reloading();
      auto re = config::load_daemon_config(a.config);
      if (re) {
        spdlog::set_level(level_of(re->log_level));
        chain.set_lens_flare_filter(a.no_flare_filter ? false : re->lens_flare_filter);
        chain.set_differencing(re->differencing);
        if (preview) preview->set_every_n(re->outputs.preview_every_n);
        spdlog::info("SIGHUP: reloaded {}: log_level {}, lens_flare_filter {}, differencing {}, "
                     "preview_every_n {}; other changes need a restart",
                     a.config, re->log_level, re->lens_flare_filter && !a.no_flare_filter,
                     re->differencing, re->outputs.preview_every_n);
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
  };

  // --- feed ---
  FeedContext ctx{pipeline, chain, meta, clock, rate_log,
                  [&] { return signals.stop_requested(); }, service_tick, a.max_frames};
  FeedResult fed;
  if (live) {
    LiveFeedOptions lopt;
    lopt.width = model.intrinsics.width;
    lopt.height = model.intrinsics.height;
    fed = feed_live(ctx, *camera, lopt, live_counters);
  } else {
    ReplayFeedOptions ropts;
    ropts.speed = cfg.source->speed;
    ropts.input_queue_capacity = pcfg.input_queue_capacity;
    ropts.lead_camera = seq.description.cameras[0].id;
    fed = feed_replay(ctx, seq, std::move(schedule), ropts);
  }
  notifier.stopping();
  pipeline.drain();
  outputs.flush();
  if (meta_input) meta_input->stop();
  if (preview) preview->stop();
  if (server) server->stop();

  // --- summary ---
  const runtime::PipelineReport rep = pipeline.report();
  nlohmann::json summary = status_json(rep, service_status());
  summary["sequence"] = seq.description.name;
  summary["source"] = a.source.empty() ? cfg.source->location : a.source;
  summary["stopped_early"] = fed.stopped_early;
  if (!live) summary["speed"] = cfg.source->speed;
  summary["track_lines"] = outputs.lines();
  summary["terrain"] = chain.terrain_description();
  if (preview) {
    summary["preview"] = {{"dir", cfg.outputs.preview_dir->string()},
                          {"written", preview->written()},
                          {"skipped_busy", preview->skipped_busy()},
                          {"errors", preview->errors()}};
  }
  if (horizon) {
    summary["horizon"] = {{"recomputations", horizon->recomputations()},
                          {"stale_served", horizon->stale_served()},
                          {"failures", horizon->failures()}};
  }
  if (live) summary["clock_replaced"] = live_counters.clock_replaced.load();
  if (!fed.failure.empty()) summary["failure"] = fed.failure;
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
  if (!fed.failure.empty()) {
    std::cerr << "aotrack run: " << fed.failure << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

CommandAction add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "The daemon: a live camera or a recorded flight through the staged real-time pipeline");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("--config", a->config, "Daemon configuration (YAML)")->capture_default_str();
  cmd->add_option("--source", a->source,
                  "Frame source: replay:DIR | v4l2:/dev/videoN | aravis:NAME (camera name or serial)");
  cmd->add_option("--speed", a->speed, "Replay speed: realtime | max | a factor such as 2");
  cmd->add_option("--tracks", a->tracks, "Tracks as JSON lines to this file ('-' = stdout)");
  cmd->add_option("--camera", a->camera, "Replay only this camera of the sequence");
  cmd->add_option("--max-frames", a->max_frames,
                  "Stop after this many frames (0 = all; live: frames captured)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  cmd->add_option("--summary-json", a->summary_json, "Also write the closing summary here");
  cmd->add_flag("--no-flare-filter", a->no_flare_filter, "Run without the lens flare filter");
  cmd->add_flag("--sequential", a->sequential,
                "Deterministic mode: every stage on the calling thread, in order");
  return [a]() { return run(*a); };
}

}  // namespace aotrack::app
