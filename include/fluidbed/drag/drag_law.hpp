// Free functions shared by every drag law, and the list of laws (for one-contract tests).
// A drag law is a plain struct with `static constexpr const char* name`,
// `real normalized_drag(real eps, real Re) const` (F) and `real dimensionless_beta(real eps,
// real Re) const` (beta* = beta d^2/mu = 18 eps (1-eps) F), on eps in (0, 1], Re >= 0
// (SPEC §4 conventions: eps gas fraction, Re superficial, see reynolds.hpp).
// Per-particle force (model A, SPEC §3.1): f = V_p beta (u - v)/(1 - eps) = 3 pi mu d eps F (u - v);
// particle_drag_coefficient() gives its factor, finite at eps = 1 (no 0/0).
// Tested in tests/unit/drag/drag_laws_test.cpp.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/drag/di_felice.hpp>
#include <fluidbed/drag/ergun.hpp>
#include <fluidbed/drag/gidaspow.hpp>
#include <fluidbed/drag/reynolds.hpp>
#include <fluidbed/drag/stokes.hpp>
#include <fluidbed/drag/wen_yu.hpp>

#include <tuple>

namespace fluidbed::drag {

using AllDragLaws = std::tuple<Stokes, Ergun, WenYu, Gidaspow, GidaspowSmooth, DiFelice, Beetstra>;

// beta [kg m^-3 s^-1] from viscosity [Pa s] and diameter [m].
template <class Law>
real beta(const Law& law, real eps, real Re, real viscosity, real diameter) {
  return law.dimensionless_beta(eps, Re) * viscosity / (diameter * diameter);
}

// F = f/(3 pi mu d eps |u - v|) = beta*/(18 eps (1 - eps)) [-].
template <class Law>
real normalized_drag(const Law& law, real eps, real Re) {
  return law.normalized_drag(eps, Re);
}
// F from a given beta*; needs eps < 1 (at eps = 1 use the law's normalized_drag).
inline real normalized_drag_from_beta(real dimensionless_beta, real eps) {
  if (!(eps > 0.0 && eps < 1.0)) throw InvalidParameter("voidage", eps, "(0, 1)");
  return dimensionless_beta / (18.0 * eps * (1.0 - eps));
}

// K = V_p beta/(1 - eps) = 3 pi mu d eps F [kg s^-1], so that f_drag = K (u - v) [N].
template <class Law>
real particle_drag_coefficient(const Law& law, real eps, real Re, real viscosity, real diameter) {
  return 3.0 * pi * viscosity * diameter * eps * law.normalized_drag(eps, Re);
}

}  // namespace fluidbed::drag
