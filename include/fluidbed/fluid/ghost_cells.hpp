// Fills the ghost layers of the padded primitive fields (rho, u, eps) from the boundary
// conditions of boundary.hpp, once per rate evaluation. The equations of each condition are
// stated in boundary.hpp. Hydrostatic consistency: every density that a condition copies or
// imposes is moved to the level of its cell with the isothermal equilibrium factor
// exp(g_a (x_to - x_from)/a^2), so a gas at rest under gravity is an exact steady state
// (tests/physics/gas_hydrostatic_test.cpp). The relaxed LODI outlet keeps its incoming
// invariant J_in per face cell in an auxiliary state advanced by the solver's integrator.
// Tested through tests/unit/fluid/boundary_test.cpp and the physics tests named in boundary.hpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/boundary.hpp>
#include <fluidbed/fluid/gas_fields.hpp>
#include <fluidbed/fluid/padded_layout.hpp>

#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

namespace fluidbed::fluid {

class GhostCells {
 public:
  struct FaceSetup {
    Face face;
    int axis, b, c;          // normal axis and the two transverse axes
    real sigma;              // +1 on an upper face, -1 on a lower one (outward normal = sigma e_axis)
    Index face_cells;        // cells[b] * cells[c]
    Index aux_offset;        // first auxiliary value of this face (LODI only)
    // exp(g_a (x_to - x_from)/a^2) for ghost layer m = 1, 2 (index m - 1):
    std::array<real, 2> ghost_from_mirror, face_from_mirror, ghost_from_face;
    BoundaryCondition bc;
  };

  GhostCells() = default;
  GhostCells(const PaddedLayout& layout, const Grid& grid, const Boundaries& boundaries, real sound_speed_squared,
             const Vec3& gravity)
      : layout_(layout), a2_(sound_speed_squared), a_(std::sqrt(sound_speed_squared)) {
    boundaries.validate(grid);
    for (int axis = 0; axis < 3; ++axis) {
      if (!layout.active[axis]) continue;
      const auto tr = transverse_axes(axis);
      for (int side = 0; side < 2; ++side) {
        FaceSetup f{face_of(axis, side == 1), axis, tr[0], tr[1], side == 1 ? 1.0 : -1.0,
                    layout.cells[tr[0]] * layout.cells[tr[1]], aux_size_, {}, {}, {}, *boundaries.at(face_of(axis, side == 1))};
        const real half_cell = gravity[axis] * grid.spacing[axis] / (2.0 * a2_);  // ln of the level ratio per dx/2
        for (int m = 1; m <= 2; ++m) {
          const real halves = f.sigma * (2 * m - 1);
          f.ghost_from_mirror[m - 1] = std::exp(2.0 * halves * half_cell);
          f.face_from_mirror[m - 1] = std::exp(halves * half_cell);
          f.ghost_from_face[m - 1] = std::exp(halves * half_cell);
        }
        if (std::holds_alternative<RelaxedLodiOutlet>(f.bc)) aux_size_ += f.face_cells;
        faces_.push_back(f);
      }
    }
    boundary_density_.assign(faces_.size(), ArrayX());
    for (std::size_t n = 0; n < faces_.size(); ++n) boundary_density_[n].setZero(faces_[n].face_cells);
  }

  Index aux_size() const { return aux_size_; }
  const std::vector<FaceSetup>& faces() const { return faces_; }

  // Initial incoming invariants of the LODI outlets: J_in = -a ln(p_inf/a^2) (gas at rest outside).
  void initial_aux(real* aux) const {
    for (const auto& f : faces_)
      if (const auto* lodi = std::get_if<RelaxedLodiOutlet>(&f.bc))
        for (Index q = 0; q < f.face_cells; ++q) aux[f.aux_offset + q] = -a_ * std::log(lodi->params.ambient_pressure / a2_);
  }

  // Ghost values for time `time`; dJ_in/dt of the LODI outlets into aux_rate.
  void fill(GasFields& g, real time, const real* aux, real* aux_rate) {
    for (std::size_t n = 0; n < faces_.size(); ++n) {
      const FaceSetup& f = faces_[n];
      std::visit([&](const auto& bc) { fill_face(bc, f, g, time, aux, aux_rate, boundary_density_[n]); }, f.bc);
    }
  }

