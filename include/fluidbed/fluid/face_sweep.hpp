// The finite-volume residual of the gas solver (equations and the well-balanced form in
// gas_solver.hpp): one sweep per active axis over lines of faces (x fastest, so every inner
// loop is contiguous), reconstruction + numerical flux + viscous flux per face into a line
// buffer, then flux differences, the pressure force -eps_i (P_+ - P_-)/dx + gravity per cell
// and the cell pressure gradient (P_+ - P_-)/dx the particles see. Boundary-face pressures and
// mass fluxes are kept for diagnostics.
// Threads: run() cuts the cells into bands of y rows, one per thread, each swept in every
// direction by its own thread with its own face lines (the face line at a band's edge is
// computed by both neighbours). Every face flux and every cell's sum is the serial one, in
// the same order, so the rates are the same bits for any thread count (tested).
// Checked by every test of tests/physics/gas_*_test.cpp; cost in bench/gas_step.cpp.
#pragma once

#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/boundary.hpp>
#include <fluidbed/fluid/flux.hpp>
#include <fluidbed/fluid/ghost_cells.hpp>
#include <fluidbed/fluid/padded_layout.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fluidbed::fluid {

// Where a sweep writes: rates of the conserved block (4 C), grad p (3 x C), per boundary face
// (slot order of GhostCells::faces()) the face pressure [Pa] and the mass flux along +axis [kg m^-2 s^-1].
struct SweepOutput {
  real* rates;
  Matrix3X* gradient;
  std::vector<ArrayX>* boundary_pressure;
  std::vector<ArrayX>* boundary_mass_flux;
  const std::array<int, 6>* face_slot;
};

template <class Flux, class Reconstruction, class Viscosity>
class FaceSweep {
 public:
  FaceSweep() = default;
  FaceSweep(const PaddedLayout& layout, const Grid& grid, real sound_speed_squared, const Vec3& gravity,
            const Viscosity& viscosity)
      : layout_(layout), viscosity_(viscosity), a2_(sound_speed_squared), a_(std::sqrt(sound_speed_squared)) {
    for (int a = 0; a < 3; ++a) {
      inv_dx_[a] = 1.0 / grid.spacing[a];
      half_level_[a] = std::exp(gravity[a] * grid.spacing[a] / (2.0 * a2_));
      level_[a] = half_level_[a] * half_level_[a];
    }
    zeros_.setZero(layout.size());
    if constexpr (Viscosity::enabled)
      for (int b = 0; b < 3; ++b)
        if (layout.active[b])
          for (int d = 0; d < 3; ++d) cell_gradient_[3 * b + d].setZero(layout.size());
  }

  // Adds the flux and source terms to out.rates (which the caller pre-fills with the body
  // forces), on `threads` threads (bands of y rows, at most one per row; the same bits for any
  // count). The caller decides whether a grid pays for a team (GasSolver::set_threads).
  void run(const GasFields& g, const GhostCells& ghosts, const SweepOutput& out, int threads = 1) {
    const int team = static_cast<int>(std::max<Index>(1, std::min<Index>(threads, layout_.cells[1])));
    if (static_cast<int>(lines_.size()) < team) {
      const Index length = std::max(layout_.padded[0] * layout_.cells[1], layout_.cells[0] + 1);
      lines_.resize(static_cast<std::size_t>(team));
      for (auto& pair : lines_)
        for (auto& line : pair) line.resize(length);
    }
    if (team == 1) {
      band(g, ghosts, out, 0, 1);
      return;
    }
#ifdef _OPENMP
#pragma omp parallel num_threads(team)
    band(g, ghosts, out, omp_get_thread_num(), omp_get_num_threads());
#else
    for (int t = 0; t < team; ++t) band(g, ghosts, out, t, team);  // unreachable without OpenMP
#endif
  }

 private:
  struct FaceLine {
    ArrayX mass, pressure;
    std::array<ArrayX, 3> momentum;
    void resize(Index n) {
      mass.setZero(n);
      pressure.setZero(n);
      for (auto& m : momentum) m.setZero(n);
    }
  };

  // Constants of one axis for the face kernel.
  struct AxisConstants {
    Index stride;
    real level, inverse_level, half_level, inverse_half_level;  // G, 1/G, H, 1/H
    real a2, a, inv_dx;
  };

