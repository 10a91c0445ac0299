#include "app/sun_report.h"

#include <cmath>

#include "core/angles.h"
#include "core/camera.h"
#include "core/rotation.h"
#include "core/time.h"
#include "flare/sun_in_camera.h"
#include "flare/sun_position.h"

namespace aotrack::app {

void add_attitude_options(CLI::App& cmd, SunQuery& q) {
  cmd.add_option("--roll", q.roll_deg, "Ownship roll [deg] (with --pitch, --yaw: flare line)")
      ->check(CLI::Range(-180.0, 180.0));
  cmd.add_option("--pitch", q.pitch_deg, "Ownship pitch [deg]")->check(CLI::Range(-90.0, 90.0));
  cmd.add_option("--yaw", q.yaw_deg, "Ownship true heading [deg]")
      ->check(CLI::Range(-360.0, 360.0));
  cmd.add_option("--width", q.width, "Image width [px]")
      ->check(CLI::Range(16, 65536))
      ->capture_default_str();
  cmd.add_option("--height", q.height, "Image height [px]")
      ->check(CLI::Range(16, 65536))
      ->capture_default_str();
  cmd.add_option("--hfov-deg", q.hfov_deg, "Horizontal field of view of an ideal pinhole [deg]")
      ->check(CLI::Range(1.0, 170.0))
      ->capture_default_str();
  cmd.add_option("--mount-roll", q.mount_roll_deg, "Camera mount roll vs body [deg]")
      ->capture_default_str();
  cmd.add_option("--mount-pitch", q.mount_pitch_deg, "Camera mount pitch vs body [deg]")
      ->capture_default_str();
  cmd.add_option("--mount-yaw", q.mount_yaw_deg, "Camera mount yaw vs body [deg]")
      ->capture_default_str();
}

namespace {

const char* side_name(core::LineSide s) {
  switch (s) {
    case core::LineSide::kPositive:
      return "positive";
    case core::LineSide::kNegative:
      return "negative";
    case core::LineSide::kCentre:
      break;
  }
  return "centre";
}

}  // namespace

core::Result<nlohmann::json> make_sun_report(const std::string& utc_iso, const SunQuery& q) {
  auto iso = core::parse_iso8601(utc_iso);
  if (!iso) return core::Error{"--utc: " + iso.error().message};
  if (iso->local.year < -2000 || iso->local.year > 6000) {
    return core::Error{"--utc: year " + std::to_string(iso->local.year) +
                       " outside the SPA's range -2000..6000"};
  }
  const int attitude_count = q.roll_deg.has_value() + q.pitch_deg.has_value() +
                             q.yaw_deg.has_value();
  if (attitude_count != 0 && attitude_count != 3) {
    return core::Error{"--roll, --pitch and --yaw: give all three or none"};
  }
  const double jd_ut = core::julian_day(iso->local) - iso->utc_offset_min / 1440.0;
  // Decimal year from the UTC civil date is close enough for Delta T (it changes ~1 s/yr).
  const double delta_t =
      q.delta_t_given ? q.delta_t_s : core::delta_t_espenak_meeus(core::decimal_year(iso->local));
  const flare::SunObserver obs{q.lat_deg, q.lon_deg, q.alt_m};
  flare::Atmosphere atm;
  atm.pressure_mbar = q.pressure_mbar;
  atm.temperature_c = q.temperature_c;
  const flare::SunPosition sun = flare::compute_sun_position(jd_ut, q.delta_ut1_s, delta_t, obs, atm);

  nlohmann::json j;
  j["julian_day"] = sun.julian_day;
  j["azimuth_deg"] = sun.azimuth_deg;
  j["zenith_deg"] = sun.zenith_deg;
  j["elevation_deg"] = sun.elevation_deg;
  j["elevation_airless_deg"] = sun.elevation_airless_deg;
  j["delta_t_s"] = delta_t;
  if (attitude_count == 3) {
    const core::Intrinsics k =
        core::Intrinsics::from_hfov(q.width, q.height, core::deg2rad(q.hfov_deg));
    const core::CameraModel cam(
        k, core::R_CB_from_mount(core::EulerZYX::from_deg(q.mount_roll_deg, q.mount_pitch_deg,
                                                          q.mount_yaw_deg)));
    const Eigen::Matrix3d R_BN =
        core::R_BN_from_euler(core::EulerZYX::from_deg(*q.roll_deg, *q.pitch_deg, *q.yaw_deg));
    const flare::SunInCamera s = flare::sun_in_camera(sun.dir_ned(), R_BN, cam);
    nlohmann::json f;
    f["alpha_deg"] = core::rad2deg(s.line.alpha_rad);
    f["sun_side"] = side_name(s.line.side);
    f["sun_behind_camera"] = s.line.behind;
    f["sun_in_fov"] = s.image.in_image;
    f["sun_off_axis_deg"] = core::rad2deg(s.off_axis_rad);
    if (!s.image.behind) f["sun_pixel"] = {s.image.pixel.x(), s.image.pixel.y()};
    f["principal_point"] = {k.cx, k.cy};
    f["image_size"] = {k.width, k.height};
    j["flare_line"] = f;
  }
  return j;
}

}  // namespace aotrack::app
