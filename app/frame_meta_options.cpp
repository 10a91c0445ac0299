#include "app/frame_meta_options.h"

#include <array>

#include "core/rotation.h"

namespace aotrack::app {

void add_frame_meta_options(CLI::App* cmd, FrameMetaOptions& o) {
  cmd->add_option("--utc", o.utc, "Frame time, ISO-8601 with zone (with the other meta options)");
  cmd->add_option("--lat", o.lat_deg, "Latitude [deg], WGS84")->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--lon", o.lon_deg, "Longitude [deg], east positive")
      ->check(CLI::Range(-180.0, 180.0));
  cmd->add_option("--alt", o.alt_m, "Altitude above the ellipsoid [m]")
      ->check(CLI::Range(-1000.0, 100000.0));
  cmd->add_option("--roll", o.roll_deg, "Ownship roll [deg]")->check(CLI::Range(-180.0, 180.0));
  cmd->add_option("--pitch", o.pitch_deg, "Ownship pitch [deg]")->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--yaw", o.yaw_deg, "Ownship true heading [deg]")
      ->check(CLI::Range(-360.0, 360.0));
}

core::Result<std::optional<FrameMeta>> parse_frame_meta(const CLI::App& cmd,
                                                        const FrameMetaOptions& o) {
  const std::array<const char*, 7> names = {"--utc",  "--lat",   "--lon", "--alt",
                                            "--roll", "--pitch", "--yaw"};
  int given = 0;
  for (const char* n : names) given += cmd.count(n) > 0 ? 1 : 0;
  if (given == 0) return std::optional<FrameMeta>{};
  if (given != 7) {
    return core::Error{"--utc --lat --lon --alt --roll --pitch --yaw: give all or none"};
  }
  auto t = core::parse_utc(o.utc);
  if (!t) return core::Error{"--utc: " + t.error().message};
  FrameMeta m;
  m.utc = *t;
  m.lat_deg = *o.lat_deg;
  m.lon_deg = *o.lon_deg;
  m.alt_m = *o.alt_m;
  m.position = core::Geodetic::from_deg(m.lat_deg, m.lon_deg, m.alt_m);
  m.R_BN = core::R_BN_from_euler(core::EulerZYX::from_deg(*o.roll_deg, *o.pitch_deg, *o.yaw_deg));
  return std::optional<FrameMeta>{m};
}

}  // namespace aotrack::app
