#include "flare/sun_position.h"

#include <array>
#include <cmath>
#include <span>

#include "core/angles.h"
#include "flare/spa_tables.h"

// Step numbers in the comments are the sections of the report (3.1 .. 3.15).

namespace aotrack::flare {
namespace {

using core::deg2rad;
using core::rad2deg;
using core::wrap_360;

constexpr double kJ2000 = 2451545.0;
constexpr double kSecondsPerDay = 86400.0;
constexpr double kSunRadiusDeg = 0.26667;  // apparent radius at sunrise/sunset (SPA)

// sum_i (sum_rows a cos(b + c JME)) JME^i / 1e8, Horner in JME.
template <std::size_t N>
double series(const std::array<std::span<const spa_detail::PeriodicTerm>, N>& tables, double jme) {
  double value = 0.0;
  for (std::size_t i = N; i-- > 0;) {
    double sum = 0.0;
    for (const auto& t : tables[i]) sum += t.a * std::cos(t.b + t.c * jme);
    value = value * jme + sum;
  }
  return value / 1e8;
}

double poly3(double x, double a0, double a1, double a2, double a3) {
  return ((a3 * x + a2) * x + a1) * x + a0;
}

struct Nutation {
  double dpsi;  // rad
  double deps;  // rad
};

// 3.4: nutation in longitude and obliquity.
Nutation nutation(double jce) {
  const std::array<double, 5> x = {
      poly3(jce, 297.85036, 445267.111480, -0.0019142, 1.0 / 189474.0),  // X0, moon elongation
      poly3(jce, 357.52772, 35999.050340, -0.0001603, -1.0 / 300000.0),  // X1, sun anomaly
      poly3(jce, 134.96298, 477198.867398, 0.0086972, 1.0 / 56250.0),    // X2, moon anomaly
      poly3(jce, 93.27191, 483202.017538, -0.0036825, 1.0 / 327270.0),   // X3, moon latitude arg
      poly3(jce, 125.04452, -1934.136261, 0.0020708, 1.0 / 450000.0),    // X4, moon node
  };
  double sum_psi = 0.0;
  double sum_eps = 0.0;
  for (const auto& t : spa_detail::kNutation) {
    double arg_deg = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) arg_deg += t.y[j] * x[j];
    const double arg = deg2rad(arg_deg);
    sum_psi += (t.a + t.b * jce) * std::sin(arg);
    sum_eps += (t.c + t.d * jce) * std::cos(arg);
  }
  constexpr double kUnitDeg = 1.0 / 36'000'000.0;  // 0.0001 arcsecond
  return {deg2rad(sum_psi * kUnitDeg), deg2rad(sum_eps * kUnitDeg)};
}

// 3.5.1: mean obliquity of the ecliptic in arcseconds, U = JME / 10 (Laskar's polynomial).
double mean_obliquity_arcsec(double jme) {
  static constexpr std::array<double, 11> kCoeff = {
      84381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67, -39.05, 7.12, 27.87, 5.79, 2.45};
  const double u = jme / 10.0;
  double value = 0.0;
  for (std::size_t i = kCoeff.size(); i-- > 0;) value = value * u + kCoeff[i];
  return value;
}

// 3.14.2: SPA's atmospheric refraction correction in degrees for airless elevation e0_deg.
double refraction_correction_deg(double e0_deg, const Atmosphere& atm) {
  if (e0_deg < -(kSunRadiusDeg + atm.refraction_deg)) return 0.0;
  return (atm.pressure_mbar / 1010.0) * (283.0 / (273.0 + atm.temperature_c)) * 1.02 /
         (60.0 * std::tan(deg2rad(e0_deg + 10.3 / (e0_deg + 5.11))));
}

}  // namespace

Eigen::Vector3d SunPosition::dir_ned() const {
  const double e = deg2rad(elevation_deg);
  const double a = deg2rad(azimuth_deg);
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e)};
}

