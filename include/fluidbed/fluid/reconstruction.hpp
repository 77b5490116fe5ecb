// Reconstruction policies for the gas solver: the face values of the primitive variables
// (rho, u) from cell averages, first order or MUSCL with a slope limiter (van Leer 1979,
// J. Comput. Phys. 32:101). Each policy gives the limited slope from the backward and the
// forward difference of a cell; the solver adds half of it towards each face.
//   FirstOrder     slope = 0                                (order 1)
//   Muscl<Minmod>  slope = minmod(b, f)                      (TVD, order 2, most dissipative)
//   Muscl<VanLeer> slope = (b f + |b f|)/(b + f)             (TVD, order 2)
//   Muscl<Unlimited> slope = (b + f)/2  (Fromm; not TVD: smooth problems and order studies only)
// Density is reconstructed on the hydrostatic level of the cell (see gas_solver.hpp), so a gas
// at rest under gravity has zero slopes. The order and dissipation of each are measured in
// tests/physics/gas_order_test.cpp and listed in docs/gas-solver.md.
//
// Linear stability with Adams-Bashforth 3 and SSP-RK3 (Rusanov flux, linear advection with
// speed c <= s, Fourier symbol inside the integrator's region for all wave numbers; computed
// with a root test of the integrator's characteristic polynomial, docs/gas-solver.md). The
// limit is on C = s dt (1/dx + 1/dy + 1/dz), s = max(|u| + a). Limited MUSCL falls back to
// first order at grid-scale oscillations, so its limit is never above FirstOrder's; the van Leer
// slope linearises to Fromm's, minmod's to the fully upwind slope (kappa = -1), which is
// why Muscl<Minmod> gets half the AB3 limit. Checked by tests/unit/fluid/stability_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fluidbed::fluid {

struct Minmod {
  static constexpr const char* name = "minmod";
  real operator()(real backward, real forward) const {
    return (std::copysign(real(0.5), backward) + std::copysign(real(0.5), forward)) *
           std::min(std::abs(backward), std::abs(forward));
  }
};

struct VanLeer {
  static constexpr const char* name = "van Leer";
  // 2 b f / (b + f) where b f > 0, else 0, in arithmetic only so the face loop vectorises (GCC
  // keeps a guarded division, or a max() feeding one, as control flow under -ftrapping-math).
  // With p = b f rounded once, p + |p| is exactly 2p or 0. Where p > 0, |b + f| >= sqrt(|p|) is far
  // above the smallest normal number, so the floor never acts and the value is the textbook one
  // to the bit; elsewhere it is 0 / (+-floor). A NaN stays NaN (the state checks catch it).
  real operator()(real backward, real forward) const {
    const real product = backward * forward, sum = backward + forward;
    const real denominator = std::copysign(std::max(std::abs(sum), std::numeric_limits<real>::min()), sum);
    return (product + std::abs(product)) / denominator;
  }
};

struct Unlimited {
  static constexpr const char* name = "unlimited (Fromm)";
  real operator()(real backward, real forward) const { return 0.5 * (backward + forward); }
};

struct FirstOrder {
  static constexpr const char* name = "first order";
  static constexpr bool second_order = false;
  // Largest stable C (see above) with Adams-Bashforth 3 and with SSP-RK3.
  static constexpr real ab3_cfl_limit = 0.2727;
  static constexpr real ssp_rk3_cfl_limit = 1.256;
  real slope(real, real) const { return 0.0; }
};

template <class Limiter>
struct Muscl {
  static constexpr bool second_order = true;
  static constexpr const char* name = Limiter::name;
  static constexpr real ab3_cfl_limit = 0.2727;
  static constexpr real ssp_rk3_cfl_limit = 1.175;
  real slope(real backward, real forward) const { return Limiter{}(backward, forward); }
};

// Minmod picks the upwind one-sided slope wherever it is the smaller, and that linear scheme
// (kappa = -1) has half the stability range.
template <>
struct Muscl<Minmod> {
  static constexpr bool second_order = true;
  static constexpr const char* name = Minmod::name;
  static constexpr real ab3_cfl_limit = 0.1364;
  static constexpr real ssp_rk3_cfl_limit = 0.628;
  real slope(real backward, real forward) const { return Minmod{}(backward, forward); }
};

}  // namespace fluidbed::fluid
