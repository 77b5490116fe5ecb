// Linear theory of a standing sound wave in a fluidized bed: the dispersion relation of the
// 1-D two-phase (Anderson & Jackson model A) equations linearised about a uniform bed at
// rest, solved for the complex growth rate s = -1/tau + i omega of the mode cos(k y),
// k = pi/(2h) for the quarter wave. It reproduces SPEC §12.3 (omega = 625.5 ... 160.5 rad/s),
// SPEC §2 (tau against eq. 3) and SPEC §3.3 (phase speeds of four coupling variants).
//
// Equations (SPEC §3.1, 1-D; y up; base state rho0, eps0, u = v = 0; p = a^2 rho, a^2 = R T;
// perturbations ~ exp(s t + i k y); gravity, base slip and the drag's dependence on eps and Re
// are left out of the perturbation equations):
//   gas mass       eps0 rho' _t + rho0 eps'_t + eps0 rho0 u'_y = 0
//   solids mass   -eps'_t + (1 - eps0) v'_y = 0
//   gas momentum   eps0 rho0 u'_t = -eps0 p'_y - beta (u' - v')
//   solid momentum (1-eps0) rho_p v'_t = -G p'_y + D beta (u' - v')
// Model A (consistent) has G = 1 - eps0 (the -V_p grad p force) and D = 1. Eliminating rho'
// and eps' leaves s * cubic(s) = 0 with, for A = a^2 rho0 k^2 and phi = 1 - eps0:
//   c3 = eps0 rho0 phi rho_p,   c2 = beta (eps0 rho0 D + phi rho_p),
//   c1 = A phi (rho0 G + eps0 rho_p),   c0 = A beta (G/eps0 + D).
// For large drag the acoustic pair tends to s^2 = -c0/c2 = -(u_s k)^2 with u_s of eq. (2)
// (for model A). beta is the model-A drag coefficient per unit mixture volume
// [kg m^-3 s^-1] (SPEC conventions), passed as a number so any drag law can supply it.
// Tested in tests/unit/analysis/linear_wave_theory_test.cpp.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>

namespace fluidbed::analysis {

namespace detail {

// Roots of the real cubic c3 s^3 + c2 s^2 + c1 s + c0 (c3 != 0, all c >= 0 here): one real root
// by safeguarded Newton-bisection on the scaled monic form, deflation to a quadratic (stable
// formula), then Newton polishing of every root on the original polynomial.
inline std::array<std::complex<real>, 3> cubic_roots(real c3, real c2, real c1, real c0) {
  using C = std::complex<real>;
  const real scale = std::max({std::cbrt(std::abs(c0 / c3)), std::sqrt(std::abs(c1 / c3)), std::abs(c2 / c3), 1e-300});
  const real a2 = c2 / (c3 * scale), a1 = c1 / (c3 * scale * scale), a0 = c0 / (c3 * scale * scale * scale);
  auto f = [&](real z) { return ((z + a2) * z + a1) * z + a0; };
  auto df = [&](real z) { return (3.0 * z + 2.0 * a2) * z + a1; };
  // A bracket [lo, hi] with f(lo) <= 0 <= f(hi): the Cauchy bound B = 1 + max|a_i|.
  const real bound = 1.0 + std::max({std::abs(a2), std::abs(a1), std::abs(a0)});
  real lo = -bound, hi = bound, z = 0.0;
  if (a0 == 0.0) {
    z = 0.0;
  } else {
    z = f(0.0) > 0.0 ? -0.5 * bound : 0.5 * bound;
    if (f(0.0) > 0.0) hi = 0.0; else lo = 0.0;
    for (int it = 0; it < 200; ++it) {
      const real fz = f(z);
      if (fz == 0.0) break;
      (fz < 0.0 ? lo : hi) = z;
      const real d = df(z);
      real next = d != 0.0 ? z - fz / d : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - z) <= 1e-16 * std::max(1.0, std::abs(z))) { z = next; break; }
      z = next;
    }
  }
  // Deflate: z^3 + a2 z^2 + a1 z + a0 = (z - r)(z^2 + p z + q).
  // From a2 = p - r, a1 = q - r p, a0 = -r q: q = -a0/r; p from whichever of a2 + r and
  // (q - a1)/r loses fewer digits to cancellation (their rounding errors are ~ulp(a2) and
  // ~ulp(max(|q|, |a1|))/|r|).
  const real q = z != 0.0 ? -a0 / z : a1;
  const bool use_sum = z == 0.0 || std::abs(a2) <= std::max(std::abs(q), std::abs(a1)) / std::abs(z);
  const real p = use_sum ? a2 + z : (q - a1) / z;
  const C disc = std::sqrt(C(p * p - 4.0 * q));
  const C big = -0.5 * (p + (p >= 0 ? disc : -disc));
  std::array<C, 3> r{C(z), big, big != C(0.0) ? C(q) / big : C(0.0)};
  for (auto& root : r) {
    root *= scale;
    for (int it = 0; it < 4; ++it) {
      const C value = ((c3 * root + c2) * root + c1) * root + c0, slope = (3.0 * c3 * root + 2.0 * c2) * root + c1;
      if (slope == C(0.0)) break;
      const C step = value / slope;
      if (!(std::abs(step) < 0.1 * std::abs(root) + 1e-300)) break;  // polish only, never jump
      root -= step;
    }
  }
  return r;
}

}  // namespace detail

