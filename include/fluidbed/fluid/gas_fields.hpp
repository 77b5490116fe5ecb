// Primitive gas fields on the padded layout (rho, u, eps with their ghost layers) and the
// kernel that fills their interior from the conserved block. Used by gas_solver.hpp,
// ghost_cells.hpp and face_sweep.hpp; tested through tests/unit/fluid/gas_solver_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>

namespace fluidbed::fluid {

// Primitive fields on the padded layout.
struct GasFields {
  ArrayX density;                  // rho [kg m^-3]
  std::array<ArrayX, 3> velocity;  // u [m s^-1]
  ArrayX voidage;                  // eps [-]
  void resize(Index n) {
    density.setZero(n);
    for (auto& u : velocity) u.setZero(n);
    voidage.setOnes(n);
  }
};

// One line of n interior cells from the conserved block (eps rho, eps rho u) and eps to the
// padded primitives rho = (eps rho)/eps, u = (eps rho u)/(eps rho). Returns nonzero when a
// voidage is outside (0, 1], a density is not positive or a velocity is not finite. Also updates
// the running max of |u|^2 and min of rho, kept as the bit patterns of the doubles: they order
// like the values for the non-negative finite numbers that pass the check, and compilers
// vectorise integer max/min reductions but not floating-point ones (without -ffinite-math-only).
// Restrict-qualified parameters let the loop vectorise without run-time overlap checks.
inline int unpack_conserved(Index n, const real* __restrict eps_in, const real* __restrict mass,
                            const real* __restrict mom_x, const real* __restrict mom_y, const real* __restrict mom_z,
                            real* __restrict rho, real* __restrict ux, real* __restrict uy, real* __restrict uz,
                            real* __restrict eps, std::int64_t& speed2_max, std::int64_t& rho_min) {
  int bad = 0;
  std::int64_t speed2_bits = speed2_max, rho_bits = rho_min;
  for (Index i = 0; i < n; ++i) {
    const real e = eps_in[i], m = mass[i];
    const real inv_m = 1.0 / m, density = m / e;
    const real vx = mom_x[i] * inv_m, vy = mom_y[i] * inv_m, vz = mom_z[i] * inv_m;
    const real uu = vx * vx + vy * vy + vz * vz;
    bad |= int(!(e > 0.0)) | int(!(e <= 1.0)) | int(!(m > 0.0)) | int(!(uu < std::numeric_limits<real>::infinity()));
    rho[i] = density;
    ux[i] = vx;
    uy[i] = vy;
    uz[i] = vz;
    eps[i] = e;
    std::int64_t uu_bits, density_bits;
    std::memcpy(&uu_bits, &uu, sizeof uu);
    std::memcpy(&density_bits, &density, sizeof density);
    speed2_bits = uu_bits > speed2_bits ? uu_bits : speed2_bits;
    rho_bits = density_bits < rho_bits ? density_bits : rho_bits;
  }
  speed2_max = speed2_bits;
  rho_min = rho_bits;
  return bad;
}

}  // namespace fluidbed::fluid
