#pragma once
// Angle units and wrapping. Radians inside the code, degrees at the edges.

#include <cmath>
#include <numbers>

namespace aotrack::core {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double deg2rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad2deg(double rad) { return rad * (180.0 / kPi); }

// Wraps to [-pi, pi).
inline double wrap_pi(double a) {
  double r = std::fmod(a + kPi, kTwoPi);
  if (r < 0) r += kTwoPi;
  return r - kPi;
}

// Wraps to [0, 2 pi).
inline double wrap_two_pi(double a) {
  double r = std::fmod(a, kTwoPi);
  if (r < 0) r += kTwoPi;
  return r >= kTwoPi ? 0.0 : r;
}

// Wraps degrees to [0, 360).
inline double wrap_360(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

// Wraps degrees to [-180, 180).
inline double wrap_180(double deg) { return wrap_360(deg + 180.0) - 180.0; }

// Wraps an undirected line angle to [0, pi): lines at a and a + pi are the same line.
inline double wrap_line_angle(double a) {
  double r = std::fmod(a, kPi);
  if (r < 0) r += kPi;
  return r >= kPi ? 0.0 : r;
}

// Smallest difference between two undirected line angles, in [0, pi/2].
inline double line_angle_diff(double a, double b) {
  double d = wrap_line_angle(a - b);
  return d > kPi / 2 ? kPi - d : d;
}

}  // namespace aotrack::core
