// `aotrack sun`: the sun's topocentric position (NREL SPA) for a time and place, and, given an
// attitude, the flare line it predicts in a camera.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/command.h"
#include "app/sun_report.h"

namespace aotrack::app {

CommandAction add_sun_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("sun", "Sun position (NREL SPA) and the flare line it predicts");
  auto o = std::make_shared<SunQuery>();
  auto utc = std::make_shared<std::string>();
  cmd->add_option("--utc", *utc,
                  "Instant, ISO-8601 with zone, e.g. 2003-10-17T19:30:30Z or "
                  "2003-10-17T12:30:30-07:00; years -2000..6000")
      ->required();
  cmd->add_option("--lat", o->lat_deg, "Latitude [deg], WGS84, north positive")
      ->required()
      ->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--lon", o->lon_deg, "Longitude [deg], east positive")
      ->required()
      ->check(CLI::Range(-180.0, 180.0));
  cmd->add_option("--alt", o->alt_m, "Observer elevation [m]")
      ->required()
      ->check(CLI::Range(-1000.0, 100000.0));
  cmd->add_option("--pressure", o->pressure_mbar, "Mean pressure for refraction [mbar]")
      ->check(CLI::Range(0.0, 1200.0))
      ->capture_default_str();
  cmd->add_option("--temp", o->temperature_c, "Mean temperature for refraction [degC]")
      ->check(CLI::Range(-100.0, 70.0))
      ->capture_default_str();
  auto* dt = cmd->add_option("--delta-t", o->delta_t_s,
                             "TT - UT1 [s]; default from the Espenak-Meeus polynomial")
                 ->check(CLI::Range(-100000.0, 1000000.0));
  cmd->add_option("--delta-ut1", o->delta_ut1_s, "UT1 - UTC [s]")
      ->check(CLI::Range(-1.0, 1.0))
      ->capture_default_str();
  add_attitude_options(*cmd, *o);
  return [cmd, o, utc, dt]() {
    o->delta_t_given = dt->count() > 0;
    auto report = make_sun_report(*utc, *o);
    if (!report) return usage_error(cmd->get_name(), report.error().message);
    std::cout << report->dump(2) << '\n';
    return kExitOk;
  };
}

}  // namespace aotrack::app
