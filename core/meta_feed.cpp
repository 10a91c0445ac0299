#include "core/meta_feed.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/angles.h"

namespace aotrack::core {

const char* to_string(AltitudeReference r) {
  return r == AltitudeReference::kEllipsoid ? "ellipsoid" : "msl";
}

namespace {

// b - a without overflow, saturated to the int64 range.
std::int64_t diff_ns(std::int64_t b, std::int64_t a) {
  std::int64_t d = 0;
  if (__builtin_sub_overflow(b, a, &d)) {
    return b > a ? std::numeric_limits<std::int64_t>::max()
                 : std::numeric_limits<std::int64_t>::min();
  }
  return d;
}

template <typename S>
auto lower(const std::vector<S>& v, UtcNs t) {
  return std::lower_bound(v.begin(), v.end(), t, [](const S& s, UtcNs x) { return s.utc_ns < x; });
}

// Inserts keeping order; kDuplicate when the time is already held.
template <typename S>
PushResult insert_sorted(std::vector<S>& v, const S& s) {
  if (v.empty() || s.utc_ns > v.back().utc_ns) {
    v.push_back(s);
    return PushResult::kAccepted;
  }
  auto it = lower(v, s.utc_ns);
  if (it != v.end() && it->utc_ns == s.utc_ns) return PushResult::kDuplicate;
  v.insert(it, s);
  return PushResult::kOutOfOrder;
}

// The bracketing search shared by nav and attitude. Returns the indices (a, b) and fraction, or
// sets the flags for the failure cases.
struct Bracket {
  std::size_t a = 0;
  std::size_t b = 0;
  double f = 0.0;
  std::int64_t interval_ns = 0;
  bool ok = false;
};

template <typename S>
Bracket bracket(const std::vector<S>& v, UtcNs t, std::int64_t max_gap_ns,
                std::int64_t edge_tolerance_ns, std::uint32_t f_none, std::uint32_t f_before,
                std::uint32_t f_after, std::uint32_t f_gap, std::uint32_t& flags) {
  Bracket br;
  if (v.empty()) {
    flags |= f_none;
    return br;
  }
  auto it = lower(v, t);
  const std::size_t idx = static_cast<std::size_t>(it - v.begin());
  if (idx < v.size() && v[idx].utc_ns == t) {
    br.a = br.b = idx;
    br.ok = true;
    return br;
  }
  if (idx == 0) {
    if (diff_ns(v.front().utc_ns, t) <= edge_tolerance_ns) {
      br.ok = true;  // hold the first sample
    } else {
      flags |= f_before;
    }
    return br;
  }
  if (idx == v.size()) {
    if (diff_ns(t, v.back().utc_ns) <= edge_tolerance_ns) {
      br.a = br.b = v.size() - 1;
      br.ok = true;
    } else {
      flags |= f_after;
    }
    return br;
  }
  br.a = idx - 1;
  br.b = idx;
  br.interval_ns = diff_ns(v[br.b].utc_ns, v[br.a].utc_ns);
  if (br.interval_ns > max_gap_ns) {
    flags |= f_gap;
    return br;
  }
  br.f = static_cast<double>(diff_ns(t, v[br.a].utc_ns)) / static_cast<double>(br.interval_ns);
  br.ok = true;
  return br;
}

}  // namespace

std::string meta_flags_to_string(std::uint32_t flags) {
  if (flags == kMetaOk) return "ok";
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kNavGap, "nav_gap"},
      {kNavBeforeStart, "nav_before_start"},
      {kNavAfterEnd, "nav_after_end"},
      {kNoNav, "no_nav"},
      {kAttitudeGap, "attitude_gap"},
      {kAttitudeBeforeStart, "attitude_before_start"},
      {kAttitudeAfterEnd, "attitude_after_end"},
      {kNoAttitude, "no_attitude"},
  };
  std::string s;
  for (const auto& [bit, name] : kNames) {
    if (flags & bit) {
      if (!s.empty()) s += '|';
      s += name;
    }
  }
  return s;
}

MetaFeed::MetaFeed(const MetaFeedOptions& options) : options_(options) {}

