// Centroid (particle-centroid method, PCM) voidage scheme: the whole particle volume goes to
// the cell holding its centre, w = 1 (e.g. Hoomans et al. 1996; the cheapest scheme and the
// noisiest, its error is measured against ExactOverlap in bench/micro/voidage_schemes.cpp).
// A sphere whose centre lies just outside a bounded grid (it overlaps a wall) keeps its whole
// volume in the nearest in-grid cell; periodic axes wrap; an axis with one cell is not looked at.
// Tested in tests/unit/voidage/transfer_weights_test.cpp.
#pragma once

#include <fluidbed/voidage/transfer_weights.hpp>

namespace fluidbed::voidage {

struct Centroid {
  static constexpr const char* name = "Centroid";
  struct Params {
    void validate() const {}
  };
  Centroid() = default;
  explicit Centroid(const Params& p) { p.validate(); }

  void build(const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius, TransferWeights& out) const {
    detail::check_inputs(grid, position, radius);
    out.clear(radius.size());
    build_range(grid, position, radius, 0, radius.size(), out);
  }
  // Appends the weights of particles [begin, end) to `out` (inputs already checked).
  void build_range(const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius, Index begin, Index end,
                   TransferWeights& out) const {
    for (Index p = begin; p < end; ++p) {
      Index ijk[3];
      for (int a = 0; a < 3; ++a) {
        const real x = position(a, p);
        detail::check_sphere_on_axis(grid, a, x, radius(p), p);
        const Index cells = grid.cells[a];
        if (cells == 1) {
          ijk[a] = 0;
          continue;
        }
        const Index i = detail::axis_index(grid, a, x);
        ijk[a] = grid.periodic[a] ? grid.wrap(a, i) : (i < 0 ? 0 : (i > cells - 1 ? cells - 1 : i));
      }
      out.push(grid.linear(ijk[0], ijk[1], ijk[2]), 1.0);
      out.close_particle();
    }
  }
};

}  // namespace fluidbed::voidage
