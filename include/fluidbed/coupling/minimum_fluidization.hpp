// Minimum fluidization and terminal settling velocities for any drag law, by a bracketed root
// finder (SPEC §11; useful to set inlet velocities such as 1.1 U_mf).
//   U_mf (superficial):  beta(eps, Re) U / eps^2 = (1 - eps)(rho_p - rho_g) g,  Re = rho_g d U / mu
//     (model A force balance of a bed at rest: drag per unit volume beta (u - v) with u = U/eps
//      carries the fraction eps of the buoyant weight, SPEC §3.1 and §11)
//   fluidized voidage:  the eps whose U_mf is a given U (homogeneous expansion)
//   v_t (single sphere, eps = 1):  3 pi mu d F(1, Re) v_t = (rho_p - rho_g) V_p g,  Re = rho_g d v_t / mu
// Units SI; velocities positive. Tested in tests/physics/minimum_fluidization_test.cpp (SPEC §11
// U_mf table) and tests/physics/terminal_velocity_test.cpp (SPEC §11 terminal velocities).
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <cmath>
#include <sstream>

namespace fluidbed::coupling {

struct FluidizationCase {
  real gas_density = 1.13;         // rho_g [kg m^-3]
  real viscosity = 1.8e-5;         // mu [Pa s]
  real particle_density = 1000.0;  // rho_p [kg m^-3]
  real diameter = 150e-6;          // d [m]
  real gravity = standard_gravity; // |g| [m s^-2]
  void validate() const {
    require_positive("gas_density", gas_density);
    require_positive("viscosity", viscosity);
    require_positive("diameter", diameter);
    require_positive("gravity", gravity);
    if (!(particle_density > gas_density))
      throw InvalidParameter("particle_density", particle_density, "greater than gas_density");
  }
  // Archimedes number Ar = rho_g (rho_p - rho_g) g d^3 / mu^2 [-].
  real archimedes() const {
    return gas_density * (particle_density - gas_density) * gravity * diameter * diameter * diameter /
           (viscosity * viscosity);
  }
};

namespace detail {
// Root of f on [lo, hi] with f(lo) < 0 < f(hi): Illinois false position, bisecting whenever it
// stalls; stops when the bracket is below rel_tol * hi.
template <class F>
real bracketed_root(F&& f, real lo, real hi, real rel_tol = 1e-14) {
  real f_lo = f(lo), f_hi = f(hi);
  if (!(f_lo < 0.0 && f_hi > 0.0)) throw InvalidParameter("root bracket", hi, "a bracket with f(lo) < 0 < f(hi)");
  int side = 0;
  for (int iter = 0; iter < 400 && hi - lo > rel_tol * std::fabs(hi); ++iter) {
    real x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(x > lo && x < hi) || iter % 8 == 7) x = 0.5 * (lo + hi);
    const real fx = f(x);
    if (fx == 0.0) return x;
    if (fx < 0.0) {
      lo = x;
      f_lo = fx;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = x;
      f_hi = fx;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}
// Smallest hi = start * 2^k with f(hi) > 0.
template <class F>
real bracket_above(F&& f, real start) {
  real hi = start;
  for (int k = 0; k < 200; ++k, hi *= 2.0)
    if (f(hi) > 0.0) return hi;
  throw InvalidParameter("root bracket", hi, "a velocity where the drag exceeds the weight");
}
}  // namespace detail

// Superficial minimum fluidization velocity U_mf [m s^-1] of a bed at voidage eps.
template <class Law>
real minimum_fluidization_velocity(const Law& law, real eps, const FluidizationCase& c) {
  c.validate();
  require_in_range("eps_mf", eps, 0.0, 1.0, true, true);
  const real weight = (1.0 - eps) * (c.particle_density - c.gas_density) * c.gravity;  // [N m^-3]
  auto excess = [&](real U) {
    const real re = c.gas_density * c.diameter * U / c.viscosity;
    const real beta = law.dimensionless_beta(eps, re) * c.viscosity / (c.diameter * c.diameter);
    return beta * U / (eps * eps) - weight;
  };
  const real hi = detail::bracket_above(excess, 1e-6);
  return detail::bracketed_root(excess, 0.0, hi);
}

// Voidage [-] of a bed expanded homogeneously by the superficial velocity U [m s^-1]: the eps at
// which U is the minimum fluidization velocity (U_mf(eps) = U; U_mf grows with eps). SPEC §11:
// Beetstra at 1.1 x 0.0085 m/s gives 0.430. Searched on [eps_min, eps_max]; a U outside
// [U_mf(eps_min), U_mf(eps_max)] throws, naming the range.
template <class Law>
real fluidized_voidage(const Law& law, real U, const FluidizationCase& c, real eps_min = 0.2, real eps_max = 0.99) {
  require_positive("superficial velocity", U);
  require_in_range("eps_min", eps_min, 0.0, 1.0, false, false);
  require_in_range("eps_max", eps_max, eps_min, 1.0, false, false);
  auto excess = [&](real eps) { return minimum_fluidization_velocity(law, eps, c) - U; };
  const real lo = excess(eps_min) + U, hi = excess(eps_max) + U;
  if (!(U > lo && U < hi)) {
    std::ostringstream range;
    range.precision(6);
    range << "(" << lo << ", " << hi << ") m/s, the U_mf of voidages " << eps_min << " to " << eps_max;
    throw InvalidParameter("superficial velocity", U, range.str());
  }
  return detail::bracketed_root(excess, eps_min, eps_max);
}

// Terminal settling velocity v_t [m s^-1] of an isolated sphere (eps = 1), model A buoyancy.
template <class Law>
real terminal_velocity(const Law& law, const FluidizationCase& c) {
  c.validate();
  const real d = c.diameter;
  const real weight = (c.particle_density - c.gas_density) * (pi / 6.0) * d * d * d * c.gravity;  // [N]
  auto excess = [&](real v) {
    const real re = c.gas_density * d * v / c.viscosity;
    return 3.0 * pi * c.viscosity * d * law.normalized_drag(1.0, re) * v - weight;
  };
  const real hi = detail::bracket_above(excess, 1e-6);
  return detail::bracketed_root(excess, 0.0, hi);
}

}  // namespace fluidbed::coupling
