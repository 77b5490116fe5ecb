// Wen & Yu (1966) drag: the Schiller–Naumann single-sphere drag hindered by eps^-2.65 (SPEC §4).
//   beta  = (3/4) C_D eps (1-eps) rho_f |u-v| eps^-2.65 / d
//   C_D Re = 24 (1 + 0.15 Re^0.687) for Re < 1000, 0.44 Re above  (Schiller & Naumann 1933)
//   beta* = 0.75 (C_D Re) (1-eps) eps^-2.65,   F = (C_D Re) eps^-3.65 / 24,   Re superficial
// (Wen & Yu 1966, Chem. Eng. Prog. Symp. Ser. 62:100; the -4.7 exponent quoted for it belongs
// to the total force, pressure part included.) C_D Re is evaluated directly, so Re = 0 is the
// exact Stokes limit C_D Re = 24, F = eps^-3.65 (-> 1 for an isolated sphere), never 0/0.
// Units: beta [kg m^-3 s^-1]; the force on the particle points along u - v.
// Tested in tests/unit/drag/drag_laws_test.cpp and tests/physics/terminal_velocity_test.cpp.
#pragma once

#include <fluidbed/drag/reynolds.hpp>

#include <cmath>

namespace fluidbed::drag {

// C_D Re of an isolated sphere (Schiller–Naumann below Re_switch, Newton's C_D above).
inline real schiller_naumann_cd_re(real Re, real reynolds_switch = 1000.0, real newton_cd = 0.44) {
  return Re < reynolds_switch ? 24.0 * (1.0 + 0.15 * std::pow(Re, 0.687)) : newton_cd * Re;
}

struct WenYu {
  static constexpr const char* name = "WenYu";
  struct Params {
    real reynolds_switch = 1000.0;  // [-] Re above which C_D is constant
    real newton_cd = 0.44;          // [-] C_D above the switch
    real hindrance_exponent = 3.65; // [-] F = C_D Re eps^-exponent / 24
    void validate() const {
      require_positive("WenYu.reynolds_switch", reynolds_switch);
      require_positive("WenYu.newton_cd", newton_cd);
      require_finite("WenYu.hindrance_exponent", hindrance_exponent);
    }
  };
  WenYu() = default;
  explicit WenYu(const Params& p) : params(p) { p.validate(); }

  real normalized_drag(real eps, real Re) const {
    check_drag_arguments(eps, Re);
    return schiller_naumann_cd_re(Re, params.reynolds_switch, params.newton_cd) *
           std::pow(eps, -params.hindrance_exponent) / 24.0;
  }
  real dimensionless_beta(real eps, real Re) const { return 18.0 * eps * (1.0 - eps) * normalized_drag(eps, Re); }

  Params params{};
};

}  // namespace fluidbed::drag
