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
#include "sequence/truth_rows.h"

namespace aotrack::sequence {

template <typename Row>
struct CsvTable {
  std::vector<Row> rows;
  core::Diagnostics warnings;
};

// Empty when a sample lies within the ranges the nav.csv / attitude.csv readers accept; else
// which value is out of range. Importers check with these so that they never write a file their
// own reader rejects.
std::string nav_sample_problem(const core::NavSample& s);
std::string attitude_sample_problem(const core::AttitudeSample& s);

// From files. Errors and warnings name the file as given.
core::Result<CsvTable<core::FrameTimestamp>> read_timestamps_csv(const std::filesystem::path& file);
core::Result<CsvTable<core::NavSample>> read_nav_csv(const std::filesystem::path& file);
core::Result<CsvTable<core::AttitudeSample>> read_attitude_csv(const std::filesystem::path& file);
core::Result<CsvTable<OwnshipTruthRow>> read_ownship_truth_csv(const std::filesystem::path& file);
core::Result<CsvTable<IntruderTruthRow>> read_intruders_truth_csv(
    const std::filesystem::path& file);
core::Result<CsvTable<FlareTruthRow>> read_flare_truth_csv(const std::filesystem::path& file);
core::Result<CsvTable<FlareGhostTruthRow>> read_flare_ghosts_truth_csv(
    const std::filesystem::path& file);
core::Result<CsvTable<VisibilityTruthRow>> read_visibility_truth_csv(
    const std::filesystem::path& file);

// The same from text in memory (`name` stands for the file in messages): for tests and fuzzing.
core::Result<CsvTable<core::FrameTimestamp>> parse_timestamps_csv(std::string text,
                                                                  std::string name);
core::Result<CsvTable<core::NavSample>> parse_nav_csv(std::string text, std::string name);
core::Result<CsvTable<core::AttitudeSample>> parse_attitude_csv(std::string text, std::string name);
core::Result<CsvTable<OwnshipTruthRow>> parse_ownship_truth_csv(std::string text, std::string name);
core::Result<CsvTable<IntruderTruthRow>> parse_intruders_truth_csv(std::string text,
                                                                   std::string name);
core::Result<CsvTable<FlareTruthRow>> parse_flare_truth_csv(std::string text, std::string name);
core::Result<CsvTable<FlareGhostTruthRow>> parse_flare_ghosts_truth_csv(std::string text,
                                                                        std::string name);
core::Result<CsvTable<VisibilityTruthRow>> parse_visibility_truth_csv(std::string text,
                                                                      std::string name);

// Whole-file writers (header + rows). Optional columns are written when any row has them.
core::Status write_timestamps_csv(const std::filesystem::path& file,
                                  const std::vector<core::FrameTimestamp>& rows);
core::Status write_nav_csv(const std::filesystem::path& file,
                           const std::vector<core::NavSample>& rows);
core::Status write_attitude_csv(const std::filesystem::path& file,
                                const std::vector<core::AttitudeSample>& rows);
core::Status write_ownship_truth_csv(const std::filesystem::path& file,
                                     const std::vector<OwnshipTruthRow>& rows);
core::Status write_intruders_truth_csv(const std::filesystem::path& file,
                                       const std::vector<IntruderTruthRow>& rows);
core::Status write_flare_truth_csv(const std::filesystem::path& file,
                                   const std::vector<FlareTruthRow>& rows);
core::Status write_flare_ghosts_truth_csv(const std::filesystem::path& file,
                                          const std::vector<FlareGhostTruthRow>& rows);
core::Status write_visibility_truth_csv(const std::filesystem::path& file,
                                        const std::vector<VisibilityTruthRow>& rows);

}  // namespace aotrack::sequence
