// Shared by the importers: gap suggestion and the meta-only sequence writer.
#include "capture/log_import.h"

#include <algorithm>
#include <cstdint>
#include <optional>

#include "sequence/sequence_writer.h"
#include "sequence/sequence_yaml.h"

namespace aotrack::capture {

double suggest_max_gap_s(const std::vector<core::UtcNs>& times) {
  if (times.size() < 2) return 1.0;
  std::vector<double> d;
  d.reserve(times.size() - 1);
  for (std::size_t i = 1; i < times.size(); ++i) {
    // The difference of two int64 times can overflow int64 (found by fuzz_ulog: a GPS time
    // near -8e18 ns); in uint64 it is exact whenever times[i] > times[i - 1].
    if (times[i] > times[i - 1]) {
      const std::uint64_t dt =
          static_cast<std::uint64_t>(times[i]) - static_cast<std::uint64_t>(times[i - 1]);
      d.push_back(static_cast<double>(dt) * 1e-9);
    }
  }
  if (d.empty()) return 1.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double med = d[d.size() / 2];
  return std::clamp(2.5 * med, 0.02, 60.0);
}

void set_suggested_max_gaps(ImportedMeta& meta) {
  std::vector<core::UtcNs> tn, ta;
  for (const auto& s : meta.nav) tn.push_back(s.utc_ns);
  for (const auto& s : meta.attitude) ta.push_back(s.utc_ns);
  meta.nav_max_gap_s = suggest_max_gap_s(tn);
  meta.attitude_max_gap_s = suggest_max_gap_s(ta);
}

core::Status write_meta_sequence(const ImportedMeta& meta, const std::filesystem::path& out_dir,
                                 const std::string& name, bool overwrite) {
  sequence::SequenceDescription d;
  d.name = name;
  d.description = "imported from " + meta.source;
  // The start is the first sample of either stream.
  std::optional<core::UtcNs> start;
  if (!meta.nav.empty()) start = meta.nav.front().utc_ns;
  if (!meta.attitude.empty() && (!start || meta.attitude.front().utc_ns < *start)) {
    start = meta.attitude.front().utc_ns;
  }
  d.start_utc = start.value_or(0);
  sequence::WriterColumns cols;
  for (const auto& s : meta.nav) {
    cols.nav_velocity |= s.vel_ned_mps.has_value();
    cols.nav_fix |= s.fix.has_value();
  }
  if (!meta.nav.empty()) {
    sequence::NavSourceSpec n;
    n.altitude_reference = meta.altitude_reference;
    n.max_gap_s = meta.nav_max_gap_s;
    n.description = meta.source;
    d.nav = n;
  }
  if (!meta.attitude.empty()) {
    sequence::AttitudeSourceSpec a;
    a.max_gap_s = meta.attitude_max_gap_s;
    a.description = meta.source;
    d.attitude = a;
  }
  auto w = sequence::SequenceWriter::create(out_dir, d, cols, overwrite);
  if (!w) return w.error();
  for (const auto& s : meta.nav) {
    auto st = (*w)->write_nav(s);
    if (!st) return st;
  }
  for (const auto& s : meta.attitude) {
    auto st = (*w)->write_attitude(s);
    if (!st) return st;
  }
  auto c = (*w)->close();
  if (!c) return c;
  return sequence::save_sequence_yaml((*w)->written_description(), out_dir / "sequence.yaml");
}

}  // namespace aotrack::capture
