#pragma once
// The sun report shared by `aotrack sun` and `aotrack demo`: SPA position as JSON and, when an
// attitude is given, the flare line predicted in a camera.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/result.h"

namespace aotrack::app {

struct SunQuery {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;
  double pressure_mbar = 1013.25;
  double temperature_c = 15.0;
  double delta_t_s = 0.0;  // used when delta_t_given
  bool delta_t_given = false;
  double delta_ut1_s = 0.0;
  // Attitude and camera: all three angles or none.
  std::optional<double> roll_deg, pitch_deg, yaw_deg;
  int width = 3296;
  int height = 2472;
  double hfov_deg = 60.0;
  double mount_roll_deg = 0.0, mount_pitch_deg = 0.0, mount_yaw_deg = 0.0;
};

void add_attitude_options(CLI::App& cmd, SunQuery& q);

// Errors name the argument (e.g. "--utc: ...").
core::Result<nlohmann::json> make_sun_report(const std::string& utc_iso, const SunQuery& q);

}  // namespace aotrack::app
