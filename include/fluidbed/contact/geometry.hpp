// Contact geometry shared by every contact law: the pair (or particle–wall) geometry the
// engine builds for one touching contact, the force a law returns, and the normal response
// that the roles of a ContactModel hand to each other.
//
// Sign conventions (SPEC §5.4), used by every header in fluidbed/contact:
//   n      unit normal from particle i to particle j (wall: from the particle towards the wall);
//   delta  overlap R_i + R_j - |x_j - x_i| > 0 (wall: R_i - (x_i - p).n_wall);
//   v_ij = v_i - v_j + (R_i w_i + R_j w_j) x n, the velocity of i's contact point relative to
//          j's; d(delta)/dt = v_ij . n (> 0 while the particles approach);
//   the force on i is `force` (a repulsion points along -n), j receives -force;
//   torques tau_i = R_i n x F_t and tau_j = R_j n x F_t, F_t = ContactForce::tangential.
// Tested in tests/unit/contact/geometry_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <Eigen/Geometry>  // cross()
#include <cmath>

// Per-contact kernels (the roles' evaluate/force, ContactModel::evaluate, the tangential
// spring) carry this so that the engine's pair loop is one straight-line body: left to its
// heuristics GCC kept tangential_spring_force out of line, 37 % of the DEM step
// (docs/performance.md).
#ifndef FLUIDBED_ALWAYS_INLINE
#if defined(__GNUC__) || defined(__clang__)
#define FLUIDBED_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define FLUIDBED_ALWAYS_INLINE inline
#endif
#endif

namespace fluidbed::contact {

// Built by the engine's pair loop for one touching pair (i, j), or particle i and a wall.
struct PairGeometry {
  Vec3 normal = Vec3::UnitX();        // unit, from i to j (wall: from the particle to the wall)
  real overlap = 0.0;                 // delta > 0 [m]
  real effective_radius = 0.0;        // R* [m] (wall: R_i)
  real effective_mass = 0.0;          // m* [kg] (wall: m_i)
  Vec3 contact_velocity = Vec3::Zero();  // v_ij [m s^-1]
};

// Three reals in a plain struct. The engine's pair kernel evaluates several contacts at once
// (SIMD lanes), and GCC 12 vectorises loops over plain structs passed by value or reference,
// not over Eigen objects or local arrays passed by pointer.
struct Real3 {
  real v[3];
  FLUIDBED_ALWAYS_INLINE real& operator[](int a) { return v[a]; }
  FLUIDBED_ALWAYS_INLINE const real& operator[](int a) const { return v[a]; }
};

// PairGeometry in plain reals, for the pair kernel. Every role reads a geometry G through
// g.normal[a], g.contact_velocity[a] and the scalars, so it accepts either type.
struct PairLane {
  Real3 normal;              // unit, from i to j
  real overlap;              // delta > 0 [m]
  real effective_radius;     // R* [m]
  real effective_mass;       // m* [kg]
  Real3 contact_velocity;    // v_ij [m s^-1]
};

// ContactForce in plain reals (ContactModel::evaluate_lane).
struct LaneForce {
  Real3 force;       // on particle i [N]
  Real3 tangential;  // tangential part [N]
};

struct ContactForce {
  Vec3 force = Vec3::Zero();       // total contact force on particle i [N]; j receives -force
  Vec3 tangential = Vec3::Zero();  // tangential part of `force` [N]; tau_i = R_i n x tangential
};

// The force law of a normal role; a damping role is exact for one law only (SPEC §5.2-5.3),
// and ContactModel rejects a mismatched pair at compile time.
enum class NormalLaw { Linear, Hertz };

// What the normal role computes and the damping / tangential roles read. `force` is the
// scalar normal force, positive when repulsive (force on i = -force n); the damping role adds
// its dashpot to it before the tangential role caps F_t at mu |force|.
struct NormalResponse {
  real force = 0.0;             // F_n [N], > 0 repulsive, < 0 in the tensile phase of a dashpot
  real secant_stiffness = 0.0;  // F_elastic / delta [N m^-1]: k (Hooke), (4/3) E* sqrt(R* delta) (Hertz)
  real contact_radius = 0.0;    // Hertz contact radius a = sqrt(R* delta) [m]; 0 where not computed
};

// Kinematic state of one sphere, for building a pair geometry outside the engine (tests,
// examples, the collision rig). The engine reads its structure-of-arrays store directly.
struct SphereState {
  Vec3 position = Vec3::Zero();          // [m]
  Vec3 velocity = Vec3::Zero();          // [m s^-1]
  Vec3 angular_velocity = Vec3::Zero();  // [rad s^-1]
  real radius = 0.0;                     // [m]
  real mass = 0.0;                       // [kg]
};

// Relative normal speed d(delta)/dt = v_ij . n (> 0 approaching); G: PairGeometry or PairLane.
template <class G>
FLUIDBED_ALWAYS_INLINE real approach_speed(const G& g) {
  return g.contact_velocity[0] * g.normal[0] + g.contact_velocity[1] * g.normal[1] + g.contact_velocity[2] * g.normal[2];
}

// Tangential part of the contact velocity, v_t = v_ij - (v_ij . n) n.
template <class G>
FLUIDBED_ALWAYS_INLINE Real3 tangential_velocity_lane(const G& g) {
  const real vn = approach_speed(g);
  Real3 out;
  for (int a = 0; a < 3; ++a) out[a] = g.contact_velocity[a] - vn * g.normal[a];
  return out;
}
FLUIDBED_ALWAYS_INLINE Vec3 tangential_velocity(const PairGeometry& g) {
  const Real3 t = tangential_velocity_lane(g);
  return Vec3(t[0], t[1], t[2]);
}

// Fills `out` and returns true when spheres i and j overlap (SPEC §5: 1/R* = 1/R_i + 1/R_j,
// 1/m* = 1/m_i + 1/m_j). Coincident centres have no normal and abort.
inline bool pair_contact(const SphereState& i, const SphereState& j, PairGeometry& out) {
  const Vec3 separation = j.position - i.position;
  const real distance_squared = separation.squaredNorm();
  const real reach = i.radius + j.radius;
  if (distance_squared >= reach * reach) return false;
  const real distance = std::sqrt(distance_squared);
  if (!(distance > 0.0)) throw RunAborted(-1, "sphere pair", "centre distance", distance, "coincident centres");
  out.normal = separation * (1.0 / distance);  // as the engine's pair kernels
  out.overlap = reach - distance;
  out.effective_radius = i.radius * j.radius / reach;
  out.effective_mass = i.mass * j.mass / (i.mass + j.mass);
  out.contact_velocity =
      i.velocity - j.velocity + (i.radius * i.angular_velocity + j.radius * j.angular_velocity).cross(out.normal);
  return true;
}

}  // namespace fluidbed::contact
