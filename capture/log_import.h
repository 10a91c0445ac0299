#pragma once
// Importers of real flight logs into the sequence format's nav and attitude samples:
//   - Garmin G1000 CSV logs (import_g1000_csv);
//   - PX4 ULog files (import_ulog): vehicle_attitude and vehicle_gps_position.
// and the writer of the resulting meta-only sequence (nav.csv, attitude.csv, sequence.yaml).
// Rules of each conversion are in docs/sequence-format.md ("What the importers do").
// Thread-safe (no shared state).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "capture/ulog.h"
#include "core/diagnostic.h"
#include "core/meta_samples.h"
#include "core/result.h"
#include "core/status.h"
#include "sequence/sequence.h"

namespace aotrack::capture {

struct ImportedMeta {
  std::string source;                          // e.g. "Garmin G1000 CSV log (airframe ...)"
  std::vector<core::NavSample> nav;            // time order
  std::vector<core::AttitudeSample> attitude;  // time order
  core::AltitudeReference altitude_reference = core::AltitudeReference::kEllipsoid;
  double nav_max_gap_s = 2.0;  // 2.5 x the median sample interval (see suggest_max_gap_s)
  double attitude_max_gap_s = 1.0;
  core::Diagnostics warnings;

  // Importer statistics, for reports and tests.
  std::int64_t rows = 0;                   // G1000: data rows read; ULog: attitude + GPS records
  std::int64_t rows_without_position = 0;  // G1000: skipped for nav (no fix yet)
  std::int64_t rows_without_attitude = 0;  // G1000: skipped for attitude
  std::int64_t rows_rejected = 0;          // unparseable rows skipped (with a warning each)
  std::int64_t gps_records = 0;            // ULog vehicle_gps_position records
  std::int64_t gps_without_fix = 0;        // ULog GPS records with fix_type < 2 (skipped)
  int best_fix = 0;                        // best fix type seen (core::FixType numbering)
  double utc_offset_spread_s = 0.0;        // ULog: spread of (GPS UTC - boot time) estimates
};

// 2.5 x the median interval of the times (s), clamped to [0.02, 60]; 1.0 with < 2 samples.
double suggest_max_gap_s(const std::vector<core::UtcNs>& times);
// Sets meta.nav_max_gap_s and attitude_max_gap_s from the samples' intervals.
void set_suggested_max_gaps(ImportedMeta& meta);

// G1000: '#' comment rows, then the header row, then one row per second.
core::Result<ImportedMeta> import_g1000_csv(const std::filesystem::path& file);
core::Result<ImportedMeta> parse_g1000_csv(std::string text, std::string name);

// PX4 ULog. Boot time is mapped to UTC by vehicle_gps_position.time_utc_usec (median offset).
core::Result<ImportedMeta> import_ulog(const std::filesystem::path& file);
core::Result<ImportedMeta> import_ulog(const UlogFile& log);

// Writes out_dir/nav.csv, attitude.csv and sequence.yaml (no cameras). Fails when out_dir is
// not empty unless overwrite.
core::Status write_meta_sequence(const ImportedMeta& meta, const std::filesystem::path& out_dir,
                                 const std::string& name, bool overwrite);

}  // namespace aotrack::capture
