// Equation-of-state policies for the gas: the isothermal ideal gas of the paper.
//   p = rho R T = a^2 rho,  a^2 = R T   (SPEC §3.1 and §9; the paper's Table 1: T = 298.15 K,
//   R = 287 J kg^-1 K^-1, so a = sqrt(R T) = 292.52 m/s).
// Units: p [Pa], rho [kg m^-3], a [m s^-1]. Isothermal is the right model inside the bed,
// where the gas exchanges heat with the particles in ~5e-5 s (SPEC §1).
// Tested in tests/unit/fluid/eos_test.cpp (sound speed 292.52 m/s, bad input) and through
// the resonance tests in tests/physics/gas_acoustics_test.cpp.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <cmath>

namespace fluidbed::fluid {

struct IsothermalIdealGas {
  static constexpr const char* name = "isothermal ideal gas";
  struct Params {
    real temperature = 298.15;              // T [K]
    real gas_constant = gas_constant_air;   // specific gas constant R [J kg^-1 K^-1]
    void validate() const {
      require_positive("eos.temperature", temperature);
      require_positive("eos.gas_constant", gas_constant);
    }
  };

  IsothermalIdealGas() : IsothermalIdealGas(Params{}) {}
  explicit IsothermalIdealGas(const Params& p) : params(p) {
    params.validate();
    a2_ = params.gas_constant * params.temperature;
    a_ = std::sqrt(a2_);
  }

  real sound_speed_squared() const { return a2_; }   // a^2 = R T [m^2 s^-2]
  real sound_speed() const { return a_; }            // a [m s^-1]
  real pressure(real density) const { return a2_ * density; }
  real density(real pressure) const { return pressure / a2_; }

  Params params;

 private:
  real a2_ = 0.0;
  real a_ = 0.0;
};

}  // namespace fluidbed::fluid
