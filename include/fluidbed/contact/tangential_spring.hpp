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

// Advances the stored displacement xi (3 reals at `history`) and returns F_t on particle i.
// Branch-free (contacts switch between sticking and sliding unpredictably): with
// s = min(1, mu|F_n| / |F_trial|), F_t = s F_trial and the reset xi <- -(F_t + eta_t v_t)/k_t
// equals s xi + (s - 1) (eta_t/k_t) v_t, which leaves a sticking contact's xi unchanged.
// One shortcut: well inside the Coulomb cone (|F_trial|^2 < (1 - 1e-9) (mu|F_n|)^2, most
// contacts of a resting bed) s is exactly 1, so its sqrt and two divisions are skipped; the
// margin is far wider than the rounding of either test, so both paths give the same bits.
FLUIDBED_ALWAYS_INLINE Vec3 tangential_spring_force(const TangentialSpring& s, real* history, real dt) {
  Eigen::Map<Vec3> stored(history);
  const Vec3 xi = rotate_into_tangent_plane(stored, s.normal) + dt * s.velocity;
  const Vec3 trial = -s.stiffness * xi - s.damping * s.velocity;
  const real trial_squared = trial.squaredNorm();
  if (trial_squared < (1.0 - 1e-9) * (s.force_limit * s.force_limit)) {
    stored = xi;
    return trial;
  }
  const real magnitude = std::max(std::sqrt(trial_squared), std::numeric_limits<real>::min());
  const real scale = std::min(real(1), s.force_limit / magnitude);
  stored = scale * xi + ((scale - 1.0) * s.damping / s.stiffness) * s.velocity;
  return scale * trial;
}

}  // namespace fluidbed::contact
