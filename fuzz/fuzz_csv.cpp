// libFuzzer target: every CSV reader of the sequence format and the G1000 importer, on the same
// bytes; parsed samples go through the meta feed. Any crash, sanitizer report or uncaught
// exception is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "capture/log_import.h"
#include "core/meta_feed.h"
#include "sequence/sequence_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aotrack;
  const std::string text(reinterpret_cast<const char*>(data), size);
  core::MetaFeed feed;
  if (auto nav = sequence::parse_nav_csv(text, "nav.csv")) {
    for (const auto& s : nav->rows) feed.push_nav(s);
  }
  if (auto att = sequence::parse_attitude_csv(text, "attitude.csv")) {
    for (const auto& s : att->rows) feed.push_attitude(s);
  }
  if (auto ts = sequence::parse_timestamps_csv(text, "timestamps.csv")) {
    for (const auto& t : ts->rows) (void)feed.at(t.utc_ns);
  }
  for (core::UtcNs t : {core::UtcNs{0}, core::UtcNs{1} << 40, core::UtcNs{-5}}) (void)feed.at(t);
  (void)sequence::parse_ownship_truth_csv(text, "ownship.csv");
  (void)sequence::parse_intruders_truth_csv(text, "intruders.csv");
  (void)sequence::parse_flare_truth_csv(text, "flare.csv");
  (void)sequence::parse_flare_ghosts_truth_csv(text, "flare_ghosts.csv");
  (void)sequence::parse_visibility_truth_csv(text, "visibility.csv");
  if (auto g = capture::parse_g1000_csv(text, "g1000.csv")) {
    for (const auto& s : g->nav) feed.push_nav(s);
    for (const auto& s : g->attitude) feed.push_attitude(s);
    if (!g->nav.empty()) (void)feed.at(g->nav.front().utc_ns + 1);
  }
  return 0;
}
