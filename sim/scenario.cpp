#include "sim/scenario.h"

#include "core/angles.h"

namespace aotrack::sim {

std::vector<core::CameraSpec> nose_pod_cameras() {
  std::vector<core::CameraSpec> cams;
  for (int side : {-1, 1}) {
    core::CameraSpec c;
    c.id = side < 0 ? "left" : "right";
    c.description = side < 0 ? "nose pod forward-left, 8 MP, 60 deg HFOV"
                             : "nose pod forward-right, 8 MP, 60 deg HFOV";
    c.intrinsics = core::Intrinsics::from_hfov(3296, 2472, core::deg2rad(60.0));
    c.mount = core::EulerZYX::from_deg(0.0, -3.0, 25.0 * side);
    cams.push_back(c);
  }
  return cams;
}

std::vector<GhostSpec> default_ghosts() {
  // Sizes and strengths chosen after the real AOT frames: a few small bright polygons that look
  // like an aircraft, some larger faint disks, both sides of the principal point.
  using core::deg2rad;
  return {
      {0.78, 0.0045, 6, deg2rad(10.0), 0.30, 0.2},
      {0.52, 0.0110, 6, deg2rad(10.0), 0.07, 0.4},
      {0.31, 0.0035, 0, 0.0, 0.35, 0.0},
      {-0.12, 0.0075, 6, deg2rad(10.0), 0.10, 0.3},
      {-0.33, 0.0200, 6, deg2rad(10.0), 0.035, 0.5},
      {-0.58, 0.0050, 0, 0.0, 0.25, 0.1},
      {-0.86, 0.0350, 6, deg2rad(10.0), 0.020, 0.6},
      {-1.18, 0.0140, 6, deg2rad(10.0), 0.06, 0.3},
  };
}

std::filesystem::path resolve_scenario_path(const Scenario& s, const std::filesystem::path& p) {
  if (p.empty() || p.is_absolute()) return p;
  return s.source_file.parent_path() / p;
}

}  // namespace aotrack::sim
