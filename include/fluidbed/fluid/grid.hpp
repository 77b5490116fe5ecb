// Geometry of a structured, axis-aligned grid of interior cells (no guard cells: a solver
// that needs guards adds them around this). Shared by the gas solver and the voidage
// schemes. A 2-D bed is a grid with one cell across the depth (cells[2] == 1); an axis
// flagged periodic wraps around.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <array>
#include <cmath>
#include <string>

namespace fluidbed::fluid {

struct Grid {
  std::array<Index, 3> cells{1, 1, 1};         // interior cells along x, y, z
  Vec3 origin = Vec3::Zero();                  // lower corner of cell (0,0,0) [m]
  Vec3 spacing = Vec3::Ones();                 // cell size dx, dy, dz [m]
  std::array<bool, 3> periodic{false, false, false};

  void validate() const {
    static const char* axis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      if (cells[a] < 1) throw InvalidParameter(std::string("grid.cells.") + axis[a], static_cast<double>(cells[a]), "[1, inf)");
      require_positive(std::string("grid.spacing.") + axis[a], spacing[a]);
      require_finite(std::string("grid.origin.") + axis[a], origin[a]);
    }
  }

  Index cell_count() const { return cells[0] * cells[1] * cells[2]; }
  real cell_volume() const { return spacing.prod(); }
  Vec3 extent() const { return spacing.cwiseProduct(Vec3(real(cells[0]), real(cells[1]), real(cells[2]))); }
  Vec3 upper() const { return origin + extent(); }

  // Linear index with x fastest.
  Index linear(Index i, Index j, Index k) const { return i + cells[0] * (j + cells[1] * k); }
  std::array<Index, 3> triple(Index c) const {
    return {c % cells[0], (c / cells[0]) % cells[1], c / (cells[0] * cells[1])};
  }
  Vec3 cell_lower(Index i, Index j, Index k) const {
    return origin + Vec3(real(i) * spacing[0], real(j) * spacing[1], real(k) * spacing[2]);
  }
  Vec3 cell_centre(Index i, Index j, Index k) const { return cell_lower(i, j, k) + 0.5 * spacing; }

  // Cell index along `axis` holding coordinate x; may lie outside [0, cells) (no wrap, no clamp).
  Index axis_cell(int axis, real x) const {
    return static_cast<Index>(std::floor((x - origin[axis]) / spacing[axis]));
  }
  // Wraps an axis index on a periodic axis; returns -1 for an index outside a bounded axis.
  Index wrap(int axis, Index i) const {
    const Index n = cells[axis];
    if (i >= 0 && i < n) return i;
    if (!periodic[axis]) return -1;
    const Index m = i % n;
    return m < 0 ? m + n : m;
  }
};

}  // namespace fluidbed::fluid
