// Linear (Hooke) elastic normal force and the analytic linear spring-dashpot impact (SPEC §5.3):
//   F_n = k delta                                             (Cundall & Strack 1979)
//   omega0 = sqrt(k / m*),  t_c = pi / (omega0 sqrt(1 - zeta^2)),  delta_max = v / omega0 (zeta = 0)
// Units: k [N m^-1] (one value for every material pair), delta [m], F [N] (> 0 repulsive).
// Tested in tests/unit/contact/normal_test.cpp and tests/physics/restitution_test.cpp.
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>

#include <cmath>

namespace fluidbed::contact {

// Contact duration of the linear spring-dashpot with restitution e (e = 1: elastic,
// pi sqrt(m*/k)); independent of the impact speed. Ends where the overlap returns to zero.
inline real linear_contact_time(real stiffness, real effective_mass, real restitution = 1.0) {
  require_positive("stiffness", stiffness);
  require_positive("effective mass", effective_mass);
  const real zeta = damping_ratio_from_restitution(restitution);
  return pi * std::sqrt(effective_mass / stiffness) / std::sqrt(1.0 - zeta * zeta);
}
// Largest overlap of an undamped linear impact at normal approach speed `speed`.
inline real linear_max_overlap(real stiffness, real effective_mass, real speed) {
  return speed * std::sqrt(effective_mass / stiffness);
}

struct NormalHooke {
  static constexpr bool enabled = true;
  static constexpr NormalLaw law = NormalLaw::Linear;
  static constexpr bool computes_contact_radius = false;

  struct Params {
    real stiffness = 0.0;  // k [N m^-1]; must be set (> 0)
    void validate() const { require_positive("NormalHooke.stiffness", stiffness); }
  };
  struct Coefficients {
    real stiffness = 0.0;  // k [N m^-1]
  };

  // A default-constructed NormalHooke has no stiffness: coefficients() then throws.
  NormalHooke() = default;
  explicit NormalHooke(const Params& p) : params(p) { params.validate(); }

  Coefficients coefficients(const particles::PairMaterial&) const {
    params.validate();
    return Coefficients{params.stiffness};
  }

  template <class G>  // PairGeometry or PairLane
  FLUIDBED_ALWAYS_INLINE NormalResponse evaluate(const G& g, const Coefficients& c) const {
    NormalResponse r;
    r.secant_stiffness = c.stiffness;
    r.force = c.stiffness * g.overlap;
    return r;
  }

  // Elastic contact time pi sqrt(m*/k) (a dt guard; the impact speed does not enter).
  real contact_time(const Coefficients& c, real, real effective_mass, real) const {
    return linear_contact_time(c.stiffness, effective_mass);
  }

  Params params;
};

}  // namespace fluidbed::contact