  // Fluxes through `count` faces of normal Axis whose left cells are left0, left0 + 1, ...
  template <int Axis>
  void face_line(const GasFields& g, Index left0, Index count, FaceLine& out) const {
    const AxisConstants k{layout_.stride[Axis], level_[Axis], 1.0 / level_[Axis], half_level_[Axis],
                          1.0 / half_level_[Axis], a2_, a_, inv_dx_[Axis]};
    // d u_Axis/d x_b and d u_b/d x_b for the two other axes (a zero field on a collapsed one).
    const real* along[3] = {zeros_.data(), zeros_.data(), zeros_.data()};
    const real* diagonal[3] = {zeros_.data(), zeros_.data(), zeros_.data()};
    if constexpr (Viscosity::enabled)
      for (int b = 0; b < 3; ++b)
        if (b != Axis && layout_.active[b]) {
          along[b] = cell_gradient_[3 * b + Axis].data();
          diagonal[b] = cell_gradient_[3 * b + b].data();
        }
    face_kernel<Axis>(k, flux_, recon_, viscosity_, left0, count, g.density.data(), g.voidage.data(),
                      g.velocity[0].data(), g.velocity[1].data(), g.velocity[2].data(), along[0], along[1], along[2],
                      diagonal[0], diagonal[1], diagonal[2], out.mass.data(), out.pressure.data(),
                      out.momentum[0].data(), out.momentum[1].data(), out.momentum[2].data());
  }

  // The face loop. Its arrays come in as restrict-qualified parameters (the one aliasing promise
  // both compilers honour) so the loop vectorises without run-time overlap checks; hence the
  // long argument list.
  template <int Axis>
  static void face_kernel(const AxisConstants k, const Flux flux_policy, const Reconstruction recon,
                          const Viscosity viscosity, Index left0, Index count, const real* __restrict rho,
                          const real* __restrict eps, const real* __restrict u0, const real* __restrict u1,
                          const real* __restrict u2, const real* __restrict ga0, const real* __restrict ga1,
                          const real* __restrict ga2, const real* __restrict gd0, const real* __restrict gd1,
                          const real* __restrict gd2, real* __restrict out_mass, real* __restrict out_pressure,
                          real* __restrict out_m0, real* __restrict out_m1,
                          real* __restrict out_m2) {
    const Index s = k.stride;
    for (Index f = 0; f < count; ++f) {
      const Index L = left0 + f, R = L + s;
      const real eps_face = 0.5 * (eps[L] + eps[R]);
      const real vl[3] = {u0[L], u1[L], u2[L]}, vr[3] = {u0[R], u1[R], u2[R]};
      FaceState left, right;
      if constexpr (Reconstruction::second_order) {
        // Density on the hydrostatic level of each cell: at rest under gravity the slopes vanish.
        const real rl = rho[L], rr = rho[R];
        const real slope_l = recon.slope(rl - rho[L - s] * k.level, rr * k.inverse_level - rl);
        const real slope_r = recon.slope(rr - rl * k.level, rho[R + s] * k.inverse_level - rr);
        left.density = (rl + 0.5 * slope_l) * k.half_level;
        right.density = (rr - 0.5 * slope_r) * k.inverse_half_level;
        const real vll[3] = {u0[L - s], u1[L - s], u2[L - s]}, vrr[3] = {u0[R + s], u1[R + s], u2[R + s]};
        for (int d = 0; d < 3; ++d) {
          left.velocity[d] = vl[d] + 0.5 * recon.slope(vl[d] - vll[d], vr[d] - vl[d]);
          right.velocity[d] = vr[d] - 0.5 * recon.slope(vr[d] - vl[d], vrr[d] - vr[d]);
        }
      } else {
        left.density = rho[L] * k.half_level;
        right.density = rho[R] * k.inverse_half_level;
        for (int d = 0; d < 3; ++d) {
          left.velocity[d] = vl[d];
          right.velocity[d] = vr[d];
        }
      }
      FaceFlux flux = flux_policy.template flux<Axis>(eps_face, left, right, k.a2, k.a);
      // The pressure acts in the cell as -eps_i grad p (source_kernel), not through the flux.
      flux.momentum[Axis] -= eps_face * flux.pressure;
      if constexpr (Viscosity::enabled) {
        const real normal[3] = {(vr[0] - vl[0]) * k.inv_dx, (vr[1] - vl[1]) * k.inv_dx, (vr[2] - vl[2]) * k.inv_dx};
        const real along[3] = {0.5 * (ga0[L] + ga0[R]), 0.5 * (ga1[L] + ga1[R]), 0.5 * (ga2[L] + ga2[R])};
        const real diagonal[3] = {0.5 * (gd0[L] + gd0[R]), 0.5 * (gd1[L] + gd1[R]), 0.5 * (gd2[L] + gd2[R])};
        viscosity.template add_flux<Axis>(eps_face, normal, along, diagonal, flux.momentum);
      }
      out_mass[f] = flux.mass;
      out_pressure[f] = flux.pressure;
      out_m0[f] = flux.momentum[0];
      out_m1[f] = flux.momentum[1];
      out_m2[f] = flux.momentum[2];
    }
  }