  // The boundary-state density rho_b (on the face level) of a characteristic or pressure
  // outlet face, per face cell, from the last fill (zero for other kinds).
  const ArrayX& boundary_density(std::size_t face_slot) const { return boundary_density_[face_slot]; }

  // Padded index of (along the normal, tb, tc).
  Index index(const FaceSetup& f, Index along, Index tb, Index tc) const {
    std::array<Index, 3> x{};
    x[f.axis] = along;
    x[f.b] = tb;
    x[f.c] = tc;
    return layout_.at(x);
  }
  // Ghost layer m (1 nearest the face), its mirror interior cell, and its periodic source.
  Index ghost(const FaceSetup& f, int m, Index tb, Index tc) const {
    const Index n = layout_.cells[f.axis];
    return index(f, f.sigma > 0 ? n - 1 + m : -m, tb, tc);
  }
  Index mirror(const FaceSetup& f, int m, Index tb, Index tc) const {
    const Index n = layout_.cells[f.axis];
    return index(f, f.sigma > 0 ? n - m : m - 1, tb, tc);
  }
  Index periodic_source(const FaceSetup& f, int m, Index tb, Index tc) const {
    const Index n = layout_.cells[f.axis];
    return index(f, f.sigma > 0 ? m - 1 : n - m, tb, tc);
  }

 private:
  template <class Body>
  void for_face_cells(const FaceSetup& f, Body&& body) const {
    for (Index tc = 0; tc < layout_.cells[f.c]; ++tc)
      for (Index tb = 0; tb < layout_.cells[f.b]; ++tb) body(tb, tc, tb + layout_.cells[f.b] * tc);
  }

