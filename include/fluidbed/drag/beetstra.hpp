// Beetstra, van der Hoef & Kuipers (2007) drag for monodisperse arrays, the paper's choice (SPEC §4).
//   F(phi, Re) = 10 phi/(1-phi)^2 + (1-phi)^2 (1 + 1.5 sqrt(phi))
//              + 0.413 Re/(24 (1-phi)^2) [1/(1-phi) + 3 phi (1-phi) + 8.4 Re^-0.343]
//                                        / [1 + 10^(3 phi) Re^(-(1+4 phi)/2)]
//   beta = 18 mu eps (1-eps) F / d^2,  f_d = 3 pi mu d eps F (u - v),  phi = 1 - eps, Re superficial
// (Beetstra, van der Hoef & Kuipers 2007, AIChE J. 53:489, eq. 16; the first two terms are the
// low-Re fit of van der Hoef et al. 2005, JFM 528:233.) The paper's eqs. 7–9 are this law
// garbled (SPEC §0 #3, #4). The inertial term is 0 at Re = 0 exactly: for Re <= 1 it is
// evaluated multiplied through by Re^((1+4 phi)/2), which leaves only positive powers of Re.
// At eps -> 1, Re -> 0: F -> 1 (isolated Stokes sphere).
// Units: beta [kg m^-3 s^-1]; the force on the particle points along u - v.
// Tested in tests/unit/drag/drag_laws_test.cpp (SPEC §4 table and F column) and SPEC §11 U_mf.
#pragma once

#include <fluidbed/core/batch_math.hpp>
#include <fluidbed/core/vector_options.hpp>
#include <fluidbed/drag/reynolds.hpp>

#include <cmath>
#include <limits>

namespace fluidbed::drag {

struct Beetstra {
  static constexpr real ln10 = 2.302585092994045684;
  static constexpr const char* name = "Beetstra";
  struct Params {
    void validate() const {}
  };
  Beetstra() = default;
  explicit Beetstra(const Params& p) { p.validate(); }

  // F for checked arguments, without branches (normalized_drag_batch's loop body).
  FLUIDBED_VECTOR_OPTIONS static real normalized_drag_unchecked(real eps, real Re) {
    const real phi = 1.0 - eps;
    const real eps2 = eps * eps;
    const real viscous = 10.0 * phi / eps2 + eps2 * (1.0 + 1.5 * std::sqrt(phi));
    const real bracket = 1.0 / eps + 3.0 * phi * eps;
    const real exponent = 0.5 * (1.0 + 4.0 * phi);
    const real hindrance = batch_math::exp(3.0 * ln10 * phi);
    const real log_re = batch_math::log(Re);  // -inf at Re = 0: both powers below are then 0
    const bool above_one = Re > 1.0;
    // Both powers as exp of a non-positive argument: Re^-(1+4phi)/2 and Re^-0.343 above 1,
    // Re^(1+4phi)/2 and Re^(0.657+(1+4phi)/2) at or below 1 (the two forms of normalized_drag).
    const real power = batch_math::exp((above_one ? -exponent : exponent) * log_re);
    const real tail = batch_math::exp((above_one ? -0.343 : 0.657 + exponent) * log_re);
    const real inertial_above = Re * (bracket + 8.4 * tail) / (1.0 + hindrance * power);
    const real inertial_below = (bracket * Re * power + 8.4 * tail) / (power + hindrance);
    const real inertial = above_one ? inertial_above : inertial_below;
    return Re == 0.0 ? viscous : viscous + 0.413 / (24.0 * eps2) * inertial;
  }

  real normalized_drag(real eps, real Re) const {
    check_drag_arguments(eps, Re);
    const real phi = 1.0 - eps;
    const real eps2 = eps * eps;
    const real viscous = 10.0 * phi / eps2 + eps2 * (1.0 + 1.5 * std::sqrt(phi));
    if (Re == 0.0) return viscous;  // the inertial term vanishes (and log(0) is not taken)
    const real bracket = 1.0 / eps + 3.0 * phi * eps;
    const real exponent = 0.5 * (1.0 + 4.0 * phi);
    // The powers as exponentials of one log(Re): 1 log + 3 exp instead of 3 pow, 37 % less time
    // for the law (44 -> 28 ns per call), equal to pow's values within 3e-16 relative over
    // random eps in [0.38, 0.5] and Re in [0, 3] (docs/coupling.md, interphase forces).
    const real hindrance = std::exp(3.0 * ln10 * phi);  // 10^(3 phi)
    const real log_re = std::log(Re);
    real inertial;  // Re [..] / [..] of eq. 16
    if (Re > 1.0) {
      inertial = Re * (bracket + 8.4 * std::exp(-0.343 * log_re)) / (1.0 + hindrance * std::exp(-exponent * log_re));
    } else {
      const real re_p = std::exp(exponent * log_re);
      inertial = (bracket * Re * re_p + 8.4 * std::exp((0.657 + exponent) * log_re)) / (re_p + hindrance);
    }
    return viscous + 0.413 / (24.0 * eps2) * inertial;
  }
  // normalized_drag over arrays, out[i] = F(eps[i], Re[i]), in one loop the compiler vectorises:
  // the powers through batch_math's exp and log (core/batch_math.hpp, within 1 ulp of libm), and
  // the two forms of the inertial term (Re > 1, Re <= 1) written as one with selects. Within a
  // few ulp of normalized_drag (tests/unit/drag/drag_laws_test.cpp); the same checks, which
  // throw for the first invalid pair.
  FLUIDBED_VECTOR_OPTIONS void normalized_drag_batch(const real* eps, const real* re, real* out, Index n) const {
    int bad = 0;
    const real inf = std::numeric_limits<real>::infinity();
    for (Index i = 0; i < n; ++i) bad |= int(!(eps[i] > 0.0)) | int(!(eps[i] <= 1.0)) | int(!(re[i] >= 0.0)) | int(!(re[i] < inf));
    if (bad)
      for (Index i = 0; i < n; ++i) check_drag_arguments(eps[i], re[i]);
#ifdef _OPENMP
#pragma omp simd
#endif
    for (Index i = 0; i < n; ++i) out[i] = normalized_drag_unchecked(eps[i], re[i]);
  }
  real dimensionless_beta(real eps, real Re) const { return 18.0 * eps * (1.0 - eps) * normalized_drag(eps, Re); }
};

}  // namespace fluidbed::drag
