// The one particle Reynolds number of fluidbed and the argument checks every drag law shares.
//   Re = rho_f d eps |u - v| / mu   (superficial, SPEC §4 conventions; the form OpenFOAM,
//   MFiX and CFDEMcoupling compute). eps = gas volume fraction, u = interstitial gas
//   velocity, v = particle velocity, so eps |u - v| is the superficial slip speed.
// Tested in tests/unit/drag/drag_laws_test.cpp ("superficial Reynolds number").
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <cmath>

namespace fluidbed::drag {

// Re [-] from fluid density [kg m^-3], particle diameter [m], voidage [-], interstitial slip
// speed |u - v| [m s^-1] and dynamic viscosity [Pa s]. No checks here (it runs per particle);
// the drag law that receives Re rejects a negative or non-finite value.
inline real superficial_reynolds(real fluid_density, real diameter, real voidage, real slip_speed, real viscosity) {
  return fluid_density * diameter * voidage * slip_speed / viscosity;
}

// Domain of every drag law: eps in (0, 1], Re in [0, inf). Throws InvalidParameter otherwise.
// Written as plain comparisons so that the check costs nothing per particle unless it fails.
inline void check_drag_arguments(real voidage, real reynolds) {
  if (!(voidage > 0.0 && voidage <= 1.0)) throw InvalidParameter("voidage", voidage, "(0, 1]");
  if (!(reynolds >= 0.0) || !std::isfinite(reynolds)) throw InvalidParameter("Reynolds number", reynolds, "[0, inf)");
}

}  // namespace fluidbed::drag
