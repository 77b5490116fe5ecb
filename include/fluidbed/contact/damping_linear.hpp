// Linear dashpot of the linear spring-dashpot (LSD) contact (SPEC §5.3):
//   F_d = c d(delta)/dt,   c = 2 zeta sqrt(m* k),   zeta(e) = -ln e / sqrt(pi^2 + ln^2 e)  (exact).
// Units: k [N m^-1] (NormalResponse::secant_stiffness of NormalHooke), m* [kg], F_d [N];
// F_d > 0 (repulsive) while the particles approach.
// clamp_tensile: false (default) keeps the attractive force near separation (e exact);
// true clamps the total F_n >= 0 (SPEC §5.3 "clamped" column: e = 0.550283 for 0.5).
// Tested in tests/unit/contact/damping_test.cpp and tests/physics/restitution_test.cpp.
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/particles/material.hpp>

#include <cmath>

namespace fluidbed::contact {

struct DampingLinear {
  static constexpr bool enabled = true;
  static constexpr NormalLaw law = NormalLaw::Linear;  // zeta(e) is exact for a linear spring only

  struct Params {
    bool clamp_tensile = false;  // clamp the total normal force to F_n >= 0
    void validate() const {}
  };
  struct Coefficients {
    real two_zeta = 0.0;  // 2 zeta(e) [-]
  };

  DampingLinear() = default;
  explicit DampingLinear(const Params& p) : params(p) { params.validate(); }

  Coefficients coefficients(const particles::PairMaterial& pair) const {
    return Coefficients{2.0 * damping_ratio_from_restitution(pair.restitution)};
  }

  template <class G>  // PairGeometry or PairLane
  FLUIDBED_ALWAYS_INLINE real force(const G& g, const NormalResponse& normal, const Coefficients& c) const {
    return c.two_zeta * std::sqrt(g.effective_mass * normal.secant_stiffness) * approach_speed(g);
  }

  Params params;
};

}  // namespace fluidbed::contact
