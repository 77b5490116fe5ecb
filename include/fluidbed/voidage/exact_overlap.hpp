// Exact-overlap voidage scheme, the paper's method: each particle's weight in a cell is the
// exact volume of sphere ∩ cell (SPEC §7, closed form of sphere_cell_overlap.hpp) over the
// sphere's volume in the grid (Khawaja et al. 2012; SPEC §7 step 5).
//   w_pc = |B_p ∩ cell_c| / sum_c' |B_p ∩ cell_c'|   (sum over in-grid cells only)
// A sphere partly outside a bounded grid (overlapping a wall slightly) keeps its whole volume:
// the weights are renormalised over its in-grid cells. Periodic axes wrap.
// Fast paths: a sphere whose bounding interval lies in one cell on every axis gets the single
// weight 1 with no computation; an axis with one cell (a 2-D grid) is not cut at all, so a
// 2-D grid cuts spheres by x and y faces only; a sphere crossing at most one face per axis (any
// sphere smaller than a cell) takes a fixed-size path with at most 8 wedges. In general, along a
// cut axis the faces a sphere crosses are shared by neighbouring cells, so the wedge volumes
// W(t_x, t_y, t_z) are evaluated once per particle for the distinct cut positions and reused.
// On a grid one cell deep, the small-sphere path runs over runs of particles without branching
// on each (exact_overlap_planar.hpp), to the same bits.
// Tested in tests/unit/voidage/transfer_weights_test.cpp (partition of unity, volume
// conservation with wrap and walls, agreement with sphere_box_overlap, fast-path equivalence).
#pragma once

#include <fluidbed/voidage/exact_overlap_planar.hpp>
#include <fluidbed/voidage/sphere_cell_overlap.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace fluidbed::voidage {

struct ExactOverlap {
  static constexpr const char* name = "ExactOverlap";
  struct Params {
    bool inside_one_cell_shortcut = true;  // weight 1 without computation for a sphere inside one cell
    bool cut_single_cell_axes = false;     // true: also cut by the two faces of a one-cell axis
    bool small_sphere_path = true;         // fixed-size path for spheres crossing <= 1 face per axis
    bool planar_batch = true;              // one-cell-deep grid: the same weights over runs (exact_overlap_planar.hpp)
    void validate() const {}
  };
  ExactOverlap() = default;
  explicit ExactOverlap(const Params& p) : params(p) { p.validate(); }

  void build(const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius, TransferWeights& out) const {
    detail::check_inputs(grid, position, radius);
    out.clear(radius.size());
    build_range(grid, position, radius, 0, radius.size(), out);
  }
  // Appends the weights of particles [begin, end) to `out` (inputs already checked).
  void build_range(const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius, Index begin, Index end,
                   TransferWeights& out) const {
    Scratch scratch;
    if (params.planar_batch && params.small_sphere_path && params.inside_one_cell_shortcut &&
        !params.cut_single_cell_axes && detail::PlanarOverlapBatch::applies(grid)) {
      // On the heap: its run arrays are about 50 KB, too much for a small thread stack.
      const std::unique_ptr<detail::PlanarOverlapBatch> batch(new detail::PlanarOverlapBatch);
      batch->build(grid, position, radius, begin, end, out,
                   [&](Index p) { build_one(grid, position.col(p), radius(p), p, scratch, out); });
      return;
    }
    for (Index p = begin; p < end; ++p) build_one(grid, position.col(p), radius(p), p, scratch, out);
  }

  Params params{};

 private:
  // One axis's cells in the span: for each kept cell, up to three (coefficient, cut slot)
  // terms; slot 0 is t = 0, slot m the m-th face crossed (t = |face - x|/R).
  struct AxisCells {
    std::vector<real> face;                // signed (face - x)/R of the faces crossed, index 1..
    std::vector<real> cut;                 // distinct t values
    std::vector<int> term_count;           // per kept cell
    std::vector<real> coefficient;         // 3 per kept cell
    std::vector<int> slot;                 // 3 per kept cell
    std::vector<Index> grid_index;         // per kept cell
  };
  struct Scratch {
    AxisCells axis[3];
    std::vector<real> wedge;               // W over the product of cut slots (NaN = not computed)
    std::vector<Index> cell;
    std::vector<real> volume;
  };

