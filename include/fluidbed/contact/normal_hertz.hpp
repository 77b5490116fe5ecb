// Hertz elastic normal force between spheres, and the closed-form elastic impact (SPEC §5.1):
//   F_n = k delta^(3/2),   k = (4/3) E* sqrt(R*)            (Hertz 1882; Tsuji, Tanaka & Ishida 1992)
//   delta_max = (5 m* v^2 / (4 k))^(2/5),   F_max = k delta_max^(3/2)
//   t_c = 2 (delta_max / v) Int_0^1 dx / sqrt(1 - x^(5/2)) = 2.94328 delta_max / v
// Units: E* [Pa], R* [m], m* [kg], v = normal relative approach speed [m s^-1], delta [m],
// F [N] (> 0 repulsive). Evaluated as F = (4/3) E* a delta with the contact radius
// a = sqrt(R* delta), which the Mindlin tangential stiffness reuses (one sqrt per contact).
// Tested in tests/unit/contact/normal_test.cpp (SPEC §5.5 table) and
// tests/physics/chung_ooi_test.cpp (Tests 1-3).
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>

#include <cmath>

namespace fluidbed::contact {

// 2 Int_0^1 (1 - x^(5/2))^(-1/2) dx = (4/5) B(2/5, 1/2) (SPEC §5.1: 2.94328).
inline constexpr real hertz_contact_time_factor = 2.9432751843247047;

inline real hertz_stiffness(real effective_young_modulus, real effective_radius) {
  return (4.0 / 3.0) * effective_young_modulus * std::sqrt(effective_radius);
}
// Largest overlap of an elastic Hertz impact at normal approach speed `speed`.
inline real hertz_max_overlap(real effective_young_modulus, real effective_radius, real effective_mass, real speed) {
  const real k = hertz_stiffness(effective_young_modulus, effective_radius);
  return std::pow(1.25 * effective_mass * speed * speed / k, 0.4);
}
inline real hertz_peak_force(real effective_young_modulus, real effective_radius, real effective_mass, real speed) {
  const real delta = hertz_max_overlap(effective_young_modulus, effective_radius, effective_mass, speed);
  return hertz_stiffness(effective_young_modulus, effective_radius) * delta * std::sqrt(delta);
}
// Elastic contact duration; damping lengthens it slightly (SPEC §5.2 table), so this is a
// lower bound usable for time-step guards. Slower impacts last longer (t_c ~ v^(-1/5)).
inline real hertz_contact_time(real effective_young_modulus, real effective_radius, real effective_mass, real speed) {
  require_positive("impact speed", speed);
  return hertz_contact_time_factor *
         hertz_max_overlap(effective_young_modulus, effective_radius, effective_mass, speed) / speed;
}

struct NormalHertz {
  static constexpr bool enabled = true;
  static constexpr NormalLaw law = NormalLaw::Hertz;
  static constexpr bool computes_contact_radius = true;

  struct Params {
    void validate() const {}  // all inputs come from the material pair
  };
  // Per material pair: (4/3) E*.
  struct Coefficients {
    real modulus_factor = 0.0;  // (4/3) E* [Pa]
  };

  NormalHertz() = default;
  explicit NormalHertz(const Params& p) : params(p) { params.validate(); }

  Coefficients coefficients(const particles::PairMaterial& pair) const {
    require_positive("pair effective_young_modulus", pair.effective_young_modulus);
    return Coefficients{(4.0 / 3.0) * pair.effective_young_modulus};
  }

  template <class G>  // PairGeometry or PairLane
  FLUIDBED_ALWAYS_INLINE NormalResponse evaluate(const G& g, const Coefficients& c) const {
    NormalResponse r;
    r.contact_radius = std::sqrt(g.effective_radius * g.overlap);
    r.secant_stiffness = c.modulus_factor * r.contact_radius;
    r.force = r.secant_stiffness * g.overlap;
    return r;
  }

  // Elastic contact time at the normal approach speed `speed` (a dt guard).
  real contact_time(const Coefficients& c, real effective_radius, real effective_mass, real speed) const {
    return hertz_contact_time(0.75 * c.modulus_factor, effective_radius, effective_mass, speed);
  }

  Params params;
};

}  // namespace fluidbed::contact
