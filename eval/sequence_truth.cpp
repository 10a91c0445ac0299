#include "eval/sequence_truth.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "sequence/sequence_csv.h"
#include "sequence/sequence_loader.h"

namespace aotrack::eval {
namespace {

core::Geodetic lerp(const core::Geodetic& a, const core::Geodetic& b, double w) {
  core::Geodetic g;
  g.lat_rad = a.lat_rad + w * (b.lat_rad - a.lat_rad);
  g.lon_rad = a.lon_rad + w * (b.lon_rad - a.lon_rad);
  g.alt_m = a.alt_m + w * (b.alt_m - a.alt_m);
  return g;
}

// Linear interpolation over rows sorted by time; nullopt outside their span.
template <class Row, class Get>
std::optional<core::Geodetic> interpolate(const std::vector<Row>& rows, core::UtcNs t, Get get) {
  if (rows.empty()) return std::nullopt;
  auto time = [&](const auto& r) { return get(r).first; };
  if (t < time(rows.front()) || t > time(rows.back())) return std::nullopt;
  auto it = std::lower_bound(rows.begin(), rows.end(), t,
                             [&](const auto& r, core::UtcNs v) { return time(r) < v; });
  if (it == rows.begin()) return get(*it).second;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double span = static_cast<double>(time(b) - time(a));
  const double w = span > 0 ? static_cast<double>(t - time(a)) / span : 0.0;
  return lerp(get(a).second, get(b).second, w);
}

}  // namespace

core::Result<SequenceTruth> SequenceTruth::from(TruthInput input) {
  if (input.frames.empty()) return core::Error{input.name + ": no frames to evaluate"};
  if (input.ownship.empty()) return core::Error{input.name + ": no ownship truth"};
  if (input.intruders.empty()) return core::Error{input.name + ": no intruder truth"};
  SequenceTruth t;
  t.in_ = std::move(input);
  auto& own = t.in_.ownship;
  std::sort(own.begin(), own.end(),
            [](const auto& a, const auto& b) { return a.utc_ns < b.utc_ns; });
  std::sort(t.in_.frames.begin(), t.in_.frames.end(),
            [](const auto& a, const auto& b) { return a.frame_index < b.frame_index; });
  for (const auto& r : t.in_.intruders) t.by_id_[r.id].push_back(&r);
  for (auto& [id, rows] : t.by_id_) {
    std::sort(rows.begin(), rows.end(),
              [](const auto* a, const auto* b) { return a->utc_ns < b->utc_ns; });
    t.ids_.push_back(id);
  }
  for (const auto& v : t.in_.visibility) {
    bool& seen = t.in_view_[{v.frame_index, v.intruder_id}];
    seen = seen || (v.in_view && !v.occluded.value_or(false));
    t.visibility_[{v.frame_index, v.camera}].push_back(&v);
  }
  for (const auto& g : t.in_.flare_ghosts) t.ghosts_[{g.frame_index, g.camera}].push_back(&g);
  std::vector<double> gaps;
  for (std::size_t i = 1; i < t.in_.frames.size(); ++i) {
    gaps.push_back(static_cast<double>(t.in_.frames[i].utc_ns - t.in_.frames[i - 1].utc_ns) * 1e-9);
  }
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    t.frame_period_s_ = gaps[gaps.size() / 2];
  }
  return t;
}

