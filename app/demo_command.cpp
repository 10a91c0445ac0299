// `aotrack demo`: the main job on a built-in default. Until the daemon exists, it prints the sun
// position and the predicted flare line for an example flight moment: the real G1000 flight
// from Buochs to Lausanne (../shared/data/flight_logs), sun nearly ahead.
#include <iostream>

#include "app/command.h"
#include "app/sun_report.h"

namespace aotrack::app {

CommandAction add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "Print the sun and the predicted flare line for a built-in flight moment");
  return [cmd]() {
    // SR22T over the Swiss Plateau, 2022-08-25 14:45 UTC, heading west-south-west at 7500 ft,
    // seen by the forward camera of a 3296x2472 nose pod with a 60 deg field of view.
    const std::string utc = "2022-08-25T14:45:00Z";
    SunQuery q;
    q.lat_deg = 46.95;
    q.lon_deg = 7.45;
    q.alt_m = 2286.0;
    q.roll_deg = 3.0;
    q.pitch_deg = 2.0;
    q.yaw_deg = 245.0;
    auto report = make_sun_report(utc, q);
    if (!report) return usage_error(cmd->get_name(), report.error().message);
    nlohmann::json out;
    out["example"] = {{"utc", utc},
                      {"lat_deg", q.lat_deg},
                      {"lon_deg", q.lon_deg},
                      {"alt_m", q.alt_m},
                      {"roll_deg", *q.roll_deg},
                      {"pitch_deg", *q.pitch_deg},
                      {"yaw_deg", *q.yaw_deg}};
    out["sun"] = *report;
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  };
}

}  // namespace aotrack::app
