// The incremental tangential spring-dashpot with a Coulomb limit that both tangential roles
// share (SPEC §5.4); they differ only in the stiffness k_t and dashpot eta_t they pass in.
//   xi <- R(xi) + v_t dt          R: rotate into the current tangent plane, keep |xi|
//   F_t = -k_t xi - eta_t v_t     (force on i, opposing i's tangential motion relative to j)
//   if |F_t| > mu |F_n|:  F_t <- mu |F_n| F_t / |F_t|,  xi <- -(F_t + eta_t v_t) / k_t
// so that after a slip the stored spring reproduces the capped force exactly. (SPEC §5.4
// writes the reset with t_hat = -F_t/|F_t|; the reset above is the self-consistent form.)
// Units: xi [m], v_t [m s^-1], k_t [N m^-1], eta_t [N s m^-1], F [N], dt [s].
// The history is updated once per call: evaluate each contact exactly once per time step.
// Tested in tests/unit/contact/tangential_test.cpp (rotation, cap, reset).
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fluidbed::contact {

// xi rotated into the plane normal to the unit vector n with its magnitude kept. Zero when
// the projection vanishes (xi zero, or parallel to n: only a 90-degree turn of n in one step).
FLUIDBED_ALWAYS_INLINE Vec3 rotate_into_tangent_plane(const Vec3& xi, const Vec3& n) {
  const Vec3 projected = xi - xi.dot(n) * n;
  const real projected_squared = projected.squaredNorm();
  const real scale = projected_squared > 0.0 ? std::sqrt(xi.squaredNorm() / projected_squared) : 0.0;
  return scale * projected;
}

// The inputs of one tangential spring update.
struct TangentialSpring {
  Vec3 normal;             // n (unit)
  Vec3 velocity;           // v_t, tangential contact velocity [m s^-1]
  real stiffness = 0.0;    // k_t > 0 [N m^-1]
  real damping = 0.0;      // eta_t >= 0 [N s m^-1]
  real force_limit = 0.0;  // mu |F_n| [N]
};

// Advances the stored displacement xi (updated in place) and returns F_t on particle i; n is
// any type indexed n[0..2] (Vec3, Real3).
// Branch-free (contacts switch between sticking and sliding unpredictably, and the engine
// evaluates several contacts at once in SIMD lanes): with s = min(1, mu|F_n| / |F_trial|),
// F_t = s F_trial and the reset xi <- -(F_t + eta_t v_t)/k_t equals
// s xi + (s - 1) (eta_t/k_t) v_t. A sticking contact has s = 1 exactly and keeps F_trial and
// xi unrounded (the sliding expressions are selected away, not multiplied by 1 and 0).
template <class N>
FLUIDBED_ALWAYS_INLINE Real3 tangential_spring_step(const N& n, const Real3& velocity, real stiffness, real damping,
                                                    real force_limit, Real3& xi, real dt) {
  // xi rotated into the current tangent plane (as rotate_into_tangent_plane), then advanced.
  const real along = xi[0] * n[0] + xi[1] * n[1] + xi[2] * n[2];
  Real3 projected;
  for (int a = 0; a < 3; ++a) projected[a] = xi[a] - along * n[a];
  const real projected_squared = projected[0] * projected[0] + projected[1] * projected[1] + projected[2] * projected[2];
  const real xi_squared = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
  const bool turn = projected_squared > 0.0;
  const real turn_scale = std::sqrt(xi_squared / (turn ? projected_squared : real(1)));
  const real rotation = turn ? turn_scale : real(0);
  Real3 advanced, trial;
  for (int a = 0; a < 3; ++a) advanced[a] = rotation * projected[a] + dt * velocity[a];
  for (int a = 0; a < 3; ++a) trial[a] = -stiffness * advanced[a] - damping * velocity[a];
  const real trial_squared = trial[0] * trial[0] + trial[1] * trial[1] + trial[2] * trial[2];
  const real root = std::sqrt(trial_squared);
  const real magnitude = root < std::numeric_limits<real>::min() ? std::numeric_limits<real>::min() : root;  // std::max
  const real ratio = force_limit / magnitude;
  const bool slides = ratio < real(1);
  const real scale = slides ? ratio : real(1);
  // A contact whose overlap rounds to 0 has k_t = eta_t = mu|F_n| = 0: it "slides" with s = 0,
  // and the reset must give xi = 0, not 0/0 (tests/physics/stability_hard_cases_test.cpp).
  const real reset = (scale - 1.0) * damping / (slides && stiffness > real(0) ? stiffness : real(1));
  Real3 out;
  for (int a = 0; a < 3; ++a) {
    xi[a] = slides ? scale * advanced[a] + reset * velocity[a] : advanced[a];
    out[a] = slides ? scale * trial[a] : trial[a];
  }
  return out;
}

// Vec3 form of tangential_spring_step on the 3 reals at `history`.
FLUIDBED_ALWAYS_INLINE Vec3 tangential_spring_force(const TangentialSpring& s, real* history, real dt) {
  Real3 xi{{history[0], history[1], history[2]}};
  const Real3 velocity{{s.velocity[0], s.velocity[1], s.velocity[2]}};
  const Real3 f = tangential_spring_step(s.normal, velocity, s.stiffness, s.damping, s.force_limit, xi, dt);
  for (int a = 0; a < 3; ++a) history[a] = xi[a];
  return Vec3(f[0], f[1], f[2]);
}

}  // namespace fluidbed::contact
