#include "sequence/sequence_loader.h"

#include "sequence/sequence_csv.h"
#include "sequence/sequence_yaml.h"

namespace aotrack::sequence {

namespace fs = std::filesystem;
using core::Error;
using core::Result;

core::MetaFeed LoadedSequence::make_meta_feed() const {
  core::MetaFeed feed(
      sequence::meta_feed_options(description.nav ? &*description.nav : nullptr,
                                  description.attitude ? &*description.attitude : nullptr));
  for (const auto& s : nav) feed.push_nav(s);
  for (const auto& s : attitude) feed.push_attitude(s);
  return feed;
}

core::Result<LoadedSequence> load_sequence(const fs::path& dir_or_yaml) {
  std::error_code ec;
  fs::path yaml = dir_or_yaml;
  if (fs::is_directory(dir_or_yaml, ec)) yaml = dir_or_yaml / "sequence.yaml";
  if (!fs::is_regular_file(yaml, ec)) return core::Error{yaml.string() + ": no such file"};
  auto desc = load_sequence_yaml(yaml);
  if (!desc) return desc.error();
  LoadedSequence s;
  s.dir = yaml.parent_path();
  s.description = std::move(*desc);
  auto take = [&s](core::Diagnostics& w) {
    s.warnings.insert(s.warnings.end(), w.begin(), w.end());
  };
  for (const auto& cam : s.description.cameras) {
    const fs::path ts = s.resolve(sequence::default_timestamps_path(*cam.frames));
    auto t = sequence::read_timestamps_csv(ts);
    if (!t) return core::Error{"camera '" + cam.id + "': " + t.error().message};
    take(t->warnings);
    s.timestamps[cam.id] = std::move(t->rows);
  }
  if (s.description.nav) {
    auto n = sequence::read_nav_csv(s.resolve(s.description.nav->file));
    if (!n) return n.error();
    take(n->warnings);
    s.nav = std::move(n->rows);
  }
  if (s.description.attitude) {
    auto a = sequence::read_attitude_csv(s.resolve(s.description.attitude->file));
    if (!a) return a.error();
    take(a->warnings);
    s.attitude = std::move(a->rows);
  }
  return s;
}

}  // namespace aotrack::sequence