  static void axis_cells(const fluid::Grid& g, int a, real x, real R, const detail::AxisSpan& s, AxisCells& ac) {
    ac.cut.assign(1, 0.0);
    ac.term_count.clear();
    ac.coefficient.clear();
    ac.slot.clear();
    ac.grid_index.clear();
    auto add_terms = [&](int count, const real* c, const int* sl) {
      ac.term_count.push_back(count);
      for (int t = 0; t < 3; ++t) {
        ac.coefficient.push_back(t < count ? c[t] : 0.0);
        ac.slot.push_back(t < count ? sl[t] : 0);
      }
    };
    if (!s.cut) {  // whole sphere in the single layer: indicator 2 G(0)
      const real c[1] = {2.0};
      const int sl[1] = {0};
      add_terms(1, c, sl);
      ac.grid_index.push_back(0);
      return;
    }
    const real inv = 1.0 / R;
    // Faces first+1 .. last in unit-ball coordinates; d[m] for face first+m.
    const Index faces = s.last - s.first;
    ac.face.assign(static_cast<std::size_t>(faces + 1), 0.0);
    for (Index m = 1; m <= faces; ++m) {
      ac.face[static_cast<std::size_t>(m)] = (g.origin[a] + real(s.first + m) * g.spacing[a] - x) * inv;
      ac.cut.push_back(std::fabs(ac.face[static_cast<std::size_t>(m)]));
    }
    for (Index i = s.keep_first; i <= s.keep_last; ++i) {
      const Index m_lo = i - s.first, m_hi = i - s.first + 1;  // face indices bounding cell i
      const bool lo_open = (i == s.first), hi_open = (i == s.last);
      const real lo = lo_open ? -1.0 : ac.face[static_cast<std::size_t>(m_lo)];
      const real hi = hi_open ? 1.0 : ac.face[static_cast<std::size_t>(m_hi)];
      real c[3];
      int sl[3];
      int count = 0;
      auto add = [&](real coefficient, bool open, Index m) {
        if (open) return;                           // t = 1: G(1) is empty
        if (ac.cut[static_cast<std::size_t>(m)] >= 1.0) return;
        c[count] = coefficient;
        sl[count] = static_cast<int>(m);
        ++count;
      };
      if (lo >= 0.0) {
        add(1.0, lo_open, m_lo);
        add(-1.0, hi_open, m_hi);
      } else if (hi >= 0.0) {
        c[0] = 2.0;
        sl[0] = 0;
        count = 1;
        add(-1.0, lo_open, m_lo);
        add(-1.0, hi_open, m_hi);
      } else {
        add(1.0, hi_open, m_hi);
        add(-1.0, lo_open, m_lo);
      }
      add_terms(count, c, sl);
      ac.grid_index.push_back(detail::wrapped(g, a, i));
    }
  }

  // A sphere crossing at most one face per axis (every sphere smaller than a cell): the cell on
  // the centre's side of the face holds 2 G(0) - G(t), the other G(t) (t = |face - x|/R), so at
  // most the 8 wedges W(t or 0, t or 0, t or 0) are needed; an uncut axis contributes 2 G(0).
  void build_small(const fluid::Grid& g, const Vec3& x, real R, const detail::AxisSpan* span, Index p,
                   TransferWeights& out) const {
    real cut[3] = {0.0, 0.0, 0.0};
    int count[3];
    Index index[3][2];
    bool near_first[3];  // the first kept cell is on the centre's side
    bool keep[3][2];
    for (int a = 0; a < 3; ++a) {
      const detail::AxisSpan& s = span[a];
      if (!s.cut || s.first == s.last) {
        count[a] = 1;
        index[a][0] = s.cut ? detail::wrapped(g, a, s.first) : 0;
        keep[a][0] = true;
        near_first[a] = true;
        continue;
      }
      const real d = (g.origin[a] + real(s.last) * g.spacing[a] - x[a]) / R;  // the face between the two
      cut[a] = d < 0.0 ? -d : d;
      count[a] = 2;
      near_first[a] = d >= 0.0;
      for (int c = 0; c < 2; ++c) {
        const Index i = s.first + c;
        keep[a][c] = i >= s.keep_first && i <= s.keep_last;
        index[a][c] = keep[a][c] ? detail::wrapped(g, a, i) : -1;
      }
    }
    // Per axis and cell: coefficient of W at "0" (slot 0) and at "t" (slot 1).
    real c0[3][2], ct[3][2];
    for (int a = 0; a < 3; ++a) {
      if (count[a] == 1) {
        c0[a][0] = 2.0;
        ct[a][0] = 0.0;
        continue;
      }
      const int near = near_first[a] ? 0 : 1;
      const bool cuts = cut[a] < 1.0;
      c0[a][near] = 2.0;
      ct[a][near] = cuts ? -1.0 : 0.0;
      c0[a][1 - near] = 0.0;
      ct[a][1 - near] = cuts ? 1.0 : 0.0;
    }
    // Only the wedges with a non-zero coefficient: slot "t" of an axis the sphere does not cut
    // has none (ct = 0), so a sphere across one face needs 2 wedges, across an edge 4, not 8.
    // The terms left out were exact zeros, so the sums below are the same bits.
    int slots[3];
    for (int a = 0; a < 3; ++a) slots[a] = count[a] == 2 && cut[a] < 1.0 ? 2 : 1;
    real wedge[2][2][2];
    for (int i = 0; i < slots[0]; ++i)
      for (int j = 0; j < slots[1]; ++j)
        for (int k = 0; k < slots[2]; ++k)
          wedge[i][j][k] = detail::unit_octant_wedge(i ? cut[0] : 0.0, j ? cut[1] : 0.0, k ? cut[2] : 0.0);
    Index cells[8];
    real volume[8];
    int kept = 0;
    real total = 0.0;
    for (int k = 0; k < count[2]; ++k)
      for (int j = 0; j < count[1]; ++j)
        for (int i = 0; i < count[0]; ++i) {
          if (!keep[0][i] || !keep[1][j] || !keep[2][k]) continue;
          const real cx[2] = {c0[0][i], ct[0][i]}, cy[2] = {c0[1][j], ct[1][j]}, cz[2] = {c0[2][k], ct[2][k]};
          real v = 0.0;
          for (int si = 0; si < slots[0]; ++si)
            for (int sj = 0; sj < slots[1]; ++sj)
              for (int sk = 0; sk < slots[2]; ++sk) v += cx[si] * cy[sj] * cz[sk] * wedge[si][sj][sk];
          if (v > 1e-15 * (4.0 / 3.0) * pi) {
            cells[kept] = g.linear(index[0][i], index[1][j], index[2][k]);
            volume[kept] = v;
            total += v;
            ++kept;
          }
        }
    if (!(total > 0.0))
      throw RunAborted(-1, "particle " + std::to_string(p), "in-grid volume", total,
                       "sphere does not overlap the bounded grid");
    for (int c = 0; c < kept; ++c) out.push(cells[c], volume[c] / total);
    out.close_particle();
  }

