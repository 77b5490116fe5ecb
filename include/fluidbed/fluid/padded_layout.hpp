// Index arithmetic of a Grid padded with ghost layers on its active axes (those with more
// than one cell); a collapsed axis (one cell: the depth of the paper's 2-D bed) gets no ghosts
// and carries no flux. x is fastest, as in Grid::linear. Used by gas_solver.hpp; tested in
// tests/unit/fluid/padded_layout_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/grid.hpp>

#include <array>

namespace fluidbed::fluid {

struct PaddedLayout {
  std::array<Index, 3> cells{1, 1, 1};    // interior cells per axis
  std::array<Index, 3> ghosts{0, 0, 0};   // ghost layers per side (0 on a collapsed axis)
  std::array<Index, 3> padded{1, 1, 1};   // cells + 2 ghosts
  std::array<Index, 3> stride{1, 1, 1};   // padded index step per axis
  std::array<bool, 3> active{false, false, false};

  PaddedLayout() = default;
  PaddedLayout(const Grid& grid, Index layers) {
    for (int a = 0; a < 3; ++a) {
      cells[a] = grid.cells[a];
      active[a] = cells[a] > 1;
      ghosts[a] = active[a] ? layers : 0;
      padded[a] = cells[a] + 2 * ghosts[a];
    }
    stride = {1, padded[0], padded[0] * padded[1]};
  }

  Index size() const { return padded[0] * padded[1] * padded[2]; }
  Index interior_count() const { return cells[0] * cells[1] * cells[2]; }
  // Padded index of the cell with interior coordinates (i, j, k); ghosts are at -1, -2, n, n+1.
  Index at(Index i, Index j, Index k) const {
    return (i + ghosts[0]) + padded[0] * ((j + ghosts[1]) + padded[1] * (k + ghosts[2]));
  }
  Index at(const std::array<Index, 3>& x) const { return at(x[0], x[1], x[2]); }
  int active_axes() const { return int(active[0]) + int(active[1]) + int(active[2]); }
};

// The two axes across a face of normal `axis`, in increasing order; a face cell (tb, tc) has
// the face-local index tb + cells[b] * tc.
inline std::array<int, 2> transverse_axes(int axis) {
  return axis == 0 ? std::array<int, 2>{1, 2} : (axis == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1});
}

}  // namespace fluidbed::fluid
