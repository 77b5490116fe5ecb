// Di Felice (1994) drag: single-sphere C_D with a Re-dependent hindrance exponent (SPEC §4).
//   f_d  = C_D0 (pi d^2/8) rho_f eps^2 |u-v| (u-v) eps^-chi
//   C_D0 = (0.63 + 4.8/sqrt(Re))^2  (Dallavalle),   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2)
//   beta* = 0.75 (C_D0 Re) (1-eps) eps^(1-chi),   F = (C_D0 Re) eps^-chi / 24,   Re superficial
// (Di Felice 1994, Int. J. Multiphase Flow 20:153, eqs. 3, 5 and 7.) C_D0 Re is evaluated as
// (0.63 sqrt(Re) + 4.8)^2, finite at Re = 0; there chi = 3.7 exactly (log10 Re -> -inf), so
// at Re = 0 F = 0.96 eps^-3.7, the continuous limit (F(Re) - F(0) = O(sqrt Re)). Hence for an
// isolated sphere in Stokes flow Di Felice gives F -> 4.8^2/24 = 0.96, not 1.
// Units: beta [kg m^-3 s^-1]; the force on the particle points along u - v.
// Tested in tests/unit/drag/drag_laws_test.cpp (SPEC §4 table, Re -> 0 limit) and SPEC §11 U_mf.
#pragma once

#include <fluidbed/drag/reynolds.hpp>

#include <cmath>

namespace fluidbed::drag {

struct DiFelice {
  static constexpr const char* name = "DiFelice";
  struct Params {
    void validate() const {}
  };
  DiFelice() = default;
  explicit DiFelice(const Params& p) { p.validate(); }

  // Hindrance exponent chi(Re) [-]; 3.7 at Re = 0.
  static real hindrance_exponent(real Re) {
    if (Re == 0.0) return 3.7;
    const real shift = 1.5 - std::log10(Re);
    return 3.7 - 0.65 * std::exp(-0.5 * shift * shift);
  }
  real normalized_drag(real eps, real Re) const {
    check_drag_arguments(eps, Re);
    const real root = 0.63 * std::sqrt(Re) + 4.8;
    return root * root * std::pow(eps, -hindrance_exponent(Re)) / 24.0;
  }
  real dimensionless_beta(real eps, real Re) const { return 18.0 * eps * (1.0 - eps) * normalized_drag(eps, Re); }
};

}  // namespace fluidbed::drag
