#include "app/metrics_text.h"

#include <cstdio>
#include <sstream>

namespace aotrack::app {
namespace {

std::string seconds(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(ns) * 1e-9);
  return buf;
}

void header(std::ostringstream& o, const char* name, const char* type, const char* help) {
  o << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n';
}

}  // namespace

std::string prometheus_text(const runtime::PipelineReport& r, const ServiceStatus& s) {
  std::ostringstream o;
  header(o, "aotrack_frames_total", "counter", "Frames by outcome.");
  o << "aotrack_frames_total{outcome=\"submitted\"} " << r.submitted << '\n'
    << "aotrack_frames_total{outcome=\"completed\"} " << r.completed << '\n'
    << "aotrack_frames_total{outcome=\"dropped_input\"} " << r.dropped_input << '\n'
    << "aotrack_frames_total{outcome=\"dropped_late\"} " << r.dropped_late << '\n'
    << "aotrack_frames_total{outcome=\"failed\"} " << r.failed << '\n'
    << "aotrack_frames_total{outcome=\"degraded\"} " << r.degraded << '\n';
  header(o, "aotrack_frames_refused_admission_total", "counter",
         "Of the late frames: refused when leaving the input queue (less time left than the "
         "recent service time).");
  o << "aotrack_frames_refused_admission_total " << r.refused_admission << '\n';
  header(o, "aotrack_stage_latency_seconds", "summary", "Time spent inside each stage.");
  for (const runtime::StageReport& st : r.stages) {
    const auto& l = st.latency;
    for (auto [q, v] : {std::pair{"0.5", l.p50_ns}, {"0.9", l.p90_ns}, {"0.99", l.p99_ns}}) {
      o << "aotrack_stage_latency_seconds{stage=\"" << st.name << "\",quantile=\"" << q << "\"} "
        << seconds(v) << '\n';
    }
    o << "aotrack_stage_latency_seconds_sum{stage=\"" << st.name << "\"} "
      << seconds(static_cast<std::int64_t>(l.mean_ns * static_cast<double>(l.count))) << '\n'
      << "aotrack_stage_latency_seconds_count{stage=\"" << st.name << "\"} " << l.count << '\n';
  }
  header(o, "aotrack_stage_latency_max_seconds", "gauge", "Largest time inside each stage.");
  for (const runtime::StageReport& st : r.stages) {
    o << "aotrack_stage_latency_max_seconds{stage=\"" << st.name << "\"} "
      << seconds(st.latency.max_ns) << '\n';
  }
  header(o, "aotrack_stage_deadline_misses_total", "counter",
         "Frames a stage found past their deadline.");
  for (const runtime::StageReport& st : r.stages) {
    o << "aotrack_stage_deadline_misses_total{stage=\"" << st.name << "\"} " << st.late << '\n';
  }
  header(o, "aotrack_stage_errors_total", "counter",
         "Frames a stage failed on with an exception (counted as failed frames).");
  for (const runtime::StageReport& st : r.stages) {
    o << "aotrack_stage_errors_total{stage=\"" << st.name << "\"} " << st.errors << '\n';
  }
  header(o, "aotrack_stage_queue_depth", "gauge", "Frames waiting for each stage.");
  for (const runtime::StageReport& st : r.stages) {
    o << "aotrack_stage_queue_depth{stage=\"" << st.name << "\"} " << st.waiting << '\n';
  }
  header(o, "aotrack_stage_queue_depth_max", "gauge", "Most frames ever waiting for a stage.");
  for (const runtime::StageReport& st : r.stages) {
    o << "aotrack_stage_queue_depth_max{stage=\"" << st.name << "\"} " << st.waiting_max << '\n';
  }
  header(o, "aotrack_input_queue_depth", "gauge", "Frames waiting to enter the pipeline.");
  o << "aotrack_input_queue_depth " << r.input_depth << '\n';
  header(o, "aotrack_frames_in_flight", "gauge", "Frames inside the stages.");
  o << "aotrack_frames_in_flight " << r.in_flight << '\n';
  header(o, "aotrack_end_to_end_latency_seconds", "summary", "Capture to tracks out.");
  const auto& e = r.end_to_end;
  for (auto [q, v] : {std::pair{"0.5", e.p50_ns}, {"0.9", e.p90_ns}, {"0.99", e.p99_ns}}) {
    o << "aotrack_end_to_end_latency_seconds{quantile=\"" << q << "\"} " << seconds(v) << '\n';
  }
  o << "aotrack_end_to_end_latency_seconds_count " << e.count << '\n';
  header(o, "aotrack_active_tracks", "gauge", "Tracks alive (any status).");
  o << "aotrack_active_tracks " << s.active_tracks << '\n';
  header(o, "aotrack_valid_tracks", "gauge", "Confirmed tracks that no filter rejected.");
  o << "aotrack_valid_tracks " << s.valid_tracks << '\n';
  if (s.attitude_aided) {
    header(o, "aotrack_attitude_aided", "gauge",
           "1 when the last frame's attitude was aided by the images' rotation.");
    o << "aotrack_attitude_aided " << (*s.attitude_aided ? 1 : 0) << '\n';
    header(o, "aotrack_attitude_sigma_degrees", "gauge",
           "The last frame's attitude uncertainty, largest axis (1 sigma).");
    o << "aotrack_attitude_sigma_degrees " << s.attitude_sigma_deg << '\n';
  }
  if (s.camera) {
    header(o, "aotrack_camera_frames_total", "counter", "Live camera frames by outcome.");
    o << "aotrack_camera_frames_total{outcome=\"delivered\"} " << s.camera->frames << '\n'
      << "aotrack_camera_frames_total{outcome=\"lost\"} " << s.camera->lost << '\n'
      << "aotrack_camera_frames_total{outcome=\"error\"} " << s.camera->errors << '\n'
      << "aotrack_camera_frames_total{outcome=\"size_mismatch\"} " << s.camera->size_mismatch
      << '\n';
    header(o, "aotrack_camera_reconnects_total", "counter", "Camera re-opens after a loss.");
    o << "aotrack_camera_reconnects_total " << s.camera->reconnects << '\n';
  }
  if (s.meta) {
    header(o, "aotrack_meta_datagrams_total", "counter", "Live meta datagrams by outcome.");
    o << "aotrack_meta_datagrams_total{outcome=\"received\"} " << s.meta->datagrams << '\n'
      << "aotrack_meta_datagrams_total{outcome=\"rejected\"} " << s.meta->parse_errors << '\n';
    header(o, "aotrack_meta_rejected_time_total", "counter",
           "Of the rejected meta: samples stamped too far from their arrival.");
    o << "aotrack_meta_rejected_time_total{reason=\"future\"} " << s.meta->rejected_future << '\n'
      << "aotrack_meta_rejected_time_total{reason=\"stale\"} " << s.meta->rejected_stale << '\n';
    header(o, "aotrack_meta_samples_total", "counter", "Live meta samples by kind.");
    o << "aotrack_meta_samples_total{kind=\"nav\"} " << s.meta->nav_samples << '\n'
      << "aotrack_meta_samples_total{kind=\"attitude\"} " << s.meta->attitude_samples << '\n';
  }
  if (s.outputs) {
    header(o, "aotrack_track_lines_total", "counter", "Track lines (JSON) by outcome.");
    o << "aotrack_track_lines_total{outcome=\"written\"} " << s.outputs->lines << '\n'
      << "aotrack_track_lines_total{outcome=\"lost\"} " << s.outputs->lines_lost << '\n';
    header(o, "aotrack_track_write_errors_total", "counter", "Failed writes of the tracks file.");
    o << "aotrack_track_write_errors_total " << s.outputs->write_errors << '\n';
    header(o, "aotrack_track_datagrams_total", "counter", "Track datagrams by outcome.");
    o << "aotrack_track_datagrams_total{outcome=\"sent\"} " << s.outputs->udp_sent << '\n'
      << "aotrack_track_datagrams_total{outcome=\"error\"} " << s.outputs->udp_errors << '\n';
  }
  header(o, "aotrack_up", "gauge", "Subsystem health, 1 = ok.");
  o << "aotrack_up{subsystem=\"camera\"} " << (s.camera_connected ? 1 : 0) << '\n'
    << "aotrack_up{subsystem=\"meta\"} " << (s.meta_fresh ? 1 : 0) << '\n'
    << "aotrack_up{subsystem=\"dtm\"} " << (s.dtm_available ? 1 : 0) << '\n';
  return o.str();
}

