// Divided (sub-volume sampling) voidage scheme, in the manner of CFDEMcoupling's "divided":
// each sphere is represented by a fixed set of sub-points of equal volume and a cell's weight
// is the fraction of the sub-points it holds.
// Our sub-point set (own construction): the sphere is split into `radial_shells` shells of equal
// volume (radii R (k/K)^(1/3)); shell k carries `points_per_shell` points at its volume-median
// radius R ((k + 1/2)/K)^(1/3), in directions that are a golden-angle spiral over the upper
// hemisphere (area-uniform: z = (i + 1/2)/(M/2)) and their antipodes, so the point set's
// centroid is exactly the sphere centre. Each shell is turned by the golden angle about z.
// A sphere inside one cell gets weight 1 without looking at its points. Points outside a bounded
// grid are dropped and the rest renormalised (the whole volume is kept); if every point is
// outside, the volume goes to the in-grid cell nearest the centre. Periodic axes wrap; an axis
// with one cell is not cut.
// Tested in tests/unit/voidage/transfer_weights_test.cpp; error against ExactOverlap measured in
// bench/micro/voidage_schemes.cpp.
#pragma once

#include <fluidbed/voidage/transfer_weights.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace fluidbed::voidage {

struct Divided {
  static constexpr const char* name = "Divided";
  struct Params {
    int radial_shells = 3;      // [-] equal-volume shells
    int points_per_shell = 10;  // [-] even: half spiral, half antipodes
    bool inside_one_cell_shortcut = true;
    void validate() const {
      if (radial_shells < 1) throw InvalidParameter("Divided.radial_shells", radial_shells, "[1, 64]");
      if (radial_shells > 64) throw InvalidParameter("Divided.radial_shells", radial_shells, "[1, 64]");
      if (points_per_shell < 2 || points_per_shell % 2 != 0 || points_per_shell > 1024)
        throw InvalidParameter("Divided.points_per_shell", points_per_shell, "an even number in [2, 1024]");
    }
  };
  Divided() : Divided(Params{}) {}
  explicit Divided(const Params& p) : params(p) {
    p.validate();
    const real golden_angle = pi * (3.0 - std::sqrt(5.0));
    const int half = p.points_per_shell / 2;
    offsets_.resize(3, p.radial_shells * p.points_per_shell);
    int q = 0;
    for (int k = 0; k < p.radial_shells; ++k) {
      const real r = std::cbrt((k + 0.5) / p.radial_shells);
      for (int i = 0; i < half; ++i) {
        const real z = (i + 0.5) / half;
        const real rho = std::sqrt(1.0 - z * z);
        const real phi = golden_angle * (i + k * half + k);
        const Vec3 dir(rho * std::cos(phi), rho * std::sin(phi), z);
        offsets_.col(q++) = r * dir;
        offsets_.col(q++) = -r * dir;
      }
    }
  }

  // Sub-point offsets from the centre of a unit sphere (3 x shells*points_per_shell).
  const Matrix3X& unit_offsets() const { return offsets_; }

  void build(const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius, TransferWeights& out) const {
    detail::check_inputs(grid, position, radius);
    out.clear(radius.size());
    build_range(grid, position, radius, 0, radius.size(), out);
  }
  // Appends the weights of particles [begin, end) to `out` (inputs already checked).
  void build_range(const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius, Index begin, Index end,
                   TransferWeights& out) const {
    std::vector<Index> cell;
    std::vector<int> count;
    for (Index p = begin; p < end; ++p) {
      const Vec3 x = position.col(p);
      const real R = radius(p);
      detail::AxisSpan span[3];
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        span[a] = detail::axis_span(grid, a, x[a], R, false, p);
        inside = inside && span[a].first == span[a].last;
      }
      if (inside && params.inside_one_cell_shortcut) {
        out.push(grid.linear(detail::wrapped(grid, 0, span[0].first), detail::wrapped(grid, 1, span[1].first),
                             detail::wrapped(grid, 2, span[2].first)),
                 1.0);
        out.close_particle();
        continue;
      }
      cell.clear();
      count.clear();
      int in_grid = 0;
      for (Index q = 0; q < offsets_.cols(); ++q) {
        Index ijk[3];
        bool keep = true;
        for (int a = 0; a < 3 && keep; ++a) {
          if (!span[a].cut) {
            ijk[a] = 0;
            continue;
          }
          const Index i = detail::axis_index(grid, a, x[a] + R * offsets_(a, q));
          ijk[a] = grid.wrap(a, i);  // -1 outside a bounded axis
          keep = ijk[a] >= 0;
        }
        if (!keep) continue;
        const Index c = grid.linear(ijk[0], ijk[1], ijk[2]);
        std::size_t s = 0;
        while (s < cell.size() && cell[s] != c) ++s;
        if (s == cell.size()) {
          cell.push_back(c);
          count.push_back(0);
        }
        ++count[s];
        ++in_grid;
      }
      if (in_grid == 0) {  // a sliver inside the grid holds no sub-point: nearest in-grid cell
        Index ijk[3];
        for (int a = 0; a < 3; ++a) {
          const Index i = span[a].cut ? detail::axis_index(grid, a, x[a]) : 0;
          const Index cells = grid.cells[a];
          ijk[a] = grid.periodic[a] ? grid.wrap(a, i) : (i < 0 ? 0 : (i > cells - 1 ? cells - 1 : i));
        }
        out.push(grid.linear(ijk[0], ijk[1], ijk[2]), 1.0);
      } else {
        for (std::size_t s = 0; s < cell.size(); ++s) out.push(cell[s], real(count[s]) / real(in_grid));
      }
      out.close_particle();
    }
  }

  Params params{};

 private:
  Matrix3X offsets_;
};

}  // namespace fluidbed::voidage
