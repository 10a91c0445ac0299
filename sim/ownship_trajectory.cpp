#include "sim/ownship_trajectory.h"

#include <algorithm>
#include <cmath>

#include "core/angles.h"
#include "sim/hash_noise.h"

namespace aotrack::sim {
namespace {

constexpr double kG = 9.80665;

double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// Commanded heading and vertical speed at t from the manoeuvre list.
struct Commands {
  double heading_rad;
  double turn_rate_rps;  // feed-forward of a programmed turn
  double vs_mps;
};

Commands commands_at(const Ownship& o, double t) {
  Commands c{o.heading_rad, 0.0, 0.0};
  for (const Manoeuvre& m : o.manoeuvres) {
    switch (m.kind) {
      case Manoeuvre::Kind::kHeadingChange:
        if (t >= m.at_s) c.heading_rad += m.delta_rad;
        break;
      case Manoeuvre::Kind::kTurn: {
        const double dt = clampd(t - m.at_s, 0.0, m.duration_s);
        c.heading_rad += m.rate_rps * dt;
        if (t >= m.at_s && t < m.at_s + m.duration_s) c.turn_rate_rps += m.rate_rps;
        break;
      }
      case Manoeuvre::Kind::kClimb:
        if (t >= m.at_s && t < m.at_s + m.duration_s) c.vs_mps += m.vs_mps;
        break;
    }
  }
  return c;
}

}  // namespace

OwnshipTrajectory::OwnshipTrajectory(std::vector<OwnshipState> s) : samples_(std::move(s)) {
  ecef_.reserve(samples_.size());
  for (const auto& st : samples_) ecef_.push_back(core::ecef_from_geodetic(st.position));
}

OwnshipTrajectory OwnshipTrajectory::from_programme(const Scenario& s, double t_end_s) {
  const Ownship& o = s.ownship;
  constexpr double kDt = 0.01;
  const auto n = static_cast<std::size_t>(std::ceil(std::max(t_end_s, kDt) / kDt)) + 1;
  std::vector<OwnshipState> out;
  out.reserve(n);

  double lat = s.start.lat_rad;
  double lon = s.start.lon_rad;
  double h = s.start.alt_m;
  double psi = o.heading_rad;
  double phi = 0.0;
  double gamma = 0.0;
  const double v = o.speed_mps;
  const double max_rate = kG * std::tan(o.max_bank_rad) / v;
  const std::uint64_t turb_seed = hash_keys(s.seed, 0x7475726275ULL);  // "turbu"

  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    // Record the state at t.
    OwnshipState st;
    st.t_s = t;
    st.position = core::Geodetic{lat, lon, h};
    st.vel_ned_mps = {v * std::cos(gamma) * std::cos(psi), v * std::cos(gamma) * std::sin(psi),
                      -v * std::sin(gamma)};
    core::EulerZYX e;
    // Smooth turbulence, correlated over about a second; roll moves most.
    const double tu = o.turbulence_rad;
    e.roll = phi + 1.5 * tu * value_noise1(turb_seed + 1, t * 1.3);
    e.pitch = gamma + o.trim_pitch_rad + tu * value_noise1(turb_seed + 2, t * 0.9);
    e.yaw = core::wrap_pi(psi + 0.7 * tu * value_noise1(turb_seed + 3, t * 0.7));
    st.q_BN = core::q_BN_from_euler(e);
    out.push_back(st);

    // Controller: heading error -> heading-rate demand -> bank command, rate limited.
    const Commands c = commands_at(o, t);
    const double err = core::wrap_pi(c.heading_rad - psi);
    const double rate_d = clampd(o.heading_gain * err + c.turn_rate_rps, -max_rate, max_rate);
    const double phi_c = clampd(std::atan(v * rate_d / kG), -o.max_bank_rad, o.max_bank_rad);
    const double dphi = clampd((phi_c - phi) / 0.8, -o.roll_rate_rps, o.roll_rate_rps);
    const double gamma_c = std::asin(clampd(c.vs_mps / v, -0.5, 0.5));
    const double dgamma = (gamma_c - gamma) / 2.0;

    // Integrate (explicit Euler at 100 Hz is ample for these slow dynamics).
    const double psi_dot = kG * std::tan(phi) / v;
    const double sl = std::sin(lat);
    const double w = std::sqrt(1.0 - core::wgs84::kE2 * sl * sl);
    const double rn = core::wgs84::kA / w;                                       // prime vertical
    const double rm = core::wgs84::kA * (1.0 - core::wgs84::kE2) / (w * w * w);  // meridian
    lat += st.vel_ned_mps.x() / (rm + h) * kDt;
    lon += st.vel_ned_mps.y() / ((rn + h) * std::cos(lat)) * kDt;
    h -= st.vel_ned_mps.z() * kDt;
    psi = core::wrap_pi(psi + psi_dot * kDt);
    phi += dphi * kDt;
    gamma += dgamma * kDt;
  }
  return OwnshipTrajectory(std::move(out));
}

core::Result<OwnshipTrajectory> OwnshipTrajectory::from_samples(std::vector<OwnshipState> samples) {
  if (samples.size() < 2) return core::Error{"trajectory needs at least two samples"};
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (!(samples[i].t_s > samples[i - 1].t_s)) {
      return core::Error{"trajectory sample times must increase strictly (sample " +
                         std::to_string(i) + ")"};
    }
  }
  return OwnshipTrajectory(std::move(samples));
}

OwnshipState OwnshipTrajectory::at(double t_s) const {
  if (t_s <= samples_.front().t_s) return samples_.front();
  if (t_s >= samples_.back().t_s) return samples_.back();
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                   [](double t, const OwnshipState& s) { return t < s.t_s; });
  const std::size_t i1 = static_cast<std::size_t>(it - samples_.begin());
  const std::size_t i0 = i1 - 1;
  const OwnshipState& a = samples_[i0];
  const OwnshipState& b = samples_[i1];
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  OwnshipState r;
  r.t_s = t_s;
  r.position = core::geodetic_from_ecef(ecef_[i0] + u * (ecef_[i1] - ecef_[i0]));
  r.vel_ned_mps = a.vel_ned_mps + u * (b.vel_ned_mps - a.vel_ned_mps);
  r.q_BN = core::slerp(a.q_BN, b.q_BN, u);
  return r;
}

}  // namespace aotrack::sim
