#pragma once
// The daemon behind `aotrack run`, in three calls: open() puts it together (the frames: a
// recorded flight or a live camera; the detection chain; live meta; outputs; the staged
// real-time pipeline; the HTTP status), serve() feeds it until the input ends or a stop is
// requested and drains it, summary() says what happened (operations only: scoring against a
// recording's truth is `aotrack eval tracks`).
//
// Threading: open(), serve() and summary() from one thread (serve() is the capture thread); the
// pipeline's stages, the status server and the meta inputs run on threads of their own.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "app/live_view.h"
#include "app/metrics_text.h"
#include "app/preview_writer.h"
#include "app/rate_limited_log.h"
#include "app/run_feed.h"
#include "app/signal_watcher.h"
#include "app/status_server.h"
#include "app/systemd_notifier.h"
#include "app/track_outputs.h"
#include "capture/udp_meta_input.h"
#include "config/daemon_config.h"
#include "core/clock.h"
#include "core/result.h"
#include "pipeline/frame_chain.h"
#include "pipeline/horizon_refresher.h"
#include "pipeline/shared_meta_feed.h"
#include "runtime/frame_pipeline.h"
#include "sequence/replay_schedule.h"
#include "sequence/sequence_loader.h"

namespace aotrack::app {

struct DaemonOptions {
  config::DaemonConfig config;        // the file's, with the command line's overrides applied
  config::DaemonConfig file_config;   // the file's as loaded (what a SIGHUP reload changes)
  std::filesystem::path config_file;  // reloaded on SIGHUP
  std::string source_text;            // --source as given ("": the file's)
  std::string camera;                 // replay only this camera ("": all)
  std::int64_t max_frames = 0;        // 0: no limit
  bool no_flare_filter = false;       // --no-flare-filter: wins over every reload
};

class Daemon {
 public:
  // Fails with the reason (a sequence, camera, DTM or output that cannot be opened).
  static core::Result<std::unique_ptr<Daemon>> open(const DaemonOptions& options,
                                                    SignalWatcher& signals);
  ~Daemon();

  // Feeds frames until the input ends, a stop is requested or the frame limit is reached,
  // then drains the pipeline and stops the services. Once.
  const FeedResult& serve();
  nlohmann::json summary() const;
  // What makes the run a failure (non-zero exit): the source failed, track lines were lost, most
  // frames of a replay failed. Empty when none.
  std::vector<std::string> problems() const;
  // Logs, per kind of warning, how many repeats the rate limit kept out of the log.
  void log_suppressed() const { rate_log_.log_suppressed(); }

 private:
  Daemon(const DaemonOptions& options, SignalWatcher& signals);
  core::Status open_frames();
  void warn_config_cameras_unused() const;
  core::Status open_chain();
  core::Status open_meta();
  core::Status open_outputs();
  void build_pipeline();
  void start_status();
  runtime::PipelineStages<pipeline::FrameSet> stages();
  void on_tracks(const pipeline::FrameSet& set, const tracking::TrackerOutput& out);
  void service_tick();  // SIGHUP reload, systemd watchdog
  // Says once per change when the tracker's attitude source changes (none, image-only, IMU).
  void note_attitude_source(std::int64_t frame, tracking::AttitudeSource source);
  ServiceStatus service_status() const;
  // The run's sequence, source and (replays) speed, for /status and the summary.
  void add_run_identity(nlohmann::json& j) const;
  // GET /status: the status, the run's identity and the live page's tracks and cameras.
  std::string status_text() const;

  DaemonOptions opt_;
  const config::DaemonConfig& cfg_;
  SignalWatcher& signals_;
  bool live_ = false;
  sequence::LoadedSequence seq_;
  std::unique_ptr<pipeline::FrameChain> chain_;
  std::unique_ptr<pipeline::HorizonRefresher> horizon_;
  std::vector<sequence::ReplayEvent> schedule_;
  std::unique_ptr<capture::FrameSource> camera_;
  std::unique_ptr<pipeline::SharedMetaFeed> meta_;
  RateLimitedLog rate_log_;
  core::SystemClock clock_;
  std::unique_ptr<capture::UdpMetaInput> meta_input_;
  TrackOutputs outputs_;
  std::unique_ptr<PreviewWriter> preview_;
  std::unique_ptr<LiveView> live_view_;  // the live page's previews and tracks (status enabled)
  std::string status_error_;  // why the status endpoint could not start (set before serving)
  runtime::PipelineConfig pipeline_config_;
  SystemdNotifier notifier_;
  LiveFeedCounters live_counters_;
  std::chrono::steady_clock::time_point last_watchdog_;
  FeedResult fed_;
  // Written by the track stage, read by the status server.
  std::set<std::int64_t> announced_;  // track ids logged as valid
  std::atomic<std::int64_t> active_tracks_{0}, valid_tracks_{0};
  std::atomic<bool> last_meta_valid_{false};
  std::atomic<int> last_flare_method_{-1};
  std::atomic<int> last_attitude_aided_{-1};  // -1: no frame with attitude yet
  std::atomic<double> last_attitude_sigma_deg_{0.0};
  std::atomic<int> last_attitude_source_{-1};  // tracking::AttitudeSource; -1: no frame yet
  // Last: the pipeline's stages and the status server use everything above, so they are
  // destroyed (drained, stopped) first; ~Daemon stops them explicitly in that order too.
  std::unique_ptr<runtime::FramePipeline<pipeline::FrameSet>> pipeline_;
  std::unique_ptr<StatusServer> server_;
};

}  // namespace aotrack::app
