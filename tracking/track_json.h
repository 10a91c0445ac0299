#pragma once
// Tracks as JSON lines: one object per track per frame, in frame order (docs/tracks-format.md).
// Writing never fails by itself (the caller owns the stream); reading reports the file and line
// of the first malformed record. Thread-safe (no shared state).

#include <filesystem>
#include <istream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result.h"
#include "tracking/track_report.h"

namespace aotrack::tracking {

// The format version written in every record ("v").
constexpr int kTracksFormatVersion = 1;

nlohmann::json track_to_json(const TrackReport& r);
// One line (no trailing newline).
std::string track_to_json_line(const TrackReport& r);

// Parses one record; `where` ("file:line") prefixes the error.
core::Result<TrackReport> track_from_json(const nlohmann::json& j, const std::string& where);

// Reads a whole file; blank lines are skipped.
core::Result<std::vector<TrackReport>> read_tracks_jsonl(const std::filesystem::path& file);
core::Result<std::vector<TrackReport>> parse_tracks_jsonl(std::istream& in,
                                                          const std::string& name);

}  // namespace aotrack::tracking
