// Mindlin–Deresiewicz no-slip tangential stiffness as simplified by Tsuji, Tanaka & Ishida
// (1992), with a tangential dashpot and the Coulomb limit (SPEC §5.4):
//   k_t = 8 G* sqrt(R* delta) = 8 G* a                 (a: Hertz contact radius)
//   F_t = -k_t xi - eta_t v_t,  xi = Int v_t dt (rotated into the tangent plane each step)
//   |F_t| <= mu |F_n|, F_n the total normal force (elastic + dashpot), reset of xi on slip
// Tangential dashpot, from the pair's restitution e:
//   Tsuji (default): eta_t = alpha(e) sqrt(m* k_t), the normal dashpot's form with k_t
//                    (Tsuji et al. 1992; alpha(e) of SPEC §5.2);
//   Liggghts:        eta_t = 2 sqrt(5/6) beta(e) sqrt(m* k_t) = sqrt(2/3) alpha(e) sqrt(m* k_t);
//   None:            eta_t = 0.
// Units: G* [Pa], R* and delta [m], m* [kg], k_t [N m^-1], eta_t [N s m^-1], F_t [N] on i.
// Tangential force is linear in xi: no Mindlin–Deresiewicz loading-history hysteresis.
// Tested in tests/unit/contact/tangential_test.cpp and tests/physics/chung_ooi_test.cpp (Test 4).
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/contact/tangential_spring.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>

#include <cmath>

namespace fluidbed::contact {

enum class TangentialDashpot { None, Tsuji, Liggghts };

struct TangentialMindlin {
  static constexpr bool enabled = true;
  static constexpr int history_size = 3;  // xi [m]
  static constexpr bool needs_contact_radius = true;

  struct Params {
    TangentialDashpot dashpot = TangentialDashpot::Tsuji;
    void validate() const {
      if (dashpot != TangentialDashpot::None && dashpot != TangentialDashpot::Tsuji &&
          dashpot != TangentialDashpot::Liggghts)
        throw InvalidParameter("TangentialMindlin.dashpot", static_cast<double>(dashpot), "None, Tsuji or Liggghts");
    }
  };
  struct Coefficients {
    real shear_factor = 0.0;    // 8 G* [Pa]
    real dashpot_factor = 0.0;  // c_t sqrt(8 G*) = eta_t / sqrt(m* a) [Pa^(1/2)]
    real friction = 0.0;        // mu [-]
  };

  TangentialMindlin() = default;
  explicit TangentialMindlin(const Params& p) : params(p) { params.validate(); }

  Coefficients coefficients(const particles::PairMaterial& pair) const {
    require_positive("pair effective_shear_modulus", pair.effective_shear_modulus);
    require_non_negative("pair friction", pair.friction);
    const real alpha = tsuji_alpha(pair.restitution);
    const real dashpot_scale = params.dashpot == TangentialDashpot::Tsuji      ? alpha
                               : params.dashpot == TangentialDashpot::Liggghts ? std::sqrt(2.0 / 3.0) * alpha
                                                                               : 0.0;
    Coefficients c;
    c.shear_factor = 8.0 * pair.effective_shear_modulus;
    c.dashpot_factor = dashpot_scale * std::sqrt(c.shear_factor);
    c.friction = pair.friction;
    return c;
  }

  // F_t on particle i; `normal.contact_radius` must hold sqrt(R* delta).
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
    const real stiffness = c.shear_factor * normal.contact_radius;
    const real damping = c.dashpot_factor * std::sqrt(g.effective_mass * normal.contact_radius);
    // std::fabs, a builtin: std::abs is not inlined into the pair kernel, whose optimize
    // options differ (scene/pair_kernel.hpp), and the call would keep it from vectorising.
    const real force_limit = c.friction * std::fabs(normal.force);
    return tangential_spring_step(g.normal, velocity, stiffness, damping, force_limit, xi, dt);
  }

  Params params;
};

}  // namespace fluidbed::contact
