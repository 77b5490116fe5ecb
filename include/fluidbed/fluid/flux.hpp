// Numerical flux policies for the volume-averaged isothermal Euler equations (SPEC §3.1,
// model A): the flux through a face of normal axis `Axis` carries
//   mass      eps_f rho u_n                         [kg m^-2 s^-1]
//   momentum  eps_f (rho u_n u + p n)               [Pa]
// with the face voidage eps_f shared by both sides and by the p grad eps source (the
// well-balanced form of SPEC §3.1). Left/right states are the reconstructed face values.
//   Rusanov (local Lax-Friedrichs; Rusanov 1961): F = (F_L + F_R)/2 - s (U_R - U_L)/2,
//           s = max(|u_n,L|, |u_n,R|) + a.
//   Hll (Harten, Lax & van Leer 1983, SIAM Rev. 25:35) with the Davis wave speeds
//           s_L = min(u_n,L, u_n,R) - a, s_R = max(u_n,L, u_n,R) + a.
// At low Mach number both reduce to the same central flux with dissipation a |jump|.
// `pressure` is the face pressure inside the momentum flux (what the cell-centred pressure
// gradient is built from). Tested in tests/unit/fluid/flux_test.cpp (consistency F(U,U) = F(U),
// conservation, zero mass flux through a mirrored state) and the physics tests.
#pragma once

#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <cmath>

namespace fluidbed::fluid {

struct FaceState {
  real density;      // rho [kg m^-3]
  real velocity[3];  // u [m s^-1]
};

struct FaceFlux {
  real mass;         // [kg m^-2 s^-1]
  real momentum[3];  // [Pa]
  real pressure;     // face pressure inside momentum[axis] (without eps_f) [Pa]
};

struct Rusanov {
  static constexpr const char* name = "Rusanov";
  template <int Axis>
  FaceFlux flux(real eps_face, const FaceState& left, const FaceState& right, real a2, real a) const {
    const real unl = left.velocity[Axis], unr = right.velocity[Axis];
    const real speed = std::max(std::abs(unl), std::abs(unr)) + a;
    const real ml = left.density * unl, mr = right.density * unr;  // rho u_n
    FaceFlux f;
    f.pressure = 0.5 * a2 * (left.density + right.density);
    f.mass = eps_face * (0.5 * (ml + mr) - 0.5 * speed * (right.density - left.density));
    for (int d = 0; d < 3; ++d) {
      const real central = 0.5 * (ml * left.velocity[d] + mr * right.velocity[d]);
      const real jump = right.density * right.velocity[d] - left.density * left.velocity[d];
      f.momentum[d] = eps_face * (central - 0.5 * speed * jump);
    }
    f.momentum[Axis] += eps_face * f.pressure;
    return f;
  }
};

struct Hll {
  static constexpr const char* name = "HLL";
  template <int Axis>
  FaceFlux flux(real eps_face, const FaceState& left, const FaceState& right, real a2, real a) const {
    const real unl = left.velocity[Axis], unr = right.velocity[Axis];
    // Clamping the speeds to (-inf, 0] and [0, inf) makes one formula cover the supersonic
    // cases too (then it returns F_L or F_R).
    const real sl = std::min(std::min(unl, unr) - a, real(0.0));
    const real sr = std::max(std::max(unl, unr) + a, real(0.0));
    const real wl = sr / (sr - sl), wr = -sl / (sr - sl), wj = sl * sr / (sr - sl);
    const real pl = a2 * left.density, pr = a2 * right.density;
    const real ml = left.density * unl, mr = right.density * unr;
    FaceFlux f;
    f.pressure = wl * pl + wr * pr;
    f.mass = eps_face * (wl * ml + wr * mr + wj * (right.density - left.density));
    for (int d = 0; d < 3; ++d) {
      const real jump = right.density * right.velocity[d] - left.density * left.velocity[d];
      f.momentum[d] = eps_face * (wl * ml * left.velocity[d] + wr * mr * right.velocity[d] + wj * jump);
    }
    f.momentum[Axis] += eps_face * f.pressure;
    return f;
  }
};

}  // namespace fluidbed::fluid
