#include "sequence/sequence.h"

#include <cctype>
#include <cmath>

namespace aotrack::sequence {

const core::CameraSpec* SequenceDescription::find_camera(const std::string& id) const {
  for (const auto& c : cameras) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

core::MetaFeedOptions meta_feed_options(const NavSourceSpec* nav,
                                        const AttitudeSourceSpec* attitude) {
  core::MetaFeedOptions o;
  if (nav) {
    o.nav_max_gap_ns = static_cast<std::int64_t>(std::llround(nav->max_gap_s * 1e9));
    o.altitude_reference = nav->altitude_reference;
  }
  if (attitude) {
    o.attitude_max_gap_ns = static_cast<std::int64_t>(std::llround(attitude->max_gap_s * 1e9));
  }
  return o;
}

TruthSpec standard_truth_paths() {
  TruthSpec t;
  t.ownship = "truth/ownship.csv";
  t.intruders = "truth/intruders.csv";
  t.flare = "truth/flare.csv";
  t.flare_ghosts = "truth/flare_ghosts.csv";
  t.visibility = "truth/visibility.csv";
  t.sky_mask = "truth/sky_mask";
  return t;
}

std::filesystem::path default_timestamps_path(const core::FramesSpec& frames) {
  if (!frames.timestamps.empty()) return frames.timestamps;
  if (frames.kind == core::FramesKind::kImages) return frames.path / "timestamps.csv";
  std::filesystem::path p = frames.path;
  p.replace_extension();
  p += ".timestamps.csv";
  return p;
}

namespace {

struct PatternToken {
  std::size_t begin = 0;
  std::size_t end = 0;  // one past '}'
  int width = 0;        // 0 = no padding
};

std::optional<PatternToken> find_token(const std::string& pattern) {
  const std::size_t b = pattern.find("{index");
  if (b == std::string::npos) return std::nullopt;
  const std::size_t e = pattern.find('}', b);
  if (e == std::string::npos) return std::nullopt;
  PatternToken t{b, e + 1, 0};
  const std::string inner = pattern.substr(b + 6, e - (b + 6));  // after "{index"
  if (inner.empty()) {
    // {index}
  } else if (inner.size() >= 3 && inner[0] == ':' && inner[1] == '0') {
    const std::string digits = inner.substr(2);
    if (digits.empty() || digits.size() > 2) return std::nullopt;
    for (char c : digits) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    }
    t.width = std::stoi(digits);
    if (t.width < 1 || t.width > 12) return std::nullopt;
  } else {
    return std::nullopt;
  }
  // Exactly one token.
  if (pattern.find("{index", t.end) != std::string::npos) return std::nullopt;
  return t;
}

}  // namespace

bool valid_frame_pattern(const std::string& pattern) {
  if (pattern.find('/') != std::string::npos || pattern.find('\\') != std::string::npos) {
    return false;
  }
  return find_token(pattern).has_value();
}

std::optional<std::string> frame_file_name(const std::string& pattern, std::int64_t index) {
  if (index < 0 || !valid_frame_pattern(pattern)) return std::nullopt;
  const PatternToken t = *find_token(pattern);
  std::string num = std::to_string(index);
  if (static_cast<int>(num.size()) < t.width) {
    num.insert(0, static_cast<std::size_t>(t.width) - num.size(), '0');
  }
  return pattern.substr(0, t.begin) + num + pattern.substr(t.end);
}

std::filesystem::path resolve_path(const std::filesystem::path& dir,
                                   const std::filesystem::path& p) {
  if (p.empty() || p.is_absolute()) return p;
  return dir / p;
}

}  // namespace aotrack::sequence
