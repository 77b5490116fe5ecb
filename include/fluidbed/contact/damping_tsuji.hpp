// Viscoelastic dashpot of Tsuji, Tanaka & Ishida (1992) for the Hertz normal force (SPEC §5.2):
//   F_d = alpha sqrt(m* k) delta^(1/4) d(delta)/dt = alpha sqrt(m* k_s) d(delta)/dt,
//   k = (4/3) E* sqrt(R*),  k_s = k sqrt(delta) = F_elastic / delta (NormalResponse::secant_stiffness),
//   alpha(e) = -sqrt(5) ln e / sqrt(pi^2 + ln^2 e)   (exact; Antypov & Elliott 2011).
// Units: m* [kg], k_s [N m^-1], d(delta)/dt [m s^-1], F_d [N]; F_d > 0 (repulsive) while the
// particles approach, so it opposes the approach and the separation alike.
// clamp_tensile: false (default) keeps the small attractive force near separation, which the
// exact alpha(e) needs; true clamps the total F_n >= 0 and gives the higher e of SPEC §5.2's
// "clamped" column (e.g. 0.550283 for e = 0.5).
// The same form with alpha = 2 zeta is DampingLinear; LIGGGHTS writes this one as
// gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 E* sqrt(R* delta) (identical forces).
// Tested in tests/unit/contact/damping_test.cpp and tests/physics/restitution_test.cpp,
// tests/physics/chung_ooi_test.cpp (Test 3).
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/particles/material.hpp>

#include <cmath>

namespace fluidbed::contact {

struct DampingTsuji {
  static constexpr bool enabled = true;
  static constexpr NormalLaw law = NormalLaw::Hertz;  // alpha(e) is exact for Hertz only

  struct Params {
    bool clamp_tensile = false;  // clamp the total normal force to F_n >= 0
    void validate() const {}
  };
  struct Coefficients {
    real alpha = 0.0;  // alpha(e) [-]
  };

  DampingTsuji() = default;
  explicit DampingTsuji(const Params& p) : params(p) { params.validate(); }

  Coefficients coefficients(const particles::PairMaterial& pair) const {
    return Coefficients{tsuji_alpha(pair.restitution)};
  }

  // Dashpot force F_d [N] (> 0 repulsive), added to the elastic normal force.
  template <class G>  // PairGeometry or PairLane
  FLUIDBED_ALWAYS_INLINE real force(const G& g, const NormalResponse& normal, const Coefficients& c) const {
    return c.alpha * std::sqrt(g.effective_mass * normal.secant_stiffness) * approach_speed(g);
  }

  Params params;
};

}  // namespace fluidbed::contact