nlohmann::json status_json(const runtime::PipelineReport& r, const ServiceStatus& s) {
  nlohmann::json j;
  j["state"] = s.state;
  j["faults"] = s.faults;
  j["camera_connected"] = s.camera_connected;
  j["meta_fresh"] = s.meta_fresh;
  j["dtm_available"] = s.dtm_available;
  j["flare_method"] = s.flare_method;
  j["tracks"] = {{"active", s.active_tracks}, {"valid", s.valid_tracks}};
  if (s.attitude_aided) {
    j["attitude"] = {{"aided", *s.attitude_aided}, {"sigma_deg", s.attitude_sigma_deg}};
  }
  if (s.camera) {
    j["camera"] = {{"frames", s.camera->frames},
                   {"lost", s.camera->lost},
                   {"errors", s.camera->errors},
                   {"reconnects", s.camera->reconnects},
                   {"size_mismatch", s.camera->size_mismatch}};
  }
  if (s.meta) {
    j["meta"] = {{"datagrams", s.meta->datagrams},
                 {"nav_samples", s.meta->nav_samples},
                 {"attitude_samples", s.meta->attitude_samples},
                 {"rejected", s.meta->parse_errors},
                 {"rejected_future", s.meta->rejected_future},
                 {"rejected_stale", s.meta->rejected_stale}};
  }
  if (s.outputs) {
    j["outputs"] = {{"track_lines", s.outputs->lines},
                    {"track_lines_lost", s.outputs->lines_lost},
                    {"write_errors", s.outputs->write_errors},
                    {"udp_sent", s.outputs->udp_sent},
                    {"udp_errors", s.outputs->udp_errors}};
  }
  j["frames"] = {{"submitted", r.submitted},
                 {"completed", r.completed},
                 {"dropped_input", r.dropped_input},
                 {"dropped_late", r.dropped_late},
                 {"failed", r.failed},
                 {"degraded", r.degraded},
                 {"refused_admission", r.refused_admission},
                 {"in_flight", r.in_flight},
                 {"input_queue_depth", r.input_depth}};
  auto lat = [](const runtime::LatencySummary& l) {
    return nlohmann::json{{"p50_ms", l.p50_ns * 1e-6},
                          {"p90_ms", l.p90_ns * 1e-6},
                          {"p99_ms", l.p99_ns * 1e-6},
                          {"max_ms", l.max_ns * 1e-6},
                          {"count", l.count}};
  };
  nlohmann::json stages = nlohmann::json::object();
  for (const runtime::StageReport& st : r.stages) {
    stages[st.name] = {{"latency", lat(st.latency)},
                       {"deadline_misses", st.late},
                       {"errors", st.errors},
                       {"queue_depth", st.waiting},
                       {"queue_depth_max", st.waiting_max}};
  }
  j["stages"] = stages;
  j["end_to_end"] = lat(r.end_to_end);
  return j;
}

}  // namespace aotrack::app
