// Speed of sound in a gas-fluidized bed, three ways: the homogeneous isothermal mixture
// theory (eq. 2), from a standing wave's frequency (quarter wave, u_s = 2 omega h / pi) and
// from the ratio of its pressure and particle-velocity amplitudes (eq. 22, the acoustic
// impedance P0 = rho_m u_s Up0). Equation numbers are those of Khawaja et al., "Study of
// sound waves in fluidized bed using CFD-DEM simulations"; SPEC §1, §10 hold the checks.
// Units SI; eps = gas volume fraction (voidage). Tested in
// tests/unit/analysis/sound_speed_test.cpp.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <array>
#include <cmath>
#include <utility>

namespace fluidbed::analysis {

// Mixture density rho_m = eps rho_g + (1 - eps) rho_s [kg m^-3].
inline real mixture_density(real voidage, real solid_density, real gas_density = 0.0) {
  require_in_range("voidage", voidage, 0.0, 1.0, true, false);
  require_positive("solid density", solid_density);
  require_non_negative("gas density", gas_density);
  return voidage * gas_density + (1.0 - voidage) * solid_density;
}

// Eq. (2), Roy, Davidson & Tuponogov (1990), re-derived in SPEC §1: homogeneous mixture,
// isothermal ideal gas, incompressible solids, u_s^2 = p/(eps rho_m) with p = rho_g R T:
//   u_s = sqrt( rho_g R T / ( eps (rho_s (1 - eps) + rho_g eps) ) )      [m s^-1]
// Valid for 0 < eps <= 1 (eps = 1 gives the isothermal gas speed sqrt(R T)).
struct MixtureSoundSpeed {
  struct Params {
    real gas_density = 1.13;                  // rho_g [kg m^-3] (paper Table 1)
    real gas_temperature = 298.15;            // T [K]
    real solid_density = 1000.0;              // rho_s [kg m^-3]
    real gas_constant = gas_constant_air;     // R [J kg^-1 K^-1]
    void validate() const {
      require_positive("gas density", gas_density);
      require_positive("gas temperature", gas_temperature);
      require_positive("solid density", solid_density);
      require_positive("gas constant", gas_constant);
    }
  };

  explicit MixtureSoundSpeed(const Params& p) : params(p) {
    params.validate();
    pressure_ = p.gas_density * p.gas_constant * p.gas_temperature;
  }

  real pressure() const { return pressure_; }  // p = rho_g R T [Pa]

  real operator()(real voidage) const {
    return std::sqrt(pressure_ / (voidage * mixture_density(voidage, params.solid_density, params.gas_density)));
  }

  // The minimum over eps: eps (rho_s (1-eps) + rho_g eps) peaks at eps* = rho_s / (2 (rho_s - rho_g)),
  // so u_min = 2 sqrt(p (rho_s - rho_g)) / rho_s  ->  2 sqrt(p / rho_s) for rho_g << rho_s (SPEC §1).
  real minimum_voidage() const {
    if (!(params.solid_density > 2.0 * params.gas_density))
      throw InvalidParameter("solid density", params.solid_density, "(2 rho_g, inf) for an interior minimum");
    return params.solid_density / (2.0 * (params.solid_density - params.gas_density));
  }
  real minimum() const {
    minimum_voidage();
    return 2.0 * std::sqrt(pressure_ * (params.solid_density - params.gas_density)) / params.solid_density;
  }

  // The voidages (low, high) at which eq. (2) gives `speed`: roots of
  // (rho_g - rho_s) eps^2 + rho_s eps - p/u^2 = 0. Throws when speed is below the minimum.
  std::array<real, 2> voidages_for(real speed) const {
    require_positive("speed of sound", speed);
    const real a = params.gas_density - params.solid_density, b = params.solid_density;
    const real c = -pressure_ / (speed * speed);
    const real disc = b * b - 4.0 * a * c;
    if (!(disc >= 0.0)) throw InvalidParameter("speed of sound", speed, "[eq. 2 minimum, inf)");
    const real q = -0.5 * (b + std::sqrt(disc));  // stable quadratic roots
    real r1 = q / a, r2 = c / q;
    if (r1 > r2) std::swap(r1, r2);
    return {r1, r2};
  }

