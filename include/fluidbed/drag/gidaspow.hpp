// Gidaspow (1994) drag, the switch and the smooth (Huilin–Gidaspow) blend of Ergun and Wen–Yu.
//   Gidaspow:        beta = beta_Ergun for eps < 0.8, beta_WenYu for eps >= 0.8 (discontinuous)
//   GidaspowSmooth:  beta = w beta_Ergun + (1 - w) beta_WenYu,  w = 1/2 + atan(262.5 (phi - 0.2))/pi,
//                    phi = 1 - eps  (Huilin & Gidaspow 2003, Ind. Eng. Chem. Res. 42:1263)
// (Gidaspow 1994, Multiphase Flow and Fluidization; SPEC §4.) Both are linear in beta, hence
// in F. As eps -> 1, Re -> 0 the switch gives F -> 1 (Wen–Yu), the blend F -> 1 - w(0) = 0.99394
// (w(0) = 1/2 - atan(52.5)/pi = 0.0060626): the atan tail keeps 0.6 % of Ergun's F -> 0.
// Units: beta [kg m^-3 s^-1]; the force on the particle points along u - v.
// Tested in tests/unit/drag/drag_laws_test.cpp (SPEC §4 table, switch, blend limit).
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/drag/ergun.hpp>
#include <fluidbed/drag/wen_yu.hpp>

#include <cmath>

namespace fluidbed::drag {

struct Gidaspow {
  static constexpr const char* name = "Gidaspow";
  struct Params {
    real switch_voidage = 0.8;  // [-] Ergun below, Wen–Yu at and above
    void validate() const { require_in_range("Gidaspow.switch_voidage", switch_voidage, 0.0, 1.0, true, false); }
  };
  Gidaspow() = default;
  explicit Gidaspow(const Params& p) : params(p) { p.validate(); }

  real normalized_drag(real eps, real Re) const {
    return eps < params.switch_voidage ? ergun.normalized_drag(eps, Re) : wen_yu.normalized_drag(eps, Re);
  }
  real dimensionless_beta(real eps, real Re) const { return 18.0 * eps * (1.0 - eps) * normalized_drag(eps, Re); }

  Params params{};
  Ergun ergun{};
  WenYu wen_yu{};
};

struct GidaspowSmooth {
  static constexpr const char* name = "GidaspowSmooth";
  struct Params {
    real blend_slope = 262.5;           // [-] steepness of the atan blend in phi
    real blend_solids_fraction = 0.2;   // [-] phi at which the two laws weigh equally
    void validate() const {
      require_positive("GidaspowSmooth.blend_slope", blend_slope);
      require_in_range("GidaspowSmooth.blend_solids_fraction", blend_solids_fraction, 0.0, 1.0);
    }
  };
  GidaspowSmooth() = default;
  explicit GidaspowSmooth(const Params& p) : params(p) { p.validate(); }

  // Weight w of Ergun [-], in (0, 1).
  real ergun_weight(real eps) const {
    return 0.5 + std::atan(params.blend_slope * ((1.0 - eps) - params.blend_solids_fraction)) / pi;
  }
  real normalized_drag(real eps, real Re) const {
    const real w = ergun_weight(eps);
    return w * ergun.normalized_drag(eps, Re) + (1.0 - w) * wen_yu.normalized_drag(eps, Re);
  }
  real dimensionless_beta(real eps, real Re) const { return 18.0 * eps * (1.0 - eps) * normalized_drag(eps, Re); }

  Params params{};
  Ergun ergun{};
  WenYu wen_yu{};
};

}  // namespace fluidbed::drag