core::Result<SequenceTruth> SequenceTruth::load(const std::filesystem::path& dir) {
  auto seq = sequence::load_sequence(dir);
  if (!seq) return seq.error();
  const sequence::SequenceDescription& d = seq->description;
  TruthInput in;
  in.name = d.name.empty() ? dir.filename().string() : d.name;
  if (d.cameras.empty()) return core::Error{dir.string() + ": the sequence has no camera"};
  for (const auto& c : d.cameras) in.ifov_rad[c.id] = 1.0 / c.intrinsics.fx;
  const auto ts = seq->timestamps.find(d.cameras.front().id);
  if (ts == seq->timestamps.end() || ts->second.empty()) {
    return core::Error{dir.string() + ": camera '" + d.cameras.front().id + "' has no frames"};
  }
  for (const auto& f : ts->second) in.frames.push_back({f.frame_index, f.utc_ns});
  if (d.truth.ownship.empty() || d.truth.intruders.empty()) {
    return core::Error{dir.string() + ": sequence.yaml lists no truth ownship/intruders file"};
  }
  auto own = sequence::read_ownship_truth_csv(seq->resolve(d.truth.ownship));
  if (!own) return own.error();
  in.ownship = std::move(own->rows);
  auto intr = sequence::read_intruders_truth_csv(seq->resolve(d.truth.intruders));
  if (!intr) return intr.error();
  in.intruders = std::move(intr->rows);
  if (!d.truth.visibility.empty()) {
    auto vis = sequence::read_visibility_truth_csv(seq->resolve(d.truth.visibility));
    if (!vis) return vis.error();
    in.visibility = std::move(vis->rows);
  }
  if (!d.truth.flare_ghosts.empty()) {
    auto gh = sequence::read_flare_ghosts_truth_csv(seq->resolve(d.truth.flare_ghosts));
    if (!gh) return gh.error();
    in.flare_ghosts = std::move(gh->rows);
  }
  return from(std::move(in));
}

double SequenceTruth::duration_s() const {
  const auto& f = in_.frames;
  return static_cast<double>(f.back().utc_ns - f.front().utc_ns) * 1e-9 + frame_period_s_;
}

std::optional<core::Geodetic> SequenceTruth::ownship_at(core::UtcNs t) const {
  return interpolate(in_.ownship, t, [](const sequence::OwnshipTruthRow& r) {
    return std::make_pair(r.utc_ns, r.position);
  });
}

std::optional<RelativeTruth> SequenceTruth::relative(const std::string& id, core::UtcNs t) const {
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) return std::nullopt;
  const auto own = ownship_at(t);
  const auto other = interpolate(it->second, t, [](const sequence::IntruderTruthRow* r) {
    return std::make_pair(r->utc_ns, r->position);
  });
  if (!own || !other) return std::nullopt;
  const Eigen::Vector3d d = core::R_NE(own->lat_rad, own->lon_rad) *
                            (core::ecef_from_geodetic(*other) - core::ecef_from_geodetic(*own));
  RelativeTruth r;
  r.range_m = d.norm();
  if (!(r.range_m > 0)) return std::nullopt;
  r.bearing_ned = d / r.range_m;
  r.wingspan_m = it->second.front()->wingspan_m;
  return r;
}

Cpa SequenceTruth::cpa(const std::string& id) const {
  Cpa best;
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) return best;
  const auto& rows = it->second;
  best.range_m = std::numeric_limits<double>::infinity();
  std::size_t best_k = 0, k = 0, n = 0;
  for (const auto* r : rows) {
    const auto rel = relative(id, r->utc_ns);
    if (rel) {
      ++n;
      if (rel->range_m < best.range_m) {
        best.range_m = rel->range_m;
        best.utc_ns = r->utc_ns;
        best_k = k;
      }
      ++k;
    }
  }
  best.inside = n >= 3 && best_k > 0 && best_k + 1 < n;
  return best;
}

bool SequenceTruth::in_view(std::int64_t frame_index, const std::string& id) const {
  const auto it = in_view_.find({frame_index, id});
  return it != in_view_.end() && it->second;
}

std::vector<const sequence::FlareGhostTruthRow*> SequenceTruth::ghosts(
    std::int64_t frame_index, const std::string& camera) const {
  const auto it = ghosts_.find({frame_index, camera});
  return it == ghosts_.end() ? std::vector<const sequence::FlareGhostTruthRow*>{} : it->second;
}

std::vector<const sequence::VisibilityTruthRow*> SequenceTruth::visibility(
    std::int64_t frame_index, const std::string& camera) const {
  const auto it = visibility_.find({frame_index, camera});
  return it == visibility_.end() ? std::vector<const sequence::VisibilityTruthRow*>{} : it->second;
}

double SequenceTruth::ifov_rad(const std::string& camera) const {
  const auto it = in_.ifov_rad.find(camera);
  if (it != in_.ifov_rad.end()) return it->second;
  double m = std::numeric_limits<double>::infinity();
  for (const auto& [id, v] : in_.ifov_rad) m = std::min(m, v);
  return std::isfinite(m) ? m : 1e-3;
}

}  // namespace aotrack::eval
