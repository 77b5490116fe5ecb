// ExactOverlap's weights on a grid one cell deep (the paper's 2-D gas grid) for spheres that
// cross at most one x face and one y face, computed over runs of particles without branching
// on the particle: every particle gets the same four candidate cells (centre's cell, its x and
// y neighbours across the nearest crossed face, and the diagonal one), with zero volume where
// the sphere does not reach. The scalar path spends most of its time on branches that depend on
// where each sphere sits (inside one cell, across a face, across an edge); here those become
// selects, and only the edge wedge W(t_x, t_y, 0), needed by one particle in ten in case 1, is
// evaluated per particle in a separate loop.
// The arithmetic is ExactOverlap::build_small's, term for term and in the same order, with the
// terms it skips added as exact zeros (x + 0 = x), so the weights are the same bits. A particle
// the batch does not handle (wider than a cell, off the grid, non-finite) is handed to the
// scalar path, in order, which also raises its error.
// Tested in tests/unit/voidage/transfer_weights_test.cpp (bit for bit against the scalar path).
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/core/vector_options.hpp>
#include <fluidbed/fluid/grid.hpp>
#include <fluidbed/voidage/sphere_cell_overlap.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <cmath>
#include <cstddef>

namespace fluidbed::voidage::detail {

class PlanarOverlapBatch {
 public:
  static constexpr Index run = 128;  // particles per run: the run's arrays (44 KB) stay near L1

  // The grid qualifies when it is one cell deep (z is never cut).
  static bool applies(const fluid::Grid& g) { return g.cells[2] == 1; }

  // Appends the weights of particles [begin, end) to out; `scalar(p)` appends particle p's
  // weights by the scalar path (for the particles the batch hands over).
  template <class ScalarPath>
  void build(const fluid::Grid& g, const Matrix3X& position, const ArrayX& radius, Index begin, Index end,
             TransferWeights& out, ScalarPath&& scalar) {
    for (Index b = begin; b < end; b += run) {
      const Index n = end - b < run ? end - b : run;
      candidates(g, position.data() + 3 * b, radius.data() + b, n);
      edge_wedges(n);
      weights(g, n);
      emit(b, n, out, scalar);
    }
  }

 private:
  // Per axis of the run: the two candidate cells' coefficients of W at 0 and at t (ExactOverlap::
  // build_small's c0 and ct), whether each is kept, its grid index, and the cut t.
  struct Axis {
    real c0[2][run], ct[2][run], keep[2][run], index[2][run], t[run], cut[run];
  };
  Axis axis_[2];
  real w0_[run], wx_[run], wy_[run], wxy_[run];
  real volume_[4][run], cell_[4][run], total_[run], scalar_[run];
  Index edge_[run];
  WeightIndex cell_buffer_[4 * run];
  real weight_buffer_[4 * run];

  static constexpr real far_index = 1073741824.0;  // 2^30: beyond it the wrap below is not exact

  FLUIDBED_VECTOR_OPTIONS void candidates(const fluid::Grid& g, const real* x, const real* radius, Index n) {
    for (Index q = 0; q < n; ++q) scalar_[q] = 0.0;
    for (int a = 0; a < 2; ++a) axis_candidates(g, a, x, radius, n, axis_[a]);
    depth_check(g, x, radius, n);
    const real w_centre = unit_octant_wedge(0.0, 0.0, 0.0);
    for (Index q = 0; q < n; ++q) {
      w0_[q] = w_centre;
      wx_[q] = cap_wedge(axis_[0].t[q], axis_[0].cut[q]);
      wy_[q] = cap_wedge(axis_[1].t[q], axis_[1].cut[q]);
    }
  }
  // W(t, 0, 0), the quarter cap, written as unit_octant_wedge evaluates it (same bits); 0 where
  // the axis is not cut (the coefficients there are 0, as the scalar path's omitted terms).
  FLUIDBED_VECTOR_OPTIONS static real cap_wedge(real t, real cut) {
    const real w = pi * (1.0 - t) * (1.0 - t) * (2.0 + t) / 12.0;
    return cut != 0.0 ? w : 0.0;
  }

