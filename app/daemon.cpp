#include "app/daemon.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "app/live_source.h"
#include "core/angles.h"
#include "core/time.h"
#include "sequence/sequence.h"
#include "terrain/dtm.h"

namespace aotrack::app {
namespace {

// The frames' description for a live source: the configured camera (the first of the
// config's cameras) and the config's DTM, as a sequence without frame tables.
sequence::LoadedSequence live_description(const config::DaemonConfig& cfg) {
  sequence::LoadedSequence seq;
  seq.dir = cfg.file.parent_path();
  seq.description.name = "live";
  seq.description.cameras.push_back(cfg.cameras.front().spec);
  if (cfg.dtm) seq.description.dtm = *cfg.dtm;
  return seq;
}

spdlog::level::level_enum level_of(const std::string& s) { return spdlog::level::from_str(s); }

}  // namespace

Daemon::Daemon(const DaemonOptions& options, SignalWatcher& signals)
    : opt_(options),
      cfg_(opt_.config),
      signals_(signals),
      live_(cfg_.source->kind != config::SourceKind::kReplay),
      last_watchdog_(std::chrono::steady_clock::now()) {}

Daemon::~Daemon() {
  // The server reads the pipeline's report; the pipeline's stages write the members above it.
  if (server_) server_->stop();
  server_.reset();
  if (pipeline_) pipeline_->drain();
  pipeline_.reset();
}

core::Result<std::unique_ptr<Daemon>> Daemon::open(const DaemonOptions& options,
                                                   SignalWatcher& signals) {
  std::unique_ptr<Daemon> d(new Daemon(options, signals));
  if (auto s = d->open_frames(); !s) return s.error();
  if (auto s = d->open_chain(); !s) return s.error();
  if (auto s = d->open_meta(); !s) return s.error();
  if (auto s = d->open_outputs(); !s) return s.error();
  d->build_pipeline();
  d->start_status();
  return d;
}

core::Status Daemon::open_frames() {
  if (live_) {
    seq_ = live_description(cfg_);
    return core::ok_status();
  }
  auto loaded = sequence::load_sequence(cfg_.source->location);
  if (!loaded) return loaded.error();
  seq_ = std::move(*loaded);
  for (const auto& w : seq_.warnings) spdlog::warn("{}", w.to_string());
  warn_config_cameras_unused();
  // The config's DTM, when it names one, is the one the replay uses (the user set it for this
  // run); said, since the sequence may name another.
  if (cfg_.dtm) {
    const std::filesystem::path own = seq_.description.dtm.empty()
                                          ? std::filesystem::path{}
                                          : sequence::resolve_path(seq_.dir, seq_.description.dtm);
    const std::filesystem::path mine = std::filesystem::absolute(*cfg_.dtm);
    if (own.empty() || std::filesystem::absolute(own) != mine) {
      spdlog::info("dtm: the config's {} instead of the sequence's {}", mine.string(),
                   own.empty() ? std::string("(none)") : own.string());
    }
    seq_.description.dtm = mine;
  }
  if (!opt_.camera.empty()) {
    auto& cams = seq_.description.cameras;
    cams.erase(std::remove_if(cams.begin(), cams.end(),
                              [&](const core::CameraSpec& c) { return c.id != opt_.camera; }),
               cams.end());
    if (cams.empty()) return core::Error{"--camera: '" + opt_.camera + "' is not in the sequence"};
  }
  return core::ok_status();
}

// A replay runs on the sequence's own cameras: the config's are for live sources. Said when they
// differ, so that a config camera is never ignored in silence.
void Daemon::warn_config_cameras_unused() const {
  std::string seq_cams;
  for (const auto& c : seq_.description.cameras) {
    seq_cams += (seq_cams.empty() ? "" : ", ") + c.id + " " + std::to_string(c.intrinsics.width) +
                "x" + std::to_string(c.intrinsics.height);
  }
  for (const config::DaemonCamera& c : cfg_.cameras) {
    const auto& k = c.spec.intrinsics;
    const auto it = std::find_if(seq_.description.cameras.begin(), seq_.description.cameras.end(),
                                 [&](const core::CameraSpec& s) { return s.id == c.id; });
    const std::string mine =
        "config camera '" + c.id + "' (" + std::to_string(k.width) + "x" + std::to_string(k.height);
    if (it == seq_.description.cameras.end()) {
      spdlog::warn(
          "{}) is not in the sequence (cameras: {}): a replay uses the sequence's own "
          "camera models; the config's apply to live sources",
          mine, seq_cams);
    } else if (it->intrinsics.width != k.width || it->intrinsics.height != k.height) {
      spdlog::warn("{}) differs from the sequence's {}x{}: a replay uses the sequence's model",
                   mine, it->intrinsics.width, it->intrinsics.height);
    }
  }
}

core::Status Daemon::open_chain() {
  pipeline::PipelineOptions popt;
  popt.lens_flare_filter = cfg_.lens_flare_filter;
  popt.differencing = cfg_.differencing;
  popt.algorithms = cfg_.algorithms;
  popt.use_dtm = true;
  popt.continue_without_unreadable_dtm = true;  // degraded (ellipsoid horizon), not stopped
  if (opt_.max_frames > 0 && !live_) popt.max_frames = opt_.max_frames;
  auto chain = live_ ? pipeline::FrameChain::create_live(seq_, popt)
                     : pipeline::FrameChain::create(seq_, popt);
  if (!chain) return chain.error();
  chain_ = std::move(*chain);
  // A DTM was configured but could not be read: the chain runs on the ellipsoid.
  if (!seq_.description.dtm.empty() && !chain_->dtm()) {
    spdlog::error("{}; running degraded: ellipsoid horizon for the sky mask and ground filter",
                  chain_->terrain_description());
  }
  // The first-frame costs (buffers, lazy initialisation) now, not on the first deadlines.
  const auto w0 = std::chrono::steady_clock::now();
  if (auto w = chain_->warm_up(); !w) return w.error();
  spdlog::info(
      "warm-up: {:.0f} ms",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
  // Paced runs (live, or replay at a real-time speed) recompute the terrain horizon off the
  // frame path; --speed max keeps the in-place, deterministic horizon of the evaluation.
  if (live_ || cfg_.source->speed > 0) {
    horizon_ =
        std::make_unique<pipeline::HorizonRefresher>(chain_->dtm(), chain_->horizon_options());
    chain_->set_horizon_source([h = horizon_.get()](const core::Geodetic& g) { return h->at(g); });
  }
  const core::CameraSpec& model = seq_.description.cameras.front();
  if (live_) {
    auto src = open_live_source(*cfg_.source, cfg_.camera_source, model.intrinsics.width,
                                model.intrinsics.height);
    if (!src) return src.error();
    camera_ = std::move(*src);
    spdlog::info("camera {}", camera_->describe());
    return core::ok_status();
  }
  sequence::ReplayOptions ropt;
  if (!opt_.camera.empty()) ropt.camera = opt_.camera;
  auto sched = sequence::build_replay_schedule(seq_, ropt);
  if (!sched) return sched.error();
  schedule_ = std::move(*sched);
  return core::ok_status();
}

core::Status Daemon::open_meta() {
  // The recording's streams (replayed beside the frames), or live UDP inputs.
  const auto& d = seq_.description;
  core::MetaFeedOptions mopt =
      sequence::meta_feed_options(d.nav ? &*d.nav : nullptr, d.attitude ? &*d.attitude : nullptr);
  // Live: the newest sample is held this long past its time (the next one is not in yet).
  if (live_) mopt.edge_tolerance_ns = static_cast<std::int64_t>(cfg_.meta.max_age_s * 1e9);
  meta_ = std::make_unique<pipeline::SharedMetaFeed>(mopt);
  if (!live_) return core::ok_status();
  if (cfg_.meta.nmea_port < 0 && cfg_.meta.attitude_port < 0) {
    spdlog::warn(
        "no live meta input configured (meta.nmea_udp_port / attitude_udp_port): the "
        "flare direction is image-only and there is no sky mask");
    return core::ok_status();
  }
  capture::UdpMetaInputConfig ucfg;
  ucfg.bind_address = cfg_.meta.bind_address;
  ucfg.nmea_port = cfg_.meta.nmea_port;
  ucfg.attitude_port = cfg_.meta.attitude_port;
  ucfg.max_time_offset_ns = static_cast<std::int64_t>(cfg_.meta.max_time_offset_s * 1e9);
  capture::UdpMetaInput::Sink sink;
  sink.nav = [this](const core::NavSample& s) { meta_->push_nav(s); };
  sink.attitude = [this](const core::AttitudeSample& s) { meta_->push_attitude(s); };
  sink.error = [this](const std::string& e) {
    rate_log_.warn("meta", "meta datagram rejected: " + e);
  };
  meta_input_ = std::make_unique<capture::UdpMetaInput>(ucfg, sink, clock_);
  if (auto s = meta_input_->start(); !s) return s.error();
  spdlog::info("live meta: NMEA on udp {}:{}, attitude on udp {}:{}", ucfg.bind_address,
               meta_input_->nmea_port(), ucfg.bind_address, meta_input_->attitude_port());
  return core::ok_status();
}

core::Status Daemon::open_outputs() {
  if (auto s = outputs_.open(cfg_.outputs); !s) return s;
  if (cfg_.outputs.preview_dir) {
    preview_ =
        std::make_unique<PreviewWriter>(*cfg_.outputs.preview_dir, cfg_.outputs.preview_every_n,
                                        seq_.description.cameras.front().id);
    if (auto s = preview_->start(); !s) return s;
  }
  if (cfg_.status.enabled) {
    std::vector<std::string> ids;
    for (const auto& c : seq_.description.cameras) ids.push_back(c.id);
    live_view_ = std::make_unique<LiveView>(
        LiveViewConfig{cfg_.status.preview_fps, cfg_.status.preview_width,
                       cfg_.status.preview_jpeg_quality},
        std::move(ids));
    live_view_->start();
  }
  return core::ok_status();
}

runtime::PipelineStages<pipeline::FrameSet> Daemon::stages() {
  using Frame = runtime::PipelineFrame<pipeline::FrameSet>;
  runtime::PipelineStages<pipeline::FrameSet> st;
  st.decode = [this](Frame& f, std::string& err) {
    auto s = chain_->decode(f.data);
    if (!s) err = s.error().message;
    return static_cast<bool>(s);
  };
  st.flare = [this](Frame& f) {
    if (auto s = chain_->prepare(f.data, meta_->at(f.data.utc_ns)); !s) {
      rate_log_.warn("prepare",
                     "frame " + std::to_string(f.data.frame_index) + ": " + s.error().message);
    }
    last_meta_valid_ = f.data.meta.valid();
    for (const auto& cf : f.data.cameras) {
      if (cf.flare) last_flare_method_ = static_cast<int>(cf.flare->method);
    }
  };
  st.detect_morph = [this](Frame& f) {
    if (auto s = chain_->detect_morph(f.data); !s) rate_log_.warn("morph", s.error().message);
  };
  st.detect_diff = [this](Frame& f) {
    if (auto s = chain_->detect_diff(f.data); !s) rate_log_.warn("diff", s.error().message);
  };
  // Both detectors' detections of each camera into objects (tracking/fusion.h); the cross-camera
  // merge and the NED rays need the image-aided attitude, the tracker's state: in track().
  st.fuse = [this](Frame& f) {
    if (auto s = chain_->fuse(f.data); !s) rate_log_.warn("fuse", s.error().message);
  };
  st.track = [this](Frame& f) {
    auto r = chain_->track(f.data);
    if (!r) {
      rate_log_.warn("track", r.error().message);
      return;
    }
    on_tracks(f.data, *r);
  };
  st.sink = [this](const Frame& f) {
    const runtime::FrameTicket& t = f.ticket;
    if (t.fate == runtime::FrameFate::kFailed) {
      rate_log_.warn("failed", "frame " + std::to_string(t.source_index) + " failed: " + t.failure);
    } else if (t.fate == runtime::FrameFate::kLate) {
      spdlog::debug("frame {} late at {}", t.source_index, runtime::stage_name(t.late_at));
      rate_log_.warn("late", "frame " + std::to_string(t.source_index) + " dropped: late at " +
                                 runtime::stage_name(t.late_at));
    }
  };
  st.dropped_at_input = [this](const runtime::FrameTicket& t) {
    rate_log_.warn("input",
                   "frame " + std::to_string(t.source_index) + " dropped at the input queue");
  };
  return st;
}

void Daemon::on_tracks(const pipeline::FrameSet& set, const tracking::TrackerOutput& out) {
  const std::uint64_t write_errors = outputs_.write_errors(), udp_errors = outputs_.udp_errors();
  outputs_.write(out);
  if (outputs_.write_errors() > write_errors) {
    rate_log_.error("tracks-file",
                    "tracks output failed: " + outputs_.file_error() + "; " +
                        "track lines lost so far: " + std::to_string(outputs_.lines_lost()));
  }
  if (outputs_.udp_errors() > udp_errors) {
    rate_log_.warn("tracks-udp", outputs_.udp_error() + "; " +
                                     std::to_string(outputs_.udp_errors()) +
                                     " track datagrams not sent");
  }
  if (preview_) preview_->offer(set, out);
  if (live_view_) live_view_->offer(set, out);
  std::int64_t active = 0, valid = 0;
  for (const auto& tr : out.tracks) {
    if (tr.status != tracking::TrackStatus::kDeleted) ++active;
    if (!tr.valid) continue;
    ++valid;
    if (announced_.insert(tr.id).second) {
      spdlog::info(
          "track {} valid at frame {} ({}): azimuth {:.2f} deg, elevation {:.2f} deg, camera {}",
          tr.id, tr.frame_index, core::format_utc(tr.utc_ns), core::rad2deg(tr.azimuth_rad),
          core::rad2deg(tr.elevation_rad), tr.camera_id);
    }
  }
  active_tracks_ = active;
  valid_tracks_ = valid;
  note_attitude_source(set.frame_index, out.stats.attitude_source);
  if (out.stats.attitude_valid) {
    last_attitude_sigma_deg_ = out.stats.attitude_sigma_deg;
    last_attitude_aided_ = out.stats.attitude_aided ? 1 : 0;
  }
}

void Daemon::build_pipeline() {
  pipeline_config_ = cfg_.pipeline;
  if (!live_ && cfg_.source->speed == 0) {
    pipeline_config_.deadline_ns = 60'000'000'000;  // as fast as possible: no deadline to speak of
  }
  pipeline_ = std::make_unique<runtime::FramePipeline<pipeline::FrameSet>>(pipeline_config_,
                                                                           stages(), clock_);
}

void Daemon::note_attitude_source(std::int64_t frame, tracking::AttitudeSource source) {
  // IMU and IMU aided by the images are one kind here: north-east-down bearings.
  const bool true_attitude =
      source != tracking::AttitudeSource::kImage && source != tracking::AttitudeSource::kNone;
  const int now =
      true_attitude ? static_cast<int>(tracking::AttitudeSource::kImu) : static_cast<int>(source);
  const int before = last_attitude_source_.exchange(now);
  if (before == now || (before < 0 && true_attitude)) return;
  const std::string at = "frame " + std::to_string(frame) + ": ";
  switch (source) {
    case tracking::AttitudeSource::kImage:
      rate_log_.warn("attitude-source",
                     at + "no attitude (IMU/AHRS): tracking in the image-stabilised frame from the "
                          "images' own rotation; azimuth and elevation are relative to the camera "
                          "at the first such frame, not to north and the horizon");
      break;
    case tracking::AttitudeSource::kNone:
      rate_log_.warn("attitude-source",
                     at + "no attitude and no image rotation: detections cannot be tracked");
      break;
    default:
      rate_log_.warn("attitude-source", at + "attitude back (" +
                                            tracking::attitude_source_name(source) +
                                            "): bearings in north-east-down again");
      break;
  }
}

ServiceStatus Daemon::service_status() const {
  ServiceStatus s;
  s.state = signals_.stop_requested() ? "stopping" : "running";
  s.active_tracks = active_tracks_.load();
  s.valid_tracks = valid_tracks_.load();
  s.camera_connected = camera_ ? camera_->stats().connected : true;
  s.meta_fresh = last_meta_valid_.load();
  s.dtm_available = chain_->dtm() != nullptr;
  // Tiles that failed to read answer as "no terrain": the horizon there is the ellipsoid's.
  if (const auto& dtm = chain_->dtm()) {
    if (const std::uint64_t errors = dtm->cache_stats().read_errors; errors > 0) {
      s.dtm_available = false;
      s.faults.push_back("DTM read errors (" + std::to_string(errors) +
                         " tiles; ellipsoid horizon there): " + dtm->last_error());
    }
  }
  if (const int m = last_flare_method_.load(); m >= 0) {
    s.flare_method = std::string(flare::method_name(static_cast<flare::FlareMethod>(m)));
  }
  if (const int aided = last_attitude_aided_.load(); aided >= 0) {
    s.attitude_aided = aided == 1;
    s.attitude_sigma_deg = last_attitude_sigma_deg_.load();
  }
  if (camera_) {
    const capture::SourceStats cs = camera_->stats();
    s.camera = CameraCounters{cs.frames, cs.lost, cs.errors, cs.reconnects,
                              live_counters_.size_mismatch.load()};
    if (!cs.connected) s.faults.push_back("camera disconnected; reconnecting");
  }
  if (meta_input_) {
    const auto& mc = meta_input_->counters();
    s.meta =
        MetaCounters{mc.datagrams.load(),    mc.nav_samples.load(),     mc.attitude_samples.load(),
                     mc.parse_errors.load(), mc.rejected_future.load(), mc.rejected_stale.load()};
  } else if (live_) {
    s.faults.push_back("no live meta input configured");
  }
  if (s.active_tracks >= 0 && !s.meta_fresh && pipeline_->report().completed > 0) {
    s.faults.push_back("meta missing or stale: image-only flare direction, no sky mask");
  }
  if (!chain_->dtm()) {
    // Either way it says what the horizon is instead: unreadable DTM, or flat ground.
    s.faults.push_back(chain_->terrain_description());
  }
  if (const int a = last_attitude_source_.load(); a >= 0) {
    const auto src = static_cast<tracking::AttitudeSource>(a);
    if (src == tracking::AttitudeSource::kImage) {
      s.faults.push_back(
          "no attitude: tracking in the image-stabilised frame, not north-east-down");
    } else if (src == tracking::AttitudeSource::kNone) {
      s.faults.push_back("no attitude: detections cannot be tracked");
    }
  }
  if (!status_error_.empty()) s.faults.push_back(status_error_);
  if (outputs_.write_errors() > 0) {
    s.faults.push_back("tracks output failed: " + outputs_.file_error() + " (" +
                       std::to_string(outputs_.lines_lost()) + " lines lost)");
  }
  s.outputs = OutputCounters{outputs_.lines(), outputs_.lines_lost(), outputs_.write_errors(),
                             outputs_.udp_sent(), outputs_.udp_errors()};
  if (!s.faults.empty() && s.state == "running") s.state = "degraded";
  return s;
}

void Daemon::add_run_identity(nlohmann::json& j) const {
  j["sequence"] = seq_.description.name;
  j["source"] = opt_.source_text.empty() ? cfg_.source->location : opt_.source_text;
  if (!live_) j["speed"] = cfg_.source->speed;
}

std::string Daemon::status_text() const {
  nlohmann::json j = status_json(pipeline_->report(), service_status());
  add_run_identity(j);
  j["live_source"] = live_;
  if (live_view_) j["view"] = live_view_->status_json();
  return j.dump(2);
}

void Daemon::start_status() {
  if (cfg_.status.enabled) {
    server_ = std::make_unique<StatusServer>(
        StatusServerConfig{cfg_.status.bind_address, cfg_.status.port},
        [this] { return prometheus_text(pipeline_->report(), service_status()); },
        [this] { return status_text(); },
        [this](const std::string& camera) { return live_view_->preview(camera); });
    if (auto p = server_->start(); !p) {
      spdlog::warn("{}; continuing without the status endpoint", p.error().message);
      status_error_ = p.error().message;
      server_.reset();
    } else {
      const std::string host = cfg_.status.bind_address.find(':') != std::string::npos
                                   ? "[" + cfg_.status.bind_address + "]"
                                   : cfg_.status.bind_address;
      spdlog::info("live view on http://{}:{}/ (status: /status, metrics: /metrics)", host, *p);
    }
  }
  notifier_.ready(live_ ? "capturing from " + camera_->describe()
                        : "replaying " + seq_.description.name);
}

void Daemon::service_tick() {
  // SIGHUP: the tunables (config/aotrack.yaml marks them) take effect without a restart.
  if (signals_.take_reload()) {
    notifier_.reloading();
    auto re = config::load_daemon_config(opt_.config_file);
    if (re) {
      spdlog::set_level(level_of(re->log_level));
      chain_->set_lens_flare_filter(opt_.no_flare_filter ? false : re->lens_flare_filter);
      chain_->set_differencing(re->differencing);
      if (preview_) preview_->set_every_n(re->outputs.preview_every_n);
      spdlog::info(
          "SIGHUP: reloaded {}: log_level {}, lens_flare_filter {}, differencing {}, "
          "preview_every_n {}; other changes need a restart",
          opt_.config_file.string(), re->log_level, re->lens_flare_filter && !opt_.no_flare_filter,
          re->differencing, re->outputs.preview_every_n);
      config::DaemonConfig untuned = *re;  // the file's other keys, against those at start
      untuned.log_level = opt_.file_config.log_level;
      untuned.lens_flare_filter = opt_.file_config.lens_flare_filter;
      untuned.differencing = opt_.file_config.differencing;
      untuned.outputs.preview_every_n = opt_.file_config.outputs.preview_every_n;
      if (config::daemon_config_yaml(untuned) != config::daemon_config_yaml(opt_.file_config)) {
        spdlog::warn(
            "SIGHUP: {} also changes keys that need a restart (cameras, source, "
            "camera_source, pipeline, meta, dtm, outputs other than preview_every_n, "
            "status, flare, detectors, fusion, tracking); not applied",
            opt_.config_file.string());
      }
    } else {
      spdlog::error("SIGHUP: {} not reloaded: {}", opt_.config_file.string(), re.error().message);
    }
    notifier_.ready();
  }
  if (notifier_.watchdog_interval() &&
      std::chrono::steady_clock::now() - last_watchdog_ > *notifier_.watchdog_interval()) {
    notifier_.watchdog();
    last_watchdog_ = std::chrono::steady_clock::now();
  }
}

const FeedResult& Daemon::serve() {
  FeedContext ctx{*pipeline_,
                  *chain_,
                  *meta_,
                  clock_,
                  rate_log_,
                  [this] { return signals_.stop_requested(); },
                  [this] { service_tick(); },
                  opt_.max_frames,
                  &signals_.stop_signal()};
  if (live_) {
    const core::CameraSpec& model = seq_.description.cameras.front();
    LiveFeedOptions lopt;
    lopt.width = model.intrinsics.width;
    lopt.height = model.intrinsics.height;
    fed_ = feed_live(ctx, *camera_, lopt, live_counters_);
  } else {
    ReplayFeedOptions ropts;
    ropts.speed = cfg_.source->speed;
    ropts.input_queue_capacity = pipeline_config_.input_queue_capacity;
    ropts.lead_camera = seq_.description.cameras[0].id;
    fed_ = feed_replay(ctx, seq_, std::move(schedule_), ropts);
  }
  notifier_.stopping();
  pipeline_->drain();
  if (meta_input_) meta_input_->stop();
  if (preview_) preview_->stop();
  if (live_view_) live_view_->stop();
  if (server_) server_->stop();
  return fed_;
}

nlohmann::json Daemon::summary() const {
  nlohmann::json summary = status_json(pipeline_->report(), service_status());
  add_run_identity(summary);
  summary["stopped_early"] = fed_.stopped_early;
  summary["track_lines"] = outputs_.lines();
  if (!outputs_.file_error().empty()) summary["tracks_file_error"] = outputs_.file_error();
  if (!outputs_.udp_error().empty()) summary["tracks_udp_error"] = outputs_.udp_error();
  summary["terrain"] = chain_->terrain_description();
  if (preview_) {
    summary["preview"] = {{"dir", cfg_.outputs.preview_dir->string()},
                          {"written", preview_->written()},
                          {"skipped_busy", preview_->skipped_busy()},
                          {"errors", preview_->errors()}};
  }
  if (horizon_) {
    summary["horizon"] = {{"recomputations", horizon_->recomputations()},
                          {"stale_served", horizon_->stale_served()},
                          {"failures", horizon_->failures()}};
  }
  if (live_) summary["clock_replaced"] = live_counters_.clock_replaced.load();
  if (!fed_.failure.empty()) summary["failure"] = fed_.failure;
  if (const auto p = problems(); !p.empty()) summary["problems"] = p;
  return summary;
}

std::vector<std::string> Daemon::problems() const {
  std::vector<std::string> p;
  if (!fed_.failure.empty()) p.push_back(fed_.failure);
  if (outputs_.lines_lost() > 0) {
    p.push_back(std::to_string(outputs_.lines_lost()) +
                " track lines lost: " + outputs_.file_error());
  }
  // A replay whose frames mostly cannot be used has not replayed the recording.
  const runtime::PipelineReport r = pipeline_->report();
  if (!live_ && r.finished > 0 && 2 * r.failed > r.finished) {
    p.push_back(std::to_string(r.failed) + " of " + std::to_string(r.finished) +
                " frames failed (unreadable or rejected)");
  }
  return p;
}

}  // namespace aotrack::app
