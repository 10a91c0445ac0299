#pragma once
// Row-at-a-time writers of the sequence CSV files, shared by the whole-file writers
// (core/sequence_csv.h) and the streaming SequenceWriter. Optional column groups are chosen
// when the header is written and must be passed the same for every row.

#include "core/csv.h"
#include "core/meta_samples.h"
#include "core/truth_rows.h"

namespace aotrack::core {

void write_timestamps_header(CsvWriter& w, bool with_file);
void write_timestamps_row(CsvWriter& w, const FrameTimestamp& r, bool with_file);
void write_nav_header(CsvWriter& w, bool vel, bool fix);
void write_nav_row(CsvWriter& w, const NavSample& s, bool vel, bool fix);
void write_attitude_header(CsvWriter& w, bool rates);
void write_attitude_row(CsvWriter& w, const AttitudeSample& s, bool rates);
void write_ownship_header(CsvWriter& w, bool vel);
void write_ownship_row(CsvWriter& w, const OwnshipTruthRow& r, bool vel);
void write_intruders_header(CsvWriter& w, bool vel);
void write_intruders_row(CsvWriter& w, const IntruderTruthRow& r, bool vel);
void write_flare_header(CsvWriter& w);
void write_flare_row(CsvWriter& w, const FlareTruthRow& r);
void write_ghosts_header(CsvWriter& w, bool mag, bool inten);
void write_ghosts_row(CsvWriter& w, const FlareGhostTruthRow& r, bool mag, bool inten);
void write_visibility_header(CsvWriter& w, bool occ, bool span);
void write_visibility_row(CsvWriter& w, const VisibilityTruthRow& r, bool occ, bool span);

}  // namespace aotrack::core
