#pragma once
// The daemon's metrics in the Prometheus text exposition format (version 0.0.4) and its status
// as JSON. No Prometheus C++ client is packaged in Debian 12, so the format is written here.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "runtime/pipeline_config.h"

namespace aotrack::app {

// Service-level facts beside the pipeline counters.
struct CameraCounters {
  std::uint64_t frames = 0, lost = 0, errors = 0, reconnects = 0, size_mismatch = 0;
};
struct MetaCounters {
  std::uint64_t datagrams = 0, nav_samples = 0, attitude_samples = 0, parse_errors = 0;
  std::uint64_t rejected_future = 0,
                rejected_stale = 0;  // of parse_errors: sample time implausible
};

struct OutputCounters {
  std::uint64_t lines = 0, lines_lost = 0, write_errors = 0, udp_sent = 0, udp_errors = 0;
};

struct ServiceStatus {
  std::string state = "starting";  // starting | running | degraded | stopping
  std::int64_t active_tracks = 0;
  std::int64_t valid_tracks = 0;
  bool camera_connected = false;
  bool meta_fresh = false;     // nav and attitude recent enough for the sun-based flare line
  bool dtm_available = false;  // sky mask and ground-clutter filter from a DTM
  std::string flare_method;    // last frame's flare method: sun | sun_in_frame | image
  // The last tracked frame's attitude (tracking/attitude_aiding.h): aided by the images'
  // rotation, and its largest axis sigma [deg]; nullopt before the first frame with attitude.
  std::optional<bool> attitude_aided;
  double attitude_sigma_deg = 0.0;
  std::vector<std::string> faults;        // current degradations, human-readable
  std::optional<CameraCounters> camera;   // live sources
  std::optional<MetaCounters> meta;       // live meta inputs
  std::optional<OutputCounters> outputs;  // the track outputs
};

std::string prometheus_text(const runtime::PipelineReport& r, const ServiceStatus& s);
nlohmann::json status_json(const runtime::PipelineReport& r, const ServiceStatus& s);

}  // namespace aotrack::app