  Params params;

 private:
  real pressure_ = 0.0;
};

// Eq. (2) in one call.
inline real mixture_sound_speed(real voidage, const MixtureSoundSpeed::Params& p) {
  return MixtureSoundSpeed(p)(voidage);
}

// Quarter-wave standing wave (closed bottom, pressure-release top): wavelength 4h, so
// u_s = 4 h f = 2 omega h / pi [m s^-1] (paper §4, SPEC §10.1).
inline real speed_from_frequency(real omega, real bed_height) {
  require_positive("angular frequency", omega);
  require_positive("bed height", bed_height);
  return 2.0 * omega * bed_height / pi;
}

// The same for a damped standing wave: in the damped wave equation p_tt = u_s^2 p_yy + D p_yyt
// (SPEC §2) the mode cos(k y) e^{-t/tau} cos(omega t) has omega^2 + 1/tau^2 = (u_s k)^2, so
// u_s = (2 h / pi) sqrt(omega^2 + tau^-2). The paper's 2 omega h / pi is low by the factor
// sqrt(1 - 1/(omega_0 tau)^2): 5 % at omega tau = 3 (a 50 mm bed fluidized at eps 0.43).
inline real speed_from_damped_frequency(real omega, real damping_time, real bed_height) {
  require_positive("angular frequency", omega);
  require_positive("damping time", damping_time);
  require_positive("bed height", bed_height);
  return 2.0 * bed_height / pi * std::hypot(omega, 1.0 / damping_time);
}

// Inverse: the quarter-wave angular frequency of a bed of height h, omega = pi u_s / (2 h).
inline real quarter_wave_frequency(real speed, real bed_height) {
  require_positive("speed of sound", speed);
  require_positive("bed height", bed_height);
  return pi * speed / (2.0 * bed_height);
}

// Oscillation period 2 pi / omega [s] (Table 6 "time period" column).
inline real period_from_frequency(real omega) {
  require_positive("angular frequency", omega);
  return 2.0 * pi / omega;
}

// Eq. (22): u_s = P0 / (rho_m Up0), the impedance of a plane wave in the mixture
// (SPEC §10.1: from rho_m u_t = -p_y). The paper takes rho_m = (1 - eps) rho_p, i.e. the gas
// mass neglected; pass gas_density to include it. P0 [Pa], Up0 [m s^-1].
inline real speed_from_impedance(real pressure_amplitude, real velocity_amplitude, real voidage,
                                 real particle_density, real gas_density = 0.0) {
  require_positive("pressure amplitude", pressure_amplitude);
  require_positive("particle velocity amplitude", velocity_amplitude);
  return pressure_amplitude / (mixture_density(voidage, particle_density, gas_density) * velocity_amplitude);
}

// The voidage at which eq. (22) (gas mass neglected) gives `speed`: eps = 1 - P0/(rho_p Up0 u_s).
// SPEC §0 item 14 uses it to show Table 4 case 3 needs eps = 0.4254 rather than 0.40.
inline real voidage_from_impedance(real pressure_amplitude, real velocity_amplitude, real particle_density,
                                   real speed) {
  require_positive("pressure amplitude", pressure_amplitude);
  require_positive("particle velocity amplitude", velocity_amplitude);
  require_positive("particle density", particle_density);
  require_positive("speed of sound", speed);
  return 1.0 - pressure_amplitude / (particle_density * velocity_amplitude * speed);
}

// Relative difference |a - b| / |reference| in percent, as in the paper's tables.
inline real percent_difference(real value, real reference) {
  require_finite("reference", reference);
  if (reference == 0.0) throw InvalidParameter("reference", reference, "non-zero");
  return 100.0 * std::abs(value - reference) / std::abs(reference);
}

}  // namespace fluidbed::analysis