// How the interphase forces reach the particles (SPEC §3.3).
enum class Coupling {
  model_a,                 // consistent model A: drag beta(u-v) and -V_p grad p on particles
  printed_drag,            // paper eqs. (10)-(11) as printed: particles get (1-eps) beta (u-v), with -V_p grad p
  no_pressure_gradient,    // correct drag, -V_p grad p omitted
  paper_literal            // eqs. (10)-(12) literally: (1-eps) beta (u-v) and no -V_p grad p
};

struct LinearBedModel {
  struct Params {
    real voidage = 0.4;                   // eps0 [-]
    real gas_density = 1.13;              // rho0 [kg m^-3]
    real gas_temperature = 298.15;        // T [K]
    real gas_constant = gas_constant_air; // R [J kg^-1 K^-1]
    real particle_density = 1000.0;       // rho_p [kg m^-3]
    real drag_coefficient = 1.308e5;      // beta [kg m^-3 s^-1] (Beetstra, eps 0.4, Re 0.08: SPEC §4)
    Coupling coupling = Coupling::model_a;
    void validate() const {
      require_in_range("voidage", voidage, 0.0, 1.0, true, true);
      require_positive("gas density", gas_density);
      require_positive("gas temperature", gas_temperature);
      require_positive("gas constant", gas_constant);
      require_positive("particle density", particle_density);
      require_non_negative("drag coefficient", drag_coefficient);
    }
  };

  // One mode: s = -decay_rate + i omega.
  struct Mode {
    std::complex<real> rate;     // s [s^-1]
    real omega = 0.0;            // damped angular frequency Im s [rad s^-1]
    real decay_rate = 0.0;       // -Re s [s^-1]
    real damping_time = 0.0;     // tau = 1/decay_rate [s] (inf if undamped)
    real phase_speed = 0.0;      // omega / k [m s^-1]
    real wavenumber = 0.0;       // k [m^-1]
    bool oscillatory = false;    // false: overdamped, omega = 0 and rate = the slowest real root
    std::array<std::complex<real>, 3> roots{};  // all roots of the cubic (the 4th root is s = 0)
  };

  explicit LinearBedModel(const Params& p) : params(p) { params.validate(); }

  real gas_pressure() const { return params.gas_density * params.gas_constant * params.gas_temperature; }

