#pragma once
// A fuselage-and-wings silhouette model of an aircraft in its body frame (x forward, y right,
// z down) [m]: capsules (fuselage, thickness of the lifting surfaces) and flat convex
// quadrilaterals (wings, tail planes, fin). The pieces are shifted so that their area-weighted
// centroid is the origin, the point whose projection the truth reports.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "sim/scenario.h"

namespace aotrack::sim {

struct Capsule {
  Eigen::Vector3d a, b;  // axis end points
  double radius = 0.0;
};

struct Plate {
  std::array<Eigen::Vector3d, 4> v;  // convex, in order around the outline
};

struct AircraftShape {
  std::vector<Capsule> capsules;
  std::vector<Plate> plates;
};

AircraftShape make_aircraft_shape(Intruder::Shape shape, double wingspan_m);

}  // namespace aotrack::sim