  // z is not cut, but axis_span still rejects a sphere off a bounded z or non-finite.
  FLUIDBED_VECTOR_OPTIONS void depth_check(const fluid::Grid& g, const real* x, const real* radius, Index n) {
    const real o = g.origin[2], upper = o + g.spacing[2] * real(g.cells[2]);
    const bool periodic = g.periodic[2];
    for (Index q = 0; q < n; ++q) {
      const real z = x[3 * q + 2], R = radius[q];
      const bool on = (z - z == 0.0) & (periodic | ((z + R > o) & (z - R < upper)));
      scalar_[q] += 1.0 - real(on);
    }
  }
  FLUIDBED_VECTOR_OPTIONS void axis_candidates(const fluid::Grid& g, int a, const real* x, const real* radius, Index n,
                                               Axis& ax) {
    const real o = g.origin[a], s = g.spacing[a], cells = real(g.cells[a]);
    const real upper = o + s * cells;
    const bool periodic = g.periodic[a];
    if (g.cells[a] == 1) {  // not cut (axis_span): one candidate, the whole extent's indicator 2 G(0)
      for (Index q = 0; q < n; ++q) {
        const real xa = x[3 * q + a], R = radius[q];
        const bool on = (xa - xa == 0.0) & (periodic | ((xa + R > o) & (xa - R < upper)));
        scalar_[q] += 1.0 - real(on);
        ax.c0[0][q] = 2.0;
        ax.ct[0][q] = 0.0;
        ax.keep[0][q] = 1.0;
        ax.index[0][q] = 0.0;
        ax.c0[1][q] = ax.ct[1][q] = ax.keep[1][q] = ax.index[1][q] = 0.0;
        ax.t[q] = 1.0;
        ax.cut[q] = 0.0;
      }
      return;
    }
    // The conditions are 0/1 reals combined by arithmetic, which is exact on the values here
    // (0, +-1, 2, t). Written as selects, GCC split the loop on them into masked stores, which
    // AMD's cores run microcoded; short-circuit && and || are branches, which keep it scalar.
    for (Index q = 0; q < n; ++q) {
      const real xa = x[3 * q + a], R = radius[q];
      // axis_span's first and last cell, as axis_index computes them.
      const real first = std::floor((xa - R - o) / s), last = std::floor((xa + R - o) / s);
      const real second = first + 1.0;
      const bool on = (xa - xa == 0.0) & (periodic | ((xa + R > o) & (xa - R < upper)));
      const real two = real(last == second), one = real(last == first);
      const real in_first = real(periodic | ((first >= 0.0) & (first <= cells - 1.0)));
      const real in_second = real(periodic | ((second >= 0.0) & (second <= cells - 1.0)));
      // One candidate on a bounded axis is kept unchecked by the scalar path: only in range here.
      const real handled = real(on & (std::fabs(first) < far_index)) * (two + one * in_first);
      scalar_[q] += 1.0 - handled;
      const real d = (o + last * s - xa) / R;  // the face between the two cells, in units of R
      const real t = std::fabs(d);
      const real cuts = two * real(t < 1.0);
      const real near_first = 1.0 - two * real(d < 0.0);
      ax.t[q] = two * t + (1.0 - two);
      ax.cut[q] = cuts;
      // near cell: 2 G(0) - G(t); far cell: G(t) (0 when the face is not within the sphere).
      ax.c0[0][q] = 2.0 * near_first;
      ax.ct[0][q] = cuts * (1.0 - 2.0 * near_first);
      ax.c0[1][q] = 2.0 * two * (1.0 - near_first);
      ax.ct[1][q] = cuts * (2.0 * near_first - 1.0);
      ax.keep[0][q] = one + in_first - one * in_first;
      ax.keep[1][q] = two * in_second;
      // Periodic wrap of an integer-valued index below 2^30 (exact in double).
      const real period = periodic ? cells : 0.0;
      ax.index[0][q] = first - period * std::floor(first / cells);
      ax.index[1][q] = second - period * std::floor(second / cells);
    }
  }