SunPosition compute_sun_position(double jd_ut, double delta_ut1_s, double delta_t_s,
                                 const SunObserver& obs, const Atmosphere& atm) {
  SpaIntermediate d{};

  // 3.1: time scales.
  d.jd = jd_ut + delta_ut1_s / kSecondsPerDay;
  d.jde = d.jd + delta_t_s / kSecondsPerDay;
  d.jc = (d.jd - kJ2000) / 36525.0;
  d.jce = (d.jde - kJ2000) / 36525.0;
  d.jme = d.jce / 10.0;

  // 3.2: Earth heliocentric position.
  const double L = series(spa_detail::kEarthLongitude, d.jme);
  const double B = series(spa_detail::kEarthLatitude, d.jme);
  d.R_au = series(spa_detail::kEarthRadius, d.jme);
  d.L_deg = wrap_360(rad2deg(L));
  d.B_deg = rad2deg(B);

  // 3.3: geocentric position.
  d.theta_deg = wrap_360(d.L_deg + 180.0);
  d.beta_deg = -d.B_deg;
  const double beta = -B;

  // 3.4, 3.5: nutation and true obliquity.
  const Nutation nut = nutation(d.jce);
  d.dpsi_deg = rad2deg(nut.dpsi);
  d.deps_deg = rad2deg(nut.deps);
  d.eps_deg = mean_obliquity_arcsec(d.jme) / 3600.0 + d.deps_deg;
  const double eps = deg2rad(d.eps_deg);

  // 3.6, 3.7: aberration and apparent sun longitude.
  const double dtau_deg = -20.4898 / (3600.0 * d.R_au);
  d.lambda_deg = d.theta_deg + d.dpsi_deg + dtau_deg;
  const double lambda = deg2rad(d.lambda_deg);

  // 3.8: apparent sidereal time at Greenwich.
  const double nu0_deg = wrap_360(280.46061837 + 360.98564736629 * (d.jd - kJ2000) +
                                  d.jc * d.jc * (0.000387933 - d.jc / 38710000.0));
  d.nu_deg = nu0_deg + d.dpsi_deg * std::cos(eps);

  // 3.9, 3.10: geocentric right ascension and declination.
  const double alpha = std::atan2(std::sin(lambda) * std::cos(eps) - std::tan(beta) * std::sin(eps),
                                  std::cos(lambda));
  d.alpha_deg = wrap_360(rad2deg(alpha));
  const double delta =
      std::asin(std::sin(beta) * std::cos(eps) + std::cos(beta) * std::sin(eps) * std::sin(lambda));
  d.delta_deg = rad2deg(delta);

  // 3.11: local hour angle, westward from south.
  d.H_deg = wrap_360(d.nu_deg + obs.lon_deg - d.alpha_deg);
  const double H = deg2rad(d.H_deg);

  // 3.12: topocentric right ascension and declination (parallax).
  d.xi_deg = 8.794 / (3600.0 * d.R_au);
  const double xi = deg2rad(d.xi_deg);
  const double phi = deg2rad(obs.lat_deg);
  constexpr double kPolarRatio = 0.99664719;  // b / a of SPA's Earth
  constexpr double kEquatorialRadiusM = 6378140.0;
  const double u = std::atan(kPolarRatio * std::tan(phi));
  const double x = std::cos(u) + obs.elevation_m / kEquatorialRadiusM * std::cos(phi);
  const double y = kPolarRatio * std::sin(u) + obs.elevation_m / kEquatorialRadiusM * std::sin(phi);
  const double denom = std::cos(delta) - x * std::sin(xi) * std::cos(H);
  const double delta_alpha = std::atan2(-x * std::sin(xi) * std::sin(H), denom);
  d.delta_alpha_deg = rad2deg(delta_alpha);
  const double delta_prime =
      std::atan2((std::sin(delta) - y * std::sin(xi)) * std::cos(delta_alpha), denom);
  d.delta_prime_deg = rad2deg(delta_prime);

  // 3.13: topocentric local hour angle.
  d.H_prime_deg = d.H_deg - d.delta_alpha_deg;
  const double H_prime = deg2rad(d.H_prime_deg);

  // 3.14: topocentric elevation, refraction, zenith.
  const double e0 = std::asin(std::sin(phi) * std::sin(delta_prime) +
                              std::cos(phi) * std::cos(delta_prime) * std::cos(H_prime));
  SunPosition out{};
  out.julian_day = d.jd;
  out.elevation_airless_deg = rad2deg(e0);
  out.elevation_deg =
      out.elevation_airless_deg + refraction_correction_deg(out.elevation_airless_deg, atm);
  out.zenith_deg = 90.0 - out.elevation_deg;

  // 3.15: topocentric azimuth, astronomers' (from south, westward) turned to from north, eastward.
  const double gamma = std::atan2(
      std::sin(H_prime), std::cos(H_prime) * std::sin(phi) - std::tan(delta_prime) * std::cos(phi));
  out.azimuth_deg = wrap_360(rad2deg(gamma) + 180.0);
  out.detail = d;
  return out;
}

}  // namespace aotrack::flare