  // Mode of wavenumber k [m^-1].
  Mode mode(real wavenumber) const {
    require_positive("wavenumber", wavenumber);
    const real e = params.voidage, phi = 1.0 - e, r0 = params.gas_density, rp = params.particle_density;
    const real beta = params.drag_coefficient;
    const bool grad_p = params.coupling == Coupling::model_a || params.coupling == Coupling::printed_drag;
    const bool full_drag = params.coupling == Coupling::model_a || params.coupling == Coupling::no_pressure_gradient;
    const real G = grad_p ? phi : 0.0, D = full_drag ? 1.0 : phi;
    const real A = params.gas_constant * params.gas_temperature * r0 * wavenumber * wavenumber;
    const real c3 = e * r0 * phi * rp, c2 = beta * (e * r0 * D + phi * rp), c1 = A * phi * (r0 * G + e * rp),
               c0 = A * beta * (G / e + D);
    Mode m;
    m.wavenumber = wavenumber;
    m.roots = detail::cubic_roots(c3, c2, c1, c0);
    // The oscillatory pair if any (take Im > 0), else the slowest decaying real root.
    bool found = false;
    for (const auto& s : m.roots)
      if (s.imag() > 1e-12 * std::abs(s) && (!found || s.real() > m.rate.real())) {
        m.rate = s;
        found = true;
      }
    if (!found) {
      m.rate = m.roots[0];
      for (const auto& s : m.roots)
        if (s.real() > m.rate.real()) m.rate = s;
      m.rate = std::complex<real>(m.rate.real(), 0.0);
    }
    m.oscillatory = found;
    m.omega = m.rate.imag();
    m.decay_rate = -m.rate.real();
    m.damping_time = m.decay_rate > 0.0 ? 1.0 / m.decay_rate : std::numeric_limits<real>::infinity();
    m.phase_speed = m.omega / wavenumber;
    return m;
  }

  // Quarter-wave mode of a bed of height h: k = pi/(2h).
  Mode quarter_wave(real bed_height) const {
    require_positive("bed height", bed_height);
    return mode(pi / (2.0 * bed_height));
  }

  // Closed forms in the strong-drag limit (gas and particles move together), SPEC §3.3:
  //   c^2 = p (eps0 + G/D) / (eps0 (eps0 rho0 + phi rho_p / D)).
  // Model A: eq. (2); printed drag: ~ u_s sqrt(1 - eps^2); no -V grad p: ~ u_s sqrt(eps);
  // literal: ~ u_s sqrt(eps (1 - eps)).
  real strong_drag_speed() const {
    const real e = params.voidage, phi = 1.0 - e;
    const bool grad_p = params.coupling == Coupling::model_a || params.coupling == Coupling::printed_drag;
    const bool full_drag = params.coupling == Coupling::model_a || params.coupling == Coupling::no_pressure_gradient;
    const real G = grad_p ? phi : 0.0, D = full_drag ? 1.0 : phi;
    return std::sqrt(gas_pressure() * (e + G / D) / (e * (e * params.gas_density + phi * params.particle_density / D)));
  }

  // Drag-only decay rate of the strong-drag, inertia-free limit (SPEC §2, model A):
  // p_tt = u_s^2 p_yy + Dif p_yyt with Dif = p eps0 / beta, so 1/tau = Dif k^2 / 2.
  real drag_decay_rate(real wavenumber) const {
    require_positive("wavenumber", wavenumber);
    require_positive("drag coefficient", params.drag_coefficient);
    return gas_pressure() * params.voidage / params.drag_coefficient * wavenumber * wavenumber / 2.0;
  }

  // The U_mf that makes eq. (3)'s drag equal to beta: the model-A fluidization balance
  // beta U/eps^2 = (1-eps)(rho_p - rho_g) g (SPEC §11), solved for U at this beta.
  real equivalent_minimum_fluidization_velocity(real gravity = standard_gravity) const {
    require_positive("drag coefficient", params.drag_coefficient);
    const real e = params.voidage;
    return e * e * (1.0 - e) * (params.particle_density - params.gas_density) * gravity / params.drag_coefficient;
  }

  Params params;
};

}  // namespace fluidbed::analysis
