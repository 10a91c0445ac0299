#pragma once
// Topocentric sun position by the NREL Solar Position Algorithm (SPA; Reda & Andreas,
// NREL/TP-560-34302, rev. 2008), stated accuracy +-0.0003 deg for years -2000..6000 given the
// right Delta T. Only zenith and azimuth: no incidence on a surface, no sunrise/transit/sunset.
//
// Units: this interface is in degrees (the `_deg` suffix) because it mirrors the report step by
// step, so each intermediate can be checked against its published figure; the code works in
// radians inside.
//
// Contract (the caller validates, nothing is checked here; outside it results are unspecified):
//  - jd_ut: Julian day of the instant on the UTC scale (e.g. core::julian_day), for an instant in
//    years -2000..6000. The calendar behind it (Julian before 1582-10-15 in Meeus' convention) is
//    the caller's business: SPA only needs the Julian day.
//  - delta_ut1_s = UT1 - UTC in seconds, |value| < 1 s (0 when unknown costs at most ~0.004 deg
//    in hour angle); delta_t_s = TT - UT1 in seconds (e.g. core::delta_t_espenak_meeus, or the
//    IERS value). SPA's accuracy depends on Delta T: 1 s of error moves the sun ~0.004 deg.
//  - lat_deg in [-90, 90] (geodetic, north positive), lon_deg in [-180, 180] (east positive),
//    elevation_m above the reference ellipsoid in SPA's Earth model (a = 6378140 m,
//    b/a = 0.99664719), > -6378140.
//  - pressure_mbar >= 0 (0 disables refraction), temperature_c > -273, refraction_deg in [0, 4].
//
// Frames: azimuth from geographic north, eastward, in [0, 360); zenith and elevation from the
// local vertical of the ellipsoid. Refraction is SPA's own bulk formula (Saemundsson's, scaled by
// pressure and temperature), not a ray trace; like SPA it turns slightly negative (>= -4e-5 deg)
// within 0.11 deg of the zenith, where the formula's tangent passes 90 deg. SPA leaves out
// diurnal aberration (<= 0.0001 deg).

#include <Eigen/Core>

namespace aotrack::flare {

struct SunObserver {
  double lat_deg;
  double lon_deg;
  double elevation_m;
};

struct Atmosphere {
  double pressure_mbar = 1013.25;  // annual mean local pressure
  double temperature_c = 15.0;     // annual mean local temperature
  // Atmospheric refraction at sunrise/sunset (SPA's atmos_refract). Refraction is applied only
  // while the airless elevation is above -(0.26667 + refraction_deg), i.e. the sun's upper limb
  // is still above the apparent horizon.
  double refraction_deg = 0.5667;
};

// Every intermediate of the report's step list, in its notation (degrees unless named).
struct SpaIntermediate {
  double jd, jde;          // Julian day (UT1) and Julian ephemeris day (TT)
  double jc, jce, jme;     // Julian century, ephemeris century, ephemeris millennium from J2000
  double L_deg, B_deg;     // Earth heliocentric longitude [0, 360) and latitude
  double R_au;             // Earth-sun distance
  double theta_deg;        // geocentric longitude [0, 360)
  double beta_deg;         // geocentric latitude
  double dpsi_deg;         // nutation in longitude
  double deps_deg;         // nutation in obliquity
  double eps_deg;          // true obliquity of the ecliptic
  double lambda_deg;       // apparent sun longitude
  double nu_deg;           // apparent sidereal time at Greenwich
  double alpha_deg;        // geocentric right ascension [0, 360)
  double delta_deg;        // geocentric declination
  double H_deg;            // observer local hour angle [0, 360), westward from south
  double xi_deg;           // equatorial horizontal parallax of the sun
  double delta_alpha_deg;  // parallax in right ascension
  double delta_prime_deg;  // topocentric declination
  double H_prime_deg;      // topocentric local hour angle
};

struct SunPosition {
  double julian_day;             // = detail.jd
  double zenith_deg;             // topocentric, refraction-corrected, [0, 180]
  double azimuth_deg;            // from north, eastward, [0, 360)
  double elevation_deg;          // 90 - zenith_deg, refraction-corrected
  double elevation_airless_deg;  // without refraction (SPA's e0)
  SpaIntermediate detail;

  // Unit vector toward the sun in the local NED frame (north, east, down):
  // [cos e cos A, cos e sin A, -sin e] with e = elevation_deg (refraction-corrected, i.e. where
  // a camera sees it) and A = azimuth_deg.
  Eigen::Vector3d dir_ned() const;
};

SunPosition compute_sun_position(double jd_ut, double delta_ut1_s, double delta_t_s,
                                 const SunObserver& obs, const Atmosphere& atm);

}  // namespace aotrack::flare
