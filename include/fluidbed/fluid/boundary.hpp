// Boundary conditions of the gas solver, one per grid face, filled into two layers of ghost
// cells by gas_solver.hpp. Ghost densities are written on the hydrostatic level of their
// position (rho_ghost = rho_mirror exp(g.(x_ghost - x_mirror)/a^2) for the "copied" density), so
// a gas at rest under gravity is an exact steady state of every kind below.
//   FreeSlipWall   normal velocity mirrored, tangential copied, density zero-gradient
//                  (the paper's eq. 15 corrected, SPEC §0 item 8)
//   NoSlipWall     every velocity component mirrored (u = 0 on the face), density zero-gradient
//   Periodic       copied from the opposite side (both faces of the axis, and Grid::periodic)
//   MassFlowInlet  superficial velocity eps u_n = U(t) into the domain, U(t) raised at a given
//                  rate until it reaches the target and then held (paper eq. 14, which adds
//                  dU = mdot_rate dt/(rho_g dx dz) per step); tangential velocity zero;
//                  density extrapolated (one incoming characteristic in subsonic inflow)
//   RiemannOutlet  outgoing invariant J_out = u_n + a ln rho from the interior, incoming
//                  J_in = u_inf - a ln rho_inf imposed (SPEC §8: rho_b = exp((J_out - J_in)/2a),
//                  u_b = (J_out + J_in)/2; u_n is the outward normal velocity)
//   RelaxedLodiOutlet  the same with dJ_in/dt = K (p_b - p_inf)/(rho_b a),
//                  K = sigma a (1 - M^2)/ell (Poinsot & Lele 1992; Rudy & Strikwerda 1980; SPEC §8):
//                  reflection |R| = 1/sqrt(1 + 4 omega^2/K^2), mean pressure held at p_inf
//   PressureOutlet p = p_out on the face (ghost pressure perturbation mirrored, velocity copied):
//                  reflection R = -1
// Transverse terms are neglected at the characteristic outlets (1-D per face cell).
// Tested in tests/physics/gas_outlet_test.cpp (SPEC §8 pulse test), gas_hydrostatic_test.cpp,
// gas_conservation_test.cpp, gas_ergun_test.cpp (inlet), tests/unit/fluid/boundary_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/grid.hpp>

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <variant>

