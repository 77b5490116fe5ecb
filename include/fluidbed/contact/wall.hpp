// Sphere–plane contact geometry for rigid, immovable plane walls, and the six walls of an
// axis-aligned box. The wall is the pair partner j with R_j, m_j, E_j -> inf (SPEC §5), so
//   n = -n_wall (from the particle towards the wall),  delta = R - (x - p) . n_wall > 0,
//   R* = R,  m* = m,  v_ij = v + R w x n   (geometry.hpp conventions).
// Use particles::mix_with_rigid_wall(material) for the pair's E*, G*, e, mu.
// Tested in tests/unit/contact/wall_test.cpp and tests/physics/chung_ooi_test.cpp (Tests 2-4).
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/core/error.hpp>

#include <array>
#include <cmath>
#include <string>

namespace fluidbed::contact {

struct PlaneWall {
  Vec3 point = Vec3::Zero();       // any point of the plane [m]
  Vec3 normal = Vec3::UnitZ();     // unit normal pointing INTO the domain [-]
};

// Signed distance of x from the wall plane, > 0 on the domain side [m].
inline real wall_distance(const PlaneWall& wall, const Vec3& x) { return (x - wall.point).dot(wall.normal); }

// Fills `out` and returns true when the sphere (centre x, velocity v, angular velocity omega,
// radius, mass) overlaps the wall. A sphere whose centre lies behind the plane still gets
// overlap R - distance (> R): the wall is a half-space, not a sheet.
inline bool wall_contact(const PlaneWall& wall, const Vec3& x, const Vec3& v, const Vec3& omega, real radius,
                         real mass, PairGeometry& out) {
  const real overlap = radius - wall_distance(wall, x);
  if (!(overlap > 0.0)) return false;
  out.normal = -wall.normal;
  out.overlap = overlap;
  out.effective_radius = radius;
  out.effective_mass = mass;
  out.contact_velocity = v + radius * omega.cross(out.normal);
  return true;
}

// The six inward-facing walls of the box [lower, upper]: -x, +x, -y, +y, -z, +z faces in order.
inline std::array<PlaneWall, 6> box_walls(const Vec3& lower, const Vec3& upper) {
  static const char* const axis_name[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    require_finite(std::string("box lower.") + axis_name[a], lower[a]);
    require_finite(std::string("box upper.") + axis_name[a], upper[a]);
    if (!(upper[a] > lower[a]))
      throw InvalidParameter(std::string("box upper.") + axis_name[a], upper[a],
                             "(" + std::to_string(lower[a]) + ", inf), above box lower." + axis_name[a]);
  }
  std::array<PlaneWall, 6> walls;
  for (int a = 0; a < 3; ++a) {
    walls[2 * a].point = lower;
    walls[2 * a].normal = Vec3::Unit(a);
    walls[2 * a + 1].point = upper;
    walls[2 * a + 1].normal = -Vec3::Unit(a);
  }
  return walls;
}

}  // namespace fluidbed::contact
