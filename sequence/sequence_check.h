#pragma once
// Validates and summarises a sequence directory for `aotrack info`: every file is read
// independently so that every problem is found (each named with its file and line), not only
// the first. Thread-safe (no shared state).

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "core/result.h"
#include "core/time.h"
#include "sequence/sequence.h"

namespace aotrack::sequence {

// Timing of one stream of timestamps (frames, nav or attitude samples).
struct StreamTiming {
  std::int64_t count = 0;
  core::UtcNs first = 0;
  core::UtcNs last = 0;
  double duration_s = 0.0;
  double median_rate_hz = 0.0;  // 1 / median interval; 0 with fewer than 2
  double max_interval_s = 0.0;
  std::int64_t gaps_over_limit = 0;  // intervals > the source's max_gap_s (meta streams)
};

struct CameraCheck {
  std::string id;
  core::CameraSpec spec;
  StreamTiming frames;
  std::int64_t missing_files = 0;
  std::int64_t bad_frames = 0;   // image files whose header is broken, cut short or wrong-sized
  std::int64_t frame_gaps = 0;   // frame intervals over CheckOptions::gap_frame_periods periods
  std::string first_frame_type;  // e.g. "8-bit mono 3296x2472", empty when not decoded
  // Meta at the frames' times (with the sequence's max gaps).
  std::int64_t frames_meta_valid = 0;
  std::int64_t frames_nav_invalid = 0;
  std::int64_t frames_attitude_invalid = 0;
  std::map<std::string, std::int64_t> meta_flag_counts;  // flag name -> frames
};

struct SequenceCheck {
  std::filesystem::path dir;
  std::optional<sequence::SequenceDescription> description;  // none when sequence.yaml failed
  std::vector<CameraCheck> cameras;
  std::optional<StreamTiming> nav;
  std::optional<StreamTiming> attitude;
  std::map<std::string, std::int64_t> truth_rows;  // present truth file -> data rows
  core::Diagnostics problems;  // errors and warnings, each with file and line where known

  std::int64_t error_count() const;
  std::int64_t warning_count() const;
};

struct CheckOptions {
  bool decode_all_frames = false;  // decode every frame (slow); default the first of each camera
  int max_listed_per_file = 20;    // problems listed per file before a summary line
  // A frame interval longer than this many median frame periods is a gap (warned: a replay
  // waits across it in real time).
  double gap_frame_periods = 5.0;
};

// Never fails: problems are in the result.
SequenceCheck check_sequence(const std::filesystem::path& dir, const CheckOptions& options = {});

// A human-readable report (what `aotrack info` prints).
std::string format_sequence_check(const SequenceCheck& c);

StreamTiming stream_timing(const std::vector<core::UtcNs>& times, double max_gap_s = 0.0);

}  // namespace aotrack::sequence