  // Cells c0.., p0.. (interior and padded indices of a line of n cells) between face lines lo and hi.
  template <int Axis>
  void accumulate(const GasFields& g, Index c0, Index p0, Index n, const FaceLine& lo, Index lo_off,
                  const FaceLine& hi, Index hi_off, const SweepOutput& out) const {
    const Index C = layout_.interior_count();
    real* r = out.rates + c0;
    accumulate_kernel(n, inv_dx_[Axis], lo.mass.data() + lo_off, hi.mass.data() + hi_off,
                      lo.momentum[0].data() + lo_off, hi.momentum[0].data() + hi_off, lo.momentum[1].data() + lo_off,
                      hi.momentum[1].data() + hi_off, lo.momentum[2].data() + lo_off, hi.momentum[2].data() + hi_off,
                      lo.pressure.data() + lo_off, hi.pressure.data() + hi_off, r, r + C, r + 2 * C, r + 3 * C,
                      out.gradient->data() + 3 * c0 + Axis);
    source_kernel(n, half_level_[Axis], a2_ * inv_dx_[Axis], inv_dx_[Axis], g.density.data() + p0,
                  g.voidage.data() + p0, lo.pressure.data() + lo_off, hi.pressure.data() + hi_off, r + (Axis + 1) * C);
  }

  // Flux differences and grad p of a line of n cells between its lower and upper faces.
  static void accumulate_kernel(Index n, real inv, const real* __restrict lo_mass,
                                const real* __restrict hi_mass, const real* __restrict lo_m0,
                                const real* __restrict hi_m0, const real* __restrict lo_m1,
                                const real* __restrict hi_m1, const real* __restrict lo_m2,
                                const real* __restrict hi_m2, const real* __restrict lo_p, const real* __restrict hi_p,
                                real* __restrict mass, real* __restrict m0, real* __restrict m1, real* __restrict m2,
                                real* __restrict gradient /* stride 3 */) {
    for (Index i = 0; i < n; ++i) {
      mass[i] += (lo_mass[i] - hi_mass[i]) * inv;
      m0[i] += (lo_m0[i] - hi_m0[i]) * inv;
      m1[i] += (lo_m1[i] - hi_m1[i]) * inv;
      m2[i] += (lo_m2[i] - hi_m2[i]) * inv;
      gradient[3 * i] = (hi_p[i] - lo_p[i]) * inv;
    }
  }
  // The well-balanced pressure + gravity force (gas_solver.hpp) of a line of cells:
  // eps_i [p_i (H - 1/H) - (P_+ - P_-)] / dx.
  static void source_kernel(Index n, real half_level, real a2_inv_dx, real inv_dx, const real* __restrict rho,
                            const real* __restrict eps, const real* __restrict lo_p, const real* __restrict hi_p,
                            real* __restrict momentum) {
    const real level_difference = half_level - 1.0 / half_level;
    for (Index i = 0; i < n; ++i) momentum[i] += eps[i] * (a2_inv_dx * rho[i] * level_difference - (hi_p[i] - lo_p[i]) * inv_dx);
  }

  void store_boundary(const SweepOutput& out, Face face, Index q, const FaceLine& line, Index f) const {
    const int s = (*out.face_slot)[static_cast<int>(face)];
    (*out.boundary_pressure)[s][q] = line.pressure[f];
    (*out.boundary_mass_flux)[s][q] = line.mass[f];
  }

  // Band `t` of `team`: rows [j0, j1) of y in every z plane, swept in x, y and z in that order
  // (the serial order of each cell's sums). Inside an OpenMP team the viscous gradients of all
  // bands are complete (barrier) before any band's faces read them.
  void band(const GasFields& g, const GhostCells& ghosts, const SweepOutput& out, int t, int team) {
    const Index rows = layout_.cells[1];
    const Index j0 = rows * t / team, j1 = rows * (t + 1) / team;
    std::array<FaceLine, 2>& lines = lines_[static_cast<std::size_t>(t)];
    if constexpr (Viscosity::enabled) {
      cell_gradients(g, j0, j1);
#ifdef _OPENMP
      if (team > 1) {
#pragma omp barrier
      }
      if (t == 0) gradient_ghosts(ghosts);
      if (team > 1) {
#pragma omp barrier
      }
#else
      gradient_ghosts(ghosts);
#endif
    }
    if (layout_.active[0]) sweep_x(g, out, j0, j1, lines[0]);
    if (layout_.active[1]) sweep_yz<1>(g, out, j0, j1, lines);
    if (layout_.active[2]) sweep_yz<2>(g, out, j0, j1, lines);
  }

