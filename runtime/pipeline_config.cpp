#include "runtime/pipeline_config.h"

#include <sstream>

namespace aotrack::runtime {

std::string PipelineConfig::validate() const {
  std::ostringstream e;
  if (threads < 1 || threads > 256) e << "threads " << threads << " outside 1..256; ";
  if (max_in_flight < 1 || max_in_flight > 64) {
    e << "max_in_flight " << max_in_flight << " outside 1..64; ";
  }
  if (input_queue_capacity < 1 || input_queue_capacity > 1024) {
    e << "input_queue_capacity " << input_queue_capacity << " outside 1..1024; ";
  }
  if (deadline_ns < 1'000'000 || deadline_ns > 60'000'000'000) {
    e << "deadline_ns " << deadline_ns << " outside 1 ms..60 s; ";
  }
  if (degrade_slack_ns < 0 || degrade_slack_ns > deadline_ns) {
    e << "degrade_slack_ns " << degrade_slack_ns << " outside 0..deadline_ns; ";
  }
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::kDecode:
      return "decode";
    case Stage::kFlare:
      return "flare";
    case Stage::kMorph:
      return "detect_morph";
    case Stage::kDiff:
      return "detect_diff";
    case Stage::kFusion:
      return "fusion";
    case Stage::kTrack:
      return "track";
    case Stage::kCount:
      break;
  }
  return "none";
}

const char* fate_name(FrameFate f) {
  switch (f) {
    case FrameFate::kCompleted:
      return "completed";
    case FrameFate::kLate:
      return "late";
    case FrameFate::kFailed:
      return "failed";
  }
  return "unknown";
}

PipelineReport make_report(const PipelineCounters& c, std::int64_t input_depth,
                           std::int64_t in_flight) {
  PipelineReport r;
  for (int i = 0; i < kStageCount; ++i) {
    const StageCounters& s = c.stages[static_cast<std::size_t>(i)];
    StageReport& o = r.stages[static_cast<std::size_t>(i)];
    o.name = stage_name(static_cast<Stage>(i));
    o.latency = s.latency.summary();
    o.ran = s.ran.load();
    o.late = s.late.load();
    o.errors = s.errors.load();
    o.waiting = s.waiting.load();
    o.waiting_max = s.waiting_max.load();
  }
  r.end_to_end = c.end_to_end.summary();
  r.submitted = c.submitted.load();
  r.accepted = c.accepted.load();
  r.dropped_input = c.dropped_input.load();
  r.dropped_late = c.dropped_late.load();
  r.failed = c.failed.load();
  r.completed = c.completed.load();
  r.degraded = c.degraded.load();
  r.refused_admission = c.refused_admission.load();
  r.finished = c.finished.load();
  r.input_depth = input_depth;
  r.input_depth_max = c.input_depth_max.load();
  r.in_flight = in_flight;
  return r;
}

}  // namespace aotrack::runtime