namespace fluidbed::fluid {

enum class Face : int { x_lower = 0, x_upper = 1, y_lower = 2, y_upper = 3, z_lower = 4, z_upper = 5 };
inline constexpr int face_axis(Face f) { return static_cast<int>(f) / 2; }
inline constexpr bool face_is_upper(Face f) { return static_cast<int>(f) % 2 == 1; }
inline constexpr Face face_of(int axis, bool upper) { return static_cast<Face>(2 * axis + (upper ? 1 : 0)); }
inline const char* face_name(Face f) {
  static const char* names[6] = {"x_lower", "x_upper", "y_lower", "y_upper", "z_lower", "z_upper"};
  return names[static_cast<int>(f)];
}

struct FreeSlipWall {
  static constexpr const char* name = "free-slip wall";
};
struct NoSlipWall {
  static constexpr const char* name = "no-slip wall";
};
struct Periodic {
  static constexpr const char* name = "periodic";
};

struct MassFlowInlet {
  static constexpr const char* name = "mass-flow inlet";
  struct Params {
    real target_superficial_velocity = 0.0;   // U_target, e.g. 1.1 U_mf [m s^-1], >= 0
    real ramp_rate = 0.0;                     // dU/dt while ramping [m s^-2], > 0
    real initial_superficial_velocity = 0.0;  // U(0) [m s^-1], in [0, U_target]
    void validate() const {
      require_non_negative("inlet.target_superficial_velocity", target_superficial_velocity);
      require_positive("inlet.ramp_rate", ramp_rate);
      require_in_range("inlet.initial_superficial_velocity", initial_superficial_velocity, 0.0,
                       target_superficial_velocity);
    }
  };
  explicit MassFlowInlet(const Params& p) : params(p) { params.validate(); }
  // U(t) = min(U_target, U(0) + rate t): the ramp stops at the target instead of overshooting
  // by one increment as the literal eq. 14 would.
  real superficial_velocity(real time) const {
    return std::min(params.target_superficial_velocity, params.initial_superficial_velocity + params.ramp_rate * time);
  }
  // Eq. 14's ramp rate from a rate of change of the mass flow through one inlet cell face:
  // dU/dt = mdot_rate / (rho_g dx dz)  [kg s^-2] / ([kg m^-3] [m^2]).
  static real ramp_rate_from_mass_flow(real mass_flow_rate_change, real gas_density, real face_area) {
    require_positive("inlet mass_flow_rate_change", mass_flow_rate_change);
    require_positive("inlet gas_density", gas_density);
    require_positive("inlet face_area", face_area);
    return mass_flow_rate_change / (gas_density * face_area);
  }
  Params params;
};

struct RiemannOutlet {
  static constexpr const char* name = "Riemann-invariant outlet";
  struct Params {
    real ambient_pressure = 1.0e5;   // p_inf on the face [Pa]
    real far_field_velocity = 0.0;   // u_inf, outward normal [m s^-1]
    void validate() const {
      require_positive("outlet.ambient_pressure", ambient_pressure);
      require_finite("outlet.far_field_velocity", far_field_velocity);
    }
  };
  explicit RiemannOutlet(const Params& p) : params(p) { params.validate(); }
  Params params;
};

struct RelaxedLodiOutlet {
  static constexpr const char* name = "relaxed LODI outlet";
  struct Params {
    real ambient_pressure = 1.0e5;  // p_inf [Pa]
    real sigma = 0.25;              // relaxation factor, 0.25-0.58 in the literature [-]
    real length = 1.0;              // domain length ell in K = sigma a (1 - M^2)/ell [m]
    void validate() const {
      require_positive("outlet.ambient_pressure", ambient_pressure);
      require_positive("outlet.sigma", sigma);
      require_positive("outlet.length", length);
    }
  };
  explicit RelaxedLodiOutlet(const Params& p) : params(p) { params.validate(); }
  // K [s^-1] for the boundary Mach number M = u_n/a.
  real relaxation_rate(real sound_speed, real mach) const {
    return params.sigma * sound_speed * (1.0 - mach * mach) / params.length;
  }
  Params params;
};

struct PressureOutlet {
  static constexpr const char* name = "fixed-pressure outlet";
  struct Params {
    real pressure = 1.0e5;  // p_out on the face [Pa]
    void validate() const { require_positive("outlet.pressure", pressure); }
  };
  explicit PressureOutlet(const Params& p) : params(p) { params.validate(); }
  Params params;
};

using BoundaryCondition =
    std::variant<FreeSlipWall, NoSlipWall, Periodic, MassFlowInlet, RiemannOutlet, RelaxedLodiOutlet, PressureOutlet>;

inline const char* boundary_name(const BoundaryCondition& bc) {
  return std::visit([](const auto& b) { return std::decay_t<decltype(b)>::name; }, bc);
}

// One condition per face. Faces of a collapsed axis (one cell, no flux) need none.
class Boundaries {
 public:
  Boundaries& set(Face face, const BoundaryCondition& bc) {
    faces_[static_cast<std::size_t>(face)] = bc;
    return *this;
  }
  // Both faces of an axis.
  Boundaries& set_axis(int axis, const BoundaryCondition& bc) {
    require_in_range("boundary axis", axis, 0, 2);
    set(face_of(axis, false), bc);
    return set(face_of(axis, true), bc);
  }
  const std::optional<BoundaryCondition>& at(Face face) const { return faces_[static_cast<std::size_t>(face)]; }

  // Every face of an axis with more than one cell has a condition; periodic faces come in pairs
  // and agree with grid.periodic.
  void validate(const Grid& grid) const {
    for (int axis = 0; axis < 3; ++axis) {
      if (grid.cells[axis] <= 1) continue;
      bool periodic[2];
      for (int side = 0; side < 2; ++side) {
        const Face f = face_of(axis, side == 1);
        const auto& bc = at(f);
        if (!bc)
          throw InvalidParameter(std::string("boundary.") + face_name(f), 0.0,
                                 "a boundary condition (none was given for this face)");
        periodic[side] = std::holds_alternative<Periodic>(*bc);
      }
      if (periodic[0] != periodic[1] || periodic[0] != grid.periodic[axis])
        throw InvalidParameter(std::string("boundary.periodic.") + "xyz"[axis], periodic[0] ? 1.0 : 0.0,
                               "both faces of the axis periodic together with grid.periodic, or neither");
    }
  }

 private:
  std::array<std::optional<BoundaryCondition>, 6> faces_;
};

// All six faces the same (e.g. a closed box of free-slip walls).
inline Boundaries all_faces(const BoundaryCondition& bc) {
  Boundaries b;
  for (int axis = 0; axis < 3; ++axis) b.set_axis(axis, bc);
  return b;
}

}  // namespace fluidbed::fluid
