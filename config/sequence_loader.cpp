#include "config/sequence_loader.h"

#include "config/sequence_yaml.h"
#include "core/sequence_csv.h"

namespace aotrack::config {

namespace fs = std::filesystem;
using core::Error;
using core::Result;

core::MetaFeed LoadedSequence::make_meta_feed() const {
  core::MetaFeed feed(
      core::MetaFeedOptions::from(description.nav ? &*description.nav : nullptr,
                                  description.attitude ? &*description.attitude : nullptr));
  for (const auto& s : nav) feed.push_nav(s);
  for (const auto& s : attitude) feed.push_attitude(s);
  return feed;
}

Result<LoadedSequence> load_sequence(const fs::path& dir_or_yaml) {
  std::error_code ec;
  fs::path yaml = dir_or_yaml;
  if (fs::is_directory(dir_or_yaml, ec)) yaml = dir_or_yaml / "sequence.yaml";
  if (!fs::is_regular_file(yaml, ec)) return Error{yaml.string() + ": no such file"};
  auto desc = load_sequence_yaml(yaml);
  if (!desc) return desc.error();
  LoadedSequence s;
  s.dir = yaml.parent_path();
  s.description = std::move(*desc);
  auto take = [&s](core::Diagnostics& w) {
    s.warnings.insert(s.warnings.end(), w.begin(), w.end());
  };
  for (const auto& cam : s.description.cameras) {
    const fs::path ts = s.resolve(core::default_timestamps_path(*cam.frames));
    auto t = core::read_timestamps_csv(ts);
    if (!t) return Error{"camera '" + cam.id + "': " + t.error().message};
    take(t->warnings);
    s.timestamps[cam.id] = std::move(t->rows);
  }
  if (s.description.nav) {
    auto n = core::read_nav_csv(s.resolve(s.description.nav->file));
    if (!n) return n.error();
    take(n->warnings);
    s.nav = std::move(n->rows);
  }
  if (s.description.attitude) {
    auto a = core::read_attitude_csv(s.resolve(s.description.attitude->file));
    if (!a) return a.error();
    take(a->warnings);
    s.attitude = std::move(a->rows);
  }
  return s;
}

}  // namespace aotrack::config
