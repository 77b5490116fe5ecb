// Stability limits of the gas solver's time integration (SPEC §6.1 and §9; the paper's eq. 6
// is corrected to the (|u|+a) dt (1/dx + 1/dy + 1/dz) form of SPEC §0 item 2):
//   s dt sum_a(1/dx_a) / C_max + nu dt sum_a(1/dx_a^2) / D_max <= 1,
//   s = max(|u| + a), nu = mu / min(rho), sums over the active axes,
// C_max from the reconstruction policy (reconstruction.hpp, linear Fourier analysis of the
// Rusanov scheme with each integrator), D_max = (real-axis limit) * 3/16 for the central
// viscous operator (eigenvalues down to -(16/3) nu sum(1/dx^2) with the 4/3 of the normal stress).
// Tested in tests/unit/fluid/stability_test.cpp (a mode grows above the limit, not below).
#pragma once

#include <fluidbed/core/types.hpp>
#include <fluidbed/integrate/adams_bashforth.hpp>

namespace fluidbed::fluid {

enum class TimeScheme {
  adams_bashforth3,  // the particles' integrator (SPEC §6), one rate evaluation per step
  ssp_rk3            // Shu & Osher (1988) strong-stability-preserving RK3, three evaluations (SPEC §8 test)
};

inline const char* time_scheme_name(TimeScheme scheme) {
  return scheme == TimeScheme::adams_bashforth3 ? "Adams-Bashforth 3" : "SSP-RK3";
}

// Largest stable |lambda dt| on the negative real axis: 6/11 for AB3 (SPEC §6.1), 2.5127 for RK3.
inline real real_axis_limit(TimeScheme scheme) {
  return scheme == TimeScheme::adams_bashforth3 ? integrate::AdamsBashforthStability<3>::real_axis : 2.5127;
}

template <class Reconstruction>
real acoustic_cfl_limit(TimeScheme scheme) {
  return scheme == TimeScheme::adams_bashforth3 ? Reconstruction::ab3_cfl_limit : Reconstruction::ssp_rk3_cfl_limit;
}

inline real viscous_number_limit(TimeScheme scheme) { return real_axis_limit(scheme) * 3.0 / 16.0; }

}  // namespace fluidbed::fluid
