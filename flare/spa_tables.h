#pragma once
// Periodic-term tables of the NREL Solar Position Algorithm (Reda & Andreas, NREL/TP-560-34302,
// rev. 2008): Table A4.2 (Earth heliocentric longitude L, latitude B and radius vector R, a
// truncation of VSOP87) and Table A4.3 (the 63 largest terms of the IAU 1980 nutation series).
// Published figures, reused as data; the code that evaluates them is in sun_position.cpp.

#include <array>
#include <cstddef>
#include <span>

namespace aotrack::flare::spa_detail {

// One term a * cos(b + c * JME) of a heliocentric series: a in 1e-8 rad (L, B) or 1e-8 AU (R),
// b in rad, c in rad per Julian ephemeris millennium.
struct PeriodicTerm {
  double a;
  double b;
  double c;
};

// One row of the nutation table. The argument is sum_j y[j] * X_j (degrees, X_0..X_4 as in the
// report); delta psi += (a + b * JCE) * sin(arg), delta epsilon += (c + d * JCE) * cos(arg), in
// units of 0.0001 arcsecond.
struct NutationTerm {
  std::array<int, 5> y;
  double a;
  double b;
  double c;
  double d;
};

// Row counts as printed in the report; spa_tables.cpp checks each table against them.
inline constexpr std::array<std::size_t, 6> kLongitudeRows = {64, 34, 20, 7, 3, 1};
inline constexpr std::array<std::size_t, 2> kLatitudeRows = {5, 2};
inline constexpr std::array<std::size_t, 5> kRadiusRows = {40, 10, 6, 2, 1};
inline constexpr std::size_t kNutationRows = 63;

// Series index i multiplies JME^i: L = sum_i L_i * JME^i / 1e8, and likewise B and R.
extern const std::array<std::span<const PeriodicTerm>, 6> kEarthLongitude;  // L0..L5
extern const std::array<std::span<const PeriodicTerm>, 2> kEarthLatitude;   // B0..B1
extern const std::array<std::span<const PeriodicTerm>, 5> kEarthRadius;     // R0..R4
extern const std::span<const NutationTerm> kNutation;

}  // namespace aotrack::flare::spa_detail
