// Viscous-stress policies for the gas momentum equation (SPEC §3.1, the div(eps tau_f) term):
//   tau_f = mu (grad u + grad u^T) - (2/3) mu (div u) I      [Pa], Newtonian, Stokes' hypothesis
// The face flux of momentum through a face of normal axis a is -eps_f tau_f[a][.], with the
// normal derivatives taken compactly across the face and the tangential ones averaged from
// the central differences of the two adjacent cells (the interior cell alone at a boundary).
// Inviscid switches the term off at compile time (the bed is nearly inviscid at the paper's
// scales: mu/rho = 1.6e-5 m^2/s against a numerical viscosity of the Rusanov flux of ~a dx).
// Tested in tests/physics/gas_viscous_test.cpp (decay rate nu k^2 of a shear wave).
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

namespace fluidbed::fluid {

struct Inviscid {
  static constexpr bool enabled = false;
  static constexpr const char* name = "inviscid";
  struct Params {
    void validate() const {}
  };
  Inviscid() = default;
  explicit Inviscid(const Params&) {}
  real viscosity() const { return 0.0; }
};

struct NewtonianViscosity {
  static constexpr bool enabled = true;
  static constexpr const char* name = "Newtonian";
  struct Params {
    real viscosity = 1.8e-5;  // dynamic viscosity mu [Pa s] (paper Table 1)
    void validate() const { require_positive("viscosity", viscosity); }
  };
  NewtonianViscosity() : NewtonianViscosity(Params{}) {}
  explicit NewtonianViscosity(const Params& p) : params(p) { params.validate(); }
  real viscosity() const { return params.viscosity; }

  // Adds -eps_f tau[Axis][d] to momentum[d].
  //   normal[d]      = d u_d / d x_Axis across the face (compact)            [s^-1]
  //   axis_along[b]  = d u_Axis / d x_b on the face, b != Axis (0 if b is collapsed)
  //   diagonal[b]    = d u_b / d x_b on the face, b != Axis (0 if b is collapsed)
  template <int Axis>
  void add_flux(real eps_face, const real normal[3], const real axis_along[3], const real diagonal[3],
                real momentum[3]) const {
    real divergence = normal[Axis];
    for (int b = 0; b < 3; ++b)
      if (b != Axis) divergence += diagonal[b];
    const real mu = params.viscosity;
    for (int d = 0; d < 3; ++d) {
      real tau = mu * (normal[d] + (d == Axis ? normal[Axis] : axis_along[d]));
      if (d == Axis) tau -= (2.0 / 3.0) * mu * divergence;
      momentum[d] -= eps_face * tau;
    }
  }

  Params params;
};

}  // namespace fluidbed::fluid