  // Walls: density zero-gradient on the hydrostatic level; normal velocity mirrored;
  // tangential velocity copied (free slip) or mirrored (no slip).
  void fill_wall(const FaceSetup& f, GasFields& g, bool no_slip) const {
    for_face_cells(f, [&](Index tb, Index tc, Index) {
      for (int m = 1; m <= layout_.ghosts[f.axis]; ++m) {
        const Index gi = ghost(f, m, tb, tc), mi = mirror(f, m, tb, tc);
        g.density[gi] = g.density[mi] * f.ghost_from_mirror[m - 1];
        g.voidage[gi] = g.voidage[mi];
        for (int d = 0; d < 3; ++d)
          g.velocity[d][gi] = (d == f.axis || no_slip) ? -g.velocity[d][mi] : g.velocity[d][mi];
      }
    });
  }
  void fill_face(const FreeSlipWall&, const FaceSetup& f, GasFields& g, real, const real*, real*, ArrayX&) const {
    fill_wall(f, g, false);
  }
  void fill_face(const NoSlipWall&, const FaceSetup& f, GasFields& g, real, const real*, real*, ArrayX&) const {
    fill_wall(f, g, true);
  }
  void fill_face(const Periodic&, const FaceSetup& f, GasFields& g, real, const real*, real*, ArrayX&) const {
    for_face_cells(f, [&](Index tb, Index tc, Index) {
      for (int m = 1; m <= layout_.ghosts[f.axis]; ++m) {
        const Index gi = ghost(f, m, tb, tc), si = periodic_source(f, m, tb, tc);
        g.density[gi] = g.density[si];
        g.voidage[gi] = g.voidage[si];
        for (int d = 0; d < 3; ++d) g.velocity[d][gi] = g.velocity[d][si];
      }
    });
  }
  // Face velocity u_b = U(t)/eps_face into the domain, imposed as the mean of ghost and mirror.
  void fill_face(const MassFlowInlet& inlet, const FaceSetup& f, GasFields& g, real time, const real*, real*,
                 ArrayX&) const {
    const real superficial = inlet.superficial_velocity(time);
    for_face_cells(f, [&](Index tb, Index tc, Index) {
      const real u_face = -f.sigma * superficial / g.voidage[mirror(f, 1, tb, tc)];
      for (int m = 1; m <= layout_.ghosts[f.axis]; ++m) {
        const Index gi = ghost(f, m, tb, tc), mi = mirror(f, m, tb, tc);
        g.density[gi] = g.density[mi] * f.ghost_from_mirror[m - 1];
        g.voidage[gi] = g.voidage[mi];
        for (int d = 0; d < 3; ++d)
          g.velocity[d][gi] = d == f.axis ? 2.0 * u_face - g.velocity[d][mi] : -g.velocity[d][mi];
      }
    });
  }
  // Boundary state from J_out of the first interior cell and a given J_in; ghosts hold it.
  template <class IncomingInvariant>
  void fill_characteristic(const FaceSetup& f, GasFields& g, ArrayX& rho_b, IncomingInvariant&& incoming) const {
    for_face_cells(f, [&](Index tb, Index tc, Index q) {
      const Index i1 = mirror(f, 1, tb, tc);
      const real rho1 = g.density[i1] * f.face_from_mirror[0];
      const real j_out = f.sigma * g.velocity[f.axis][i1] + a_ * std::log(rho1);
      const real j_in = incoming(q);
      const real rho = std::exp((j_out - j_in) / (2.0 * a_));
      const real un = 0.5 * (j_out + j_in);
      rho_b[q] = rho;
      for (int m = 1; m <= layout_.ghosts[f.axis]; ++m) {
        const Index gi = ghost(f, m, tb, tc);
        g.density[gi] = rho * f.ghost_from_face[m - 1];
        g.voidage[gi] = g.voidage[mirror(f, m, tb, tc)];
        for (int d = 0; d < 3; ++d) g.velocity[d][gi] = d == f.axis ? f.sigma * un : g.velocity[d][i1];
      }
    });
  }
  void fill_face(const RiemannOutlet& out, const FaceSetup& f, GasFields& g, real, const real*, real*,
                 ArrayX& rho_b) const {
    const real j_in = out.params.far_field_velocity - a_ * std::log(out.params.ambient_pressure / a2_);
    fill_characteristic(f, g, rho_b, [&](Index) { return j_in; });
  }
  void fill_face(const RelaxedLodiOutlet& out, const FaceSetup& f, GasFields& g, real, const real* aux,
                 real* aux_rate, ArrayX& rho_b) const {
    fill_characteristic(f, g, rho_b, [&](Index q) { return aux[f.aux_offset + q]; });
    const real p_inf = out.params.ambient_pressure;
    for_face_cells(f, [&](Index tb, Index tc, Index q) {
      const Index gi = ghost(f, 1, tb, tc);
      const real mach = f.sigma * g.velocity[f.axis][gi] / a_;
      const real rho = rho_b[q];
      aux_rate[f.aux_offset + q] = out.relaxation_rate(a_, mach) * (a2_ * rho - p_inf) / (rho * a_);
    });
  }
  // p_b on the face: ghost density perturbation mirrored in log space about rho_b, so the face
  // Riemann state has exactly rho_b; velocity copied.
  void fill_face(const PressureOutlet& out, const FaceSetup& f, GasFields& g, real, const real*, real*,
                 ArrayX& rho_b) const {
    const real rho = out.params.pressure / a2_;
    for_face_cells(f, [&](Index tb, Index tc, Index q) {
      rho_b[q] = rho;
      for (int m = 1; m <= layout_.ghosts[f.axis]; ++m) {
        const Index gi = ghost(f, m, tb, tc), mi = mirror(f, m, tb, tc);
        const real rho_mirror = g.density[mi] * f.face_from_mirror[m - 1];
        g.density[gi] = rho * rho / rho_mirror * f.ghost_from_face[m - 1];
        g.voidage[gi] = g.voidage[mi];
        for (int d = 0; d < 3; ++d) g.velocity[d][gi] = g.velocity[d][mi];
      }
    });
  }

  PaddedLayout layout_;
  real a2_ = 1.0, a_ = 1.0;
  std::vector<FaceSetup> faces_;
  std::vector<ArrayX> boundary_density_;
  Index aux_size_ = 0;
};

}  // namespace fluidbed::fluid
