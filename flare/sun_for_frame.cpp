#include "flare/sun_for_frame.h"

namespace aotrack::flare {

SunInCamera sun_for_frame(core::UtcNs t, const SunObserver& obs, const Eigen::Matrix3d& R_BN,
                          const core::CameraModel& camera, double delta_ut1_s,
                          const Atmosphere& atm) {
  const double jd = core::julian_day(t);
  const double delta_t = core::delta_t_espenak_meeus(core::decimal_year(core::civil_from_utc(t)));
  const SunPosition sun = compute_sun_position(jd, delta_ut1_s, delta_t, obs, atm);
  return sun_in_camera(sun.dir_ned(), R_BN, camera);
}

}  // namespace aotrack::flare
