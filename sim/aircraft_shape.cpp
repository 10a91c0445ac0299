#include "sim/aircraft_shape.h"

namespace aotrack::sim {
namespace {

using V = Eigen::Vector3d;

// A flat surface spanning y in [y0, y1] at height z, leading edge at x_le, chord c (tapered by
// `taper` at y1), plus a capsule along its quarter chord for its thickness.
void add_surface(AircraftShape& s, double x_le, double c, double y0, double y1, double z,
                 double taper, double thickness) {
  const double c1 = c * taper;
  s.plates.push_back(
      Plate{{V(x_le, y0, z), V(x_le, y1, z), V(x_le - c1, y1, z), V(x_le - c, y0, z)}});
  s.capsules.push_back(
      Capsule{V(x_le - 0.3 * c, y0, z), V(x_le - 0.3 * c1, y1, z), 0.5 * thickness});
}

// A vertical fin from z0 up to z1 (z down: z1 < z0) at the tail.
void add_fin(AircraftShape& s, double x_le, double c, double z0, double z1, double thickness) {
  s.plates.push_back(
      Plate{{V(x_le, 0, z0), V(x_le - 0.5 * c, 0, z1), V(x_le - c, 0, z1), V(x_le - c, 0, z0)}});
  s.capsules.push_back(
      Capsule{V(x_le - 0.4 * c, 0, z0), V(x_le - 0.7 * c, 0, z1), 0.5 * thickness});
}

double plate_area(const Plate& p) {
  return 0.5 * ((p.v[1] - p.v[0]).cross(p.v[2] - p.v[0]).norm() +
                (p.v[2] - p.v[0]).cross(p.v[3] - p.v[0]).norm());
}

}  // namespace

AircraftShape make_aircraft_shape(Intruder::Shape shape, double b) {
  AircraftShape s;
  const double h = 0.5 * b;
  switch (shape) {
    case Intruder::Shape::kLowWing:
    case Intruder::Shape::kHighWing: {
      const double len = 0.75 * b;
      const double r = 0.055 * b;
      const double wz = shape == Intruder::Shape::kLowWing ? 0.6 * r : -0.9 * r;
      s.capsules.push_back(Capsule{V(0.5 * len, 0, 0), V(-0.5 * len, 0, -0.2 * r), r});
      s.capsules.push_back(Capsule{V(-0.2 * len, 0, 0), V(-0.5 * len, 0, -0.2 * r), 0.6 * r});
      for (int side : {-1, 1}) {
        add_surface(s, 0.12 * len, 0.14 * b, 0.0, side * h, wz, 0.7, 0.018 * b);
        add_surface(s, -0.36 * len, 0.07 * b, 0.0, side * 0.17 * b, -0.2 * r, 0.7, 0.01 * b);
      }
      add_fin(s, -0.36 * len, 0.1 * b, -0.5 * r, -0.5 * r - 0.14 * b, 0.01 * b);
      break;
    }
    case Intruder::Shape::kGlider: {
      const double len = 0.45 * b;
      const double r = 0.028 * b;
      s.capsules.push_back(Capsule{V(0.5 * len, 0, 0), V(0.1 * len, 0, 0), r});
      s.capsules.push_back(Capsule{V(0.1 * len, 0, 0), V(-0.5 * len, 0, -0.3 * r), 0.45 * r});
      for (int side : {-1, 1}) {
        add_surface(s, 0.22 * len, 0.065 * b, 0.0, side * h, -0.6 * r, 0.45, 0.01 * b);
        add_surface(s, -0.42 * len, 0.035 * b, 0.0, side * 0.08 * b, -0.3 * r - 0.07 * b, 0.7,
                    0.006 * b);
      }
      add_fin(s, -0.4 * len, 0.06 * b, -0.3 * r, -0.3 * r - 0.07 * b, 0.006 * b);
      break;
    }
  }
  // Area-weighted centroid (capsules by their side area 2 r L + pi r^2) to the origin.
  V c = V::Zero();
  double a = 0.0;
  for (const Capsule& k : s.capsules) {
    const double w = 2.0 * k.radius * (k.b - k.a).norm() + 3.14159 * k.radius * k.radius;
    c += w * 0.5 * (k.a + k.b);
    a += w;
  }
  for (const Plate& p : s.plates) {
    const double w = plate_area(p);
    c += w * 0.25 * (p.v[0] + p.v[1] + p.v[2] + p.v[3]);
    a += w;
  }
  c /= a;
  for (Capsule& k : s.capsules) {
    k.a -= c;
    k.b -= c;
  }
  for (Plate& p : s.plates) {
    for (V& v : p.v) v -= c;
  }
  return s;
}

}  // namespace aotrack::sim