  // All x faces of a z plane in one contiguous run over the padded rows (the few "faces"
  // between the ghost columns of neighbouring rows are computed and ignored): long loops
  // vectorise much better than the 13-face rows of the paper's grid.
  void sweep_x(const GasFields& g, const SweepOutput& out, Index j0, Index j1, FaceLine& line) const {
    const Index n0 = layout_.cells[0];
    for (Index k = 0; k < layout_.cells[2]; ++k) {
      const Index base = layout_.at(-1, j0, k);
      face_line<0>(g, base, layout_.at(n0 - 1, j1 - 1, k) - base + 1, line);
      for (Index j = j0; j < j1; ++j) {
        const Index lower = layout_.at(-1, j, k) - base;  // the x_lower face of row j
        const Index face_cell = j + layout_.cells[1] * k;
        accumulate<0>(g, n0 * face_cell, layout_.at(0, j, k), n0, line, lower, line, lower + 1, out);
        store_boundary(out, Face::x_lower, face_cell, line, lower);
        store_boundary(out, Face::x_upper, face_cell, line, lower + n0);
      }
    }
  }

  // Faces of normal y (Axis 1) or z (Axis 2) of the rows [j0, j1), one line along x at a time;
  // the previous line of faces is kept so each line of cells sees its lower and upper faces.
  // In y a band computes the faces j0..j1 (both its edges) and stores only the domain's.
  template <int Axis>
  void sweep_yz(const GasFields& g, const SweepOutput& out, Index j0, Index j1, std::array<FaceLine, 2>& line) const {
    const Index n0 = layout_.cells[0], n1 = layout_.cells[1], n_axis = layout_.cells[Axis];
    const Index outer_begin = Axis == 1 ? 0 : j0, outer_end = Axis == 1 ? layout_.cells[2] : j1;
    const Index f_begin = Axis == 1 ? j0 : 0, f_end = Axis == 1 ? j1 : n_axis;
    for (Index outer = outer_begin; outer < outer_end; ++outer)
      for (Index f = f_begin; f <= f_end; ++f) {
        FaceLine& cur = line[f % 2];
        const FaceLine& prev = line[(f + 1) % 2];
        const Index j = Axis == 1 ? f - 1 : outer, k = Axis == 1 ? outer : f - 1;  // the cell below the face
        face_line<Axis>(g, layout_.at(0, j, k), n0, cur);
        if (f == 0 || f == n_axis) {
          const Face face = face_of(Axis, f == n_axis);
          for (Index i = 0; i < n0; ++i) store_boundary(out, face, i + n0 * outer, cur, i);
        }
        if (f > f_begin) accumulate<Axis>(g, n0 * (j + n1 * k), layout_.at(0, j, k), n0, prev, 0, cur, 0, out);
      }
  }

  // Central d u_d / d x_b in the interior cells of rows [j0, j1); gradient_ghosts() then copies
  // them into the first ghost layer, so that a boundary face sees the interior cell's
  // tangential derivatives.
  void cell_gradients(const GasFields& g, Index j0, Index j1) {
    for (int b = 0; b < 3; ++b) {
      if (!layout_.active[b]) continue;
      const Index s = layout_.stride[b];
      const real half_inv = 0.5 * inv_dx_[b];
      for (int d = 0; d < 3; ++d)
        for (Index k = 0; k < layout_.cells[2]; ++k)
          for (Index j = j0; j < j1; ++j) {
            const Index p0 = layout_.at(0, j, k);
            central_difference(layout_.cells[0], s, half_inv, g.velocity[d].data() + p0,
                               cell_gradient_[3 * b + d].data() + p0);
          }
    }
  }
  void gradient_ghosts(const GhostCells& ghosts) {
    for (const auto& f : ghosts.faces()) {
      const bool periodic = std::holds_alternative<Periodic>(f.bc);
      for (Index tc = 0; tc < layout_.cells[f.c]; ++tc)
        for (Index tb = 0; tb < layout_.cells[f.b]; ++tb) {
          const Index gi = ghosts.ghost(f, 1, tb, tc);
          const Index si = periodic ? ghosts.periodic_source(f, 1, tb, tc) : ghosts.mirror(f, 1, tb, tc);
          for (auto& field : cell_gradient_)
            if (field.size() > 0) field[gi] = field[si];
        }
    }
  }

  static void central_difference(Index n, Index s, real half_inv, const real* __restrict u, real* __restrict out) {
    for (Index i = 0; i < n; ++i) out[i] = (u[i + s] - u[i - s]) * half_inv;
  }

  PaddedLayout layout_;
  Flux flux_{};
  Reconstruction recon_{};
  Viscosity viscosity_{};
  real a2_ = 1.0, a_ = 1.0;
  std::array<real, 3> inv_dx_{}, half_level_{}, level_{};
  std::vector<std::array<FaceLine, 2>> lines_;  // per thread: the face lines of its band
  std::array<ArrayX, 9> cell_gradient_;  // d u_d / d x_b at [3 b + d] (viscous only)
  ArrayX zeros_;                         // stands in for the gradients of a collapsed axis
};

}  // namespace fluidbed::fluid
