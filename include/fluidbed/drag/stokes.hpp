// Stokes drag of an isolated sphere on the interstitial slip, with no hindrance.
//   f = 3 pi mu d (u - v)  <=>  beta* = beta d^2/mu = 18 (1 - eps)   (SPEC §4, "Stokes" column)
//   In the superficial normalisation F = f/(3 pi mu d eps |u - v|) this is F = 1/eps, so
//   F -> 1 only as eps -> 1 (SPEC §4 writes "F = 1", which holds for the isolated sphere).
// Units: beta [kg m^-3 s^-1]; sign: the force on the particle points along u - v.
// Tested in tests/unit/drag/drag_laws_test.cpp (SPEC §4 table, limits).
#pragma once

#include <fluidbed/drag/reynolds.hpp>

namespace fluidbed::drag {

struct Stokes {
  static constexpr const char* name = "Stokes";
  struct Params {
    void validate() const {}
  };
  Stokes() = default;
  explicit Stokes(const Params& p) { p.validate(); }

  // F = f/(3 pi mu d eps |u - v|) [-]; defined on eps in (0, 1], Re >= 0.
  real normalized_drag(real eps, real Re) const {
    check_drag_arguments(eps, Re);
    return 1.0 / eps;
  }
  // beta* = beta d^2 / mu [-].
  real dimensionless_beta(real eps, real Re) const { return 18.0 * eps * (1.0 - eps) * normalized_drag(eps, Re); }
};

}  // namespace fluidbed::drag
