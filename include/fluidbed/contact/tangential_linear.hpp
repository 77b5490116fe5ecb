// Linear tangential spring-dashpot with the Coulomb limit, the tangential partner of the
// linear spring-dashpot normal force (Cundall & Strack 1979; SPEC §5.4 for the history):
//   k_t = r k_s  (r = stiffness_ratio, k_s the normal secant stiffness: k for NormalHooke)
//   eta_t = 2 zeta(e) sqrt(m* k_t)   (the normal LSD dashpot's form; 0 when dashpot = false)
//   F_t = -k_t xi - eta_t v_t,  |F_t| <= mu |F_n|, xi rotated into the tangent plane each step.
// r = 2/7 (default) gives a sphere on a wall the same tangential and normal oscillation
// periods (tangential mass (2/7) m). Units: k [N m^-1], eta_t [N s m^-1], F_t [N] on i.
// Tested in tests/unit/contact/tangential_test.cpp.
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/contact/tangential_spring.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>

#include <cmath>

namespace fluidbed::contact {

struct TangentialLinear {
  static constexpr bool enabled = true;
  static constexpr int history_size = 3;  // xi [m]
  static constexpr bool needs_contact_radius = false;

  struct Params {
    real stiffness_ratio = 2.0 / 7.0;  // k_t / k_n [-]
    bool dashpot = true;               // eta_t = 2 zeta(e) sqrt(m* k_t), else 0
    void validate() const { require_positive("TangentialLinear.stiffness_ratio", stiffness_ratio); }
  };
  struct Coefficients {
    real stiffness_ratio = 0.0;  // k_t / k_s [-]
    real dashpot_factor = 0.0;   // eta_t / sqrt(m* k_s) = 2 zeta sqrt(r) [-]
    real friction = 0.0;         // mu [-]
  };

  TangentialLinear() = default;
  explicit TangentialLinear(const Params& p) : params(p) { params.validate(); }

  Coefficients coefficients(const particles::PairMaterial& pair) const {
    params.validate();
    require_non_negative("pair friction", pair.friction);
    Coefficients c;
    c.stiffness_ratio = params.stiffness_ratio;
    c.dashpot_factor =
        params.dashpot ? 2.0 * damping_ratio_from_restitution(pair.restitution) * std::sqrt(params.stiffness_ratio) : 0.0;
    c.friction = pair.friction;
    return c;
  }

  FLUIDBED_ALWAYS_INLINE Vec3 force(const PairGeometry& g, const NormalResponse& normal, const Coefficients& c, real* history,
             real dt) const {
    Real3 xi{{history[0], history[1], history[2]}};
    const Real3 f = force_lane(g, normal, c, xi, dt);
    for (int a = 0; a < 3; ++a) history[a] = xi[a];
    return Vec3(f[0], f[1], f[2]);
  }
  // The same on plain reals (G: PairGeometry or PairLane); xi is the history, updated.
  template <class G>
  FLUIDBED_ALWAYS_INLINE Real3 force_lane(const G& g, const NormalResponse& normal, const Coefficients& c, Real3& xi,
                                          real dt) const {
    const Real3 velocity = tangential_velocity_lane(g);
    const real stiffness = c.stiffness_ratio * normal.secant_stiffness;
    const real damping = c.dashpot_factor * std::sqrt(g.effective_mass * normal.secant_stiffness);
    // std::fabs, a builtin: std::abs is not inlined into the pair kernel, whose optimize
    // options differ (scene/pair_kernel.hpp), and the call would keep it from vectorising.
    const real force_limit = c.friction * std::fabs(normal.force);
    return tangential_spring_step(g.normal, velocity, stiffness, damping, force_limit, xi, dt);
  }

  Params params;
};

}  // namespace fluidbed::contact
