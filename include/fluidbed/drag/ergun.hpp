// Ergun (1952) packed-bed drag in the two-fluid beta form (SPEC §4).
//   beta = 150 (1-eps)^2 mu/(eps d^2) + 1.75 (1-eps) rho_f |u-v|/d
//   beta* = beta d^2/mu = 150 (1-eps)^2/eps + 1.75 (1-eps) Re/eps,   Re superficial (reynolds.hpp)
//   F = beta*/(18 eps (1-eps)) = (150 (1-eps) + 1.75 Re)/(18 eps^2)
// With U = eps |u - v|, beta (u - v)/eps is the classical Ergun pressure gradient
// 150 (1-eps)^2 mu U/(eps^3 d^2) + 1.75 (1-eps) rho U^2/(eps^3 d) (Ergun 1952, Chem. Eng.
// Prog. 48:89, eq. 19). Ergun has no isolated-sphere limit: F -> 1.75 Re/18 as eps -> 1.
// Units: beta [kg m^-3 s^-1]; the force on the particle points along u - v.
// Tested in tests/unit/drag/drag_laws_test.cpp (SPEC §4 table, Ergun identity, SPEC §11).
#pragma once

#include <fluidbed/drag/reynolds.hpp>

namespace fluidbed::drag {

struct Ergun {
  static constexpr const char* name = "Ergun";
  struct Params {
    real viscous_constant = 150.0;  // [-] Ergun's A
    real inertial_constant = 1.75;  // [-] Ergun's B
    void validate() const {
      require_positive("Ergun.viscous_constant", viscous_constant);
      require_non_negative("Ergun.inertial_constant", inertial_constant);
    }
  };
  Ergun() = default;
  explicit Ergun(const Params& p) : params(p) { p.validate(); }

  real normalized_drag(real eps, real Re) const {
    check_drag_arguments(eps, Re);
    return (params.viscous_constant * (1.0 - eps) + params.inertial_constant * Re) / (18.0 * eps * eps);
  }
  real dimensionless_beta(real eps, real Re) const { return 18.0 * eps * (1.0 - eps) * normalized_drag(eps, Re); }

  Params params{};
};

}  // namespace fluidbed::drag