  void build_one(const fluid::Grid& g, const Vec3& x, real R, Index p, Scratch& sc, TransferWeights& out) const {
    // Initialised from axis_span directly: a default-constructed array was zeroed first with a
    // `rep stos` whose start-up cost was 12 % of this function's time (perf, case-1 bed).
    const detail::AxisSpan span[3] = {detail::axis_span(g, 0, x[0], R, params.cut_single_cell_axes, p),
                                      detail::axis_span(g, 1, x[1], R, params.cut_single_cell_axes, p),
                                      detail::axis_span(g, 2, x[2], R, params.cut_single_cell_axes, p)};
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && span[a].first == span[a].last;
    if (inside && params.inside_one_cell_shortcut) {
      out.push(g.linear(detail::wrapped(g, 0, span[0].first), detail::wrapped(g, 1, span[1].first),
                        detail::wrapped(g, 2, span[2].first)),
               1.0);
      out.close_particle();
      return;
    }
    bool small = params.small_sphere_path;
    for (int a = 0; a < 3; ++a) small = small && span[a].last - span[a].first <= 1;
    if (small) {
      build_small(g, x, R, span, p, out);
      return;
    }
    for (int a = 0; a < 3; ++a) axis_cells(g, a, x[a], R, span[a], sc.axis[a]);
    const AxisCells &ax = sc.axis[0], &ay = sc.axis[1], &az = sc.axis[2];
    const std::size_t nx = ax.cut.size(), ny = ay.cut.size(), nz = az.cut.size();
    sc.wedge.assign(nx * ny * nz, std::numeric_limits<real>::quiet_NaN());
    auto wedge = [&](int ix, int iy, int iz) {
      real& w = sc.wedge[(static_cast<std::size_t>(iz) * ny + static_cast<std::size_t>(iy)) * nx + static_cast<std::size_t>(ix)];
      if (std::isnan(w)) w = detail::unit_octant_wedge(ax.cut[ix], ay.cut[iy], az.cut[iz]);
      return w;
    };
    sc.cell.clear();
    sc.volume.clear();
    real total = 0.0;
    for (std::size_t k = 0; k < az.grid_index.size(); ++k)
      for (std::size_t j = 0; j < ay.grid_index.size(); ++j)
        for (std::size_t i = 0; i < ax.grid_index.size(); ++i) {
          real v = 0.0;
          for (int ti = 0; ti < ax.term_count[i]; ++ti)
            for (int tj = 0; tj < ay.term_count[j]; ++tj) {
              const real cxy = ax.coefficient[3 * i + ti] * ay.coefficient[3 * j + tj];
              for (int tk = 0; tk < az.term_count[k]; ++tk)
                v += cxy * az.coefficient[3 * k + tk] * wedge(ax.slot[3 * i + ti], ay.slot[3 * j + tj], az.slot[3 * k + tk]);
            }
          // Cells of the bounding box the sphere misses give 0 up to cancellation (~1e-17 of the
          // unit ball); overlaps below 1e-15 of the sphere are dropped as that noise.
          if (v > 1e-15 * (4.0 / 3.0) * pi) {
            sc.cell.push_back(g.linear(ax.grid_index[i], ay.grid_index[j], az.grid_index[k]));
            sc.volume.push_back(v);
            total += v;
          }
        }
    if (!(total > 0.0))
      throw RunAborted(-1, "particle " + std::to_string(p), "in-grid volume", total,
                       "sphere does not overlap the bounded grid");
    for (std::size_t c = 0; c < sc.cell.size(); ++c) out.push(sc.cell[c], sc.volume[c] / total);
    out.close_particle();
  }
};

}  // namespace fluidbed::voidage