  // W(t_x, t_y, 0) where both axes cut: asin and acos, so out of the vector loop; the particles
  // that need it are listed first, without a branch per particle.
  void edge_wedges(Index n) {
    Index count = 0;
    for (Index q = 0; q < n; ++q) {
      wxy_[q] = 0.0;
      edge_[count] = q;
      count += axis_[0].cut[q] * axis_[1].cut[q] != 0.0 && scalar_[q] == 0.0;
    }
    for (Index e = 0; e < count; ++e) {
      const Index q = edge_[e];
      wxy_[q] = unit_octant_wedge(axis_[0].t[q], axis_[1].t[q], 0.0);
    }
  }

  // The four candidates' volumes in the scalar path's cell order (x fastest), its sum over the
  // kept ones, as build_small: v = sum over (W at 0 | t in x) x (0 | t in y) of cx cy cz W, cz = 2.
  FLUIDBED_VECTOR_OPTIONS void weights(const fluid::Grid& g, Index n) {
    const real nx = real(g.cells[0]);
    const real floor_volume = 1e-15 * (4.0 / 3.0) * pi;
    const Axis &ax = axis_[0], &ay = axis_[1];
    for (Index q = 0; q < n; ++q) {
      real total = 0.0;
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
          real v = 0.0;
          v += ax.c0[i][q] * ay.c0[j][q] * 2.0 * w0_[q];
          v += ax.c0[i][q] * ay.ct[j][q] * 2.0 * wy_[q];
          v += ax.ct[i][q] * ay.c0[j][q] * 2.0 * wx_[q];
          v += ax.ct[i][q] * ay.ct[j][q] * 2.0 * wxy_[q];
          const bool kept = ax.keep[i][q] != 0.0 && ay.keep[j][q] != 0.0 && v > floor_volume;
          volume_[2 * j + i][q] = kept ? v : 0.0;
          cell_[2 * j + i][q] = ax.index[i][q] + nx * ay.index[j][q];  // Grid::linear, exact in double
          total += kept ? v : 0.0;
        }
      total_[q] = total;
    }
  }

  // The kept candidates are written to a run buffer without a branch per candidate (the write
  // index advances by whether it is kept) and appended to `out` in one piece; a particle for
  // the scalar path appends its own weights after the buffer is flushed.
  template <class ScalarPath>
  void emit(Index b, Index n, TransferWeights& out, ScalarPath& scalar) {
    Index k = 0;
    for (Index q = 0; q < n; ++q) {
      if (scalar_[q] != 0.0 || !(total_[q] > 0.0)) {  // the scalar path also raises the error
        flush(out, k);
        scalar(b + q);
        continue;
      }
      const real total = total_[q];
      for (int c = 0; c < 4; ++c) {
        const real v = volume_[c][q];
        cell_buffer_[k] = static_cast<WeightIndex>(cell_[c][q]);
        weight_buffer_[k] = v / total;
        k += v != 0.0;
      }
      out.offsets.push_back(static_cast<WeightIndex>(out.cells.size() + static_cast<std::size_t>(k)));
    }
    flush(out, k);
  }
  void flush(TransferWeights& out, Index& k) const {
    out.cells.insert(out.cells.end(), cell_buffer_, cell_buffer_ + k);
    check_weight_count(out.cells.size());  // past the limit the offsets cast above are wrong: throw
    out.weights.insert(out.weights.end(), weight_buffer_, weight_buffer_ + k);
    k = 0;
  }
};

}  // namespace fluidbed::voidage::detail
