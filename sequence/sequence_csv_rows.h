#pragma once
// Row-at-a-time writers of the sequence CSV files, shared by the whole-file writers
// (sequence/sequence_csv.h) and the streaming SequenceWriter. Optional column groups are chosen
// when the header is written and must be passed the same for every row.

#include "core/csv.h"
#include "core/meta_samples.h"
#include "sequence/truth_rows.h"

namespace aotrack::sequence {

void write_timestamps_header(core::CsvWriter& w, bool with_file);
void write_timestamps_row(core::CsvWriter& w, const core::FrameTimestamp& r, bool with_file);
void write_nav_header(core::CsvWriter& w, bool vel, bool fix);
void write_nav_row(core::CsvWriter& w, const core::NavSample& s, bool vel, bool fix);
void write_attitude_header(core::CsvWriter& w, bool rates);
void write_attitude_row(core::CsvWriter& w, const core::AttitudeSample& s, bool rates);
void write_ownship_header(core::CsvWriter& w, bool vel);
void write_ownship_row(core::CsvWriter& w, const OwnshipTruthRow& r, bool vel);
void write_intruders_header(core::CsvWriter& w, bool vel);
void write_intruders_row(core::CsvWriter& w, const IntruderTruthRow& r, bool vel);
void write_flare_header(core::CsvWriter& w);
void write_flare_row(core::CsvWriter& w, const FlareTruthRow& r);
void write_ghosts_header(core::CsvWriter& w, bool mag, bool inten);
void write_ghosts_row(core::CsvWriter& w, const FlareGhostTruthRow& r, bool mag, bool inten);
void write_visibility_header(core::CsvWriter& w, bool occ, bool span);
void write_visibility_row(core::CsvWriter& w, const VisibilityTruthRow& r, bool occ, bool span);

}  // namespace aotrack::sequence
