#pragma once
// Reading and writing the CSV files of a sequence (column layouts in docs/sequence-format.md):
// timestamps.csv, nav.csv, attitude.csv and truth/{ownship,intruders,flare,flare_ghosts,
// visibility}.csv.
//
// Readers: columns are found by header name, in any order; unknown extra columns are ignored with
// one warning. A missing required column, a non-numeric or non-finite value, or a value out of
// range is an error "file:line: column 'x': ..." and nothing is returned. Empty optional fields
// are absent. A last row that is cut short (fewer fields than the header, as logging systems
// leave them when power is cut) is skipped with a warning. Timestamps that go backwards or
// repeat are kept in file order with a warning each (the meta feed sorts and de-duplicates);
// timestamps.csv requires strictly increasing frame_index and utc_ns (an error otherwise).
// Every function is thread-safe (no shared state).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostic.h"
#include "core/meta_samples.h"
#include "core/result.h"
#include "core/status.h"
#include "core/truth_rows.h"

namespace aotrack::core {

template <typename Row>
struct CsvTable {
  std::vector<Row> rows;
  Diagnostics warnings;
};

// From files. Errors and warnings name the file as given.
Result<CsvTable<FrameTimestamp>> read_timestamps_csv(const std::filesystem::path& file);
Result<CsvTable<NavSample>> read_nav_csv(const std::filesystem::path& file);
Result<CsvTable<AttitudeSample>> read_attitude_csv(const std::filesystem::path& file);
Result<CsvTable<OwnshipTruthRow>> read_ownship_truth_csv(const std::filesystem::path& file);
Result<CsvTable<IntruderTruthRow>> read_intruders_truth_csv(const std::filesystem::path& file);
Result<CsvTable<FlareTruthRow>> read_flare_truth_csv(const std::filesystem::path& file);
Result<CsvTable<FlareGhostTruthRow>> read_flare_ghosts_truth_csv(const std::filesystem::path& file);
Result<CsvTable<VisibilityTruthRow>> read_visibility_truth_csv(const std::filesystem::path& file);

// The same from text in memory (`name` stands for the file in messages): for tests and fuzzing.
Result<CsvTable<FrameTimestamp>> parse_timestamps_csv(std::string text, std::string name);
Result<CsvTable<NavSample>> parse_nav_csv(std::string text, std::string name);
Result<CsvTable<AttitudeSample>> parse_attitude_csv(std::string text, std::string name);
Result<CsvTable<OwnshipTruthRow>> parse_ownship_truth_csv(std::string text, std::string name);
Result<CsvTable<IntruderTruthRow>> parse_intruders_truth_csv(std::string text, std::string name);
Result<CsvTable<FlareTruthRow>> parse_flare_truth_csv(std::string text, std::string name);
Result<CsvTable<FlareGhostTruthRow>> parse_flare_ghosts_truth_csv(std::string text,
                                                                  std::string name);
Result<CsvTable<VisibilityTruthRow>> parse_visibility_truth_csv(std::string text, std::string name);

// Whole-file writers (header + rows). Optional columns are written when any row has them.
Status write_timestamps_csv(const std::filesystem::path& file,
                            const std::vector<FrameTimestamp>& rows);
Status write_nav_csv(const std::filesystem::path& file, const std::vector<NavSample>& rows);
Status write_attitude_csv(const std::filesystem::path& file,
                          const std::vector<AttitudeSample>& rows);
Status write_ownship_truth_csv(const std::filesystem::path& file,
                               const std::vector<OwnshipTruthRow>& rows);
Status write_intruders_truth_csv(const std::filesystem::path& file,
                                 const std::vector<IntruderTruthRow>& rows);
Status write_flare_truth_csv(const std::filesystem::path& file,
                             const std::vector<FlareTruthRow>& rows);
Status write_flare_ghosts_truth_csv(const std::filesystem::path& file,
                                    const std::vector<FlareGhostTruthRow>& rows);
Status write_visibility_truth_csv(const std::filesystem::path& file,
                                  const std::vector<VisibilityTruthRow>& rows);

}  // namespace aotrack::core