PushResult MetaFeed::push_nav(const NavSample& s_in) {
  NavSample s = s_in;
  const bool finite = std::isfinite(s.position.lat_rad) && std::isfinite(s.position.lon_rad) &&
                      std::isfinite(s.position.alt_m) &&
                      (!s.vel_ned_mps || s.vel_ned_mps->allFinite());
  if (!finite || std::abs(s.position.lat_rad) > kPi / 2 || (s.fix && *s.fix < kFix2D)) {
    ++stats_.nav_rejected;
    return PushResult::kRejected;
  }
  s.position.lon_rad = wrap_pi(s.position.lon_rad);
  const PushResult r = insert_sorted(nav_, s);
  if (r == PushResult::kDuplicate) ++stats_.nav_duplicates;
  if (r == PushResult::kOutOfOrder) ++stats_.nav_out_of_order;
  if (r != PushResult::kDuplicate) ++stats_.nav_samples;
  return r;
}

PushResult MetaFeed::push_attitude(const AttitudeSample& s_in) {
  AttitudeSample s = s_in;
  const double n = s.q_BN.norm();
  if (!std::isfinite(n) || n < 1e-6 || (s.body_rates_rps && !s.body_rates_rps->allFinite())) {
    ++stats_.attitude_rejected;
    return PushResult::kRejected;
  }
  s.q_BN.normalize();
  const PushResult r = insert_sorted(att_, s);
  if (r == PushResult::kDuplicate) ++stats_.attitude_duplicates;
  if (r == PushResult::kOutOfOrder) ++stats_.attitude_out_of_order;
  if (r != PushResult::kDuplicate) ++stats_.attitude_samples;
  return r;
}

FrameMeta MetaFeed::at(UtcNs t) const {
  FrameMeta m;
  m.utc_ns = t;
  m.altitude_reference = options_.altitude_reference;

  const Bracket n = bracket(nav_, t, options_.nav_max_gap_ns, options_.edge_tolerance_ns, kNoNav,
                            kNavBeforeStart, kNavAfterEnd, kNavGap, m.flags);
  m.nav_interval_ns = n.interval_ns;
  if (n.ok) {
    const NavSample& a = nav_[n.a];
    const NavSample& b = nav_[n.b];
    const double f = n.f;
    m.nav_valid = true;
    m.position.lat_rad = a.position.lat_rad + f * (b.position.lat_rad - a.position.lat_rad);
    m.position.lon_rad =
        wrap_pi(a.position.lon_rad + f * wrap_pi(b.position.lon_rad - a.position.lon_rad));
    m.position.alt_m = a.position.alt_m + f * (b.position.alt_m - a.position.alt_m);
    if (a.vel_ned_mps && b.vel_ned_mps) {
      m.vel_ned_mps = *a.vel_ned_mps + f * (*b.vel_ned_mps - *a.vel_ned_mps);
    }
    if (a.fix && b.fix) {
      m.fix = std::min(*a.fix, *b.fix);
    } else if (n.a == n.b) {
      m.fix = a.fix;
    }
  }

  const Bracket q =
      bracket(att_, t, options_.attitude_max_gap_ns, options_.edge_tolerance_ns, kNoAttitude,
              kAttitudeBeforeStart, kAttitudeAfterEnd, kAttitudeGap, m.flags);
  m.attitude_interval_ns = q.interval_ns;
  if (q.ok) {
    const AttitudeSample& a = att_[q.a];
    const AttitudeSample& b = att_[q.b];
    m.attitude_valid = true;
    m.q_BN = q.a == q.b ? a.q_BN : slerp(a.q_BN, b.q_BN, q.f);
    if (a.body_rates_rps && b.body_rates_rps) {
      m.body_rates_rps = *a.body_rates_rps + q.f * (*b.body_rates_rps - *a.body_rates_rps);
    }
  }
  return m;
}

void MetaFeed::drop_before(UtcNs t) {
  auto trim = [t](auto& v) {
    auto it = lower(v, t);
    if (it - v.begin() > 1) v.erase(v.begin(), it - 1);
  };
  trim(nav_);
  trim(att_);
}

std::optional<UtcNs> MetaFeed::nav_first() const {
  return nav_.empty() ? std::nullopt : std::optional<UtcNs>(nav_.front().utc_ns);
}
std::optional<UtcNs> MetaFeed::nav_last() const {
  return nav_.empty() ? std::nullopt : std::optional<UtcNs>(nav_.back().utc_ns);
}
std::optional<UtcNs> MetaFeed::attitude_first() const {
  return att_.empty() ? std::nullopt : std::optional<UtcNs>(att_.front().utc_ns);
}
std::optional<UtcNs> MetaFeed::attitude_last() const {
  return att_.empty() ? std::nullopt : std::optional<UtcNs>(att_.back().utc_ns);
}

}  // namespace aotrack::core
