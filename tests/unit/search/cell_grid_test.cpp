// CellGrid: cell widths, clamping and wrapping of cell coordinates, distinct neighbour cells on
// thin and periodic axes; CellBins: a stable counting sort.
#include <fluidbed/search/cell_grid.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

using fluidbed::Index;
using fluidbed::Vec3;
using fluidbed::search::CellBins;
using fluidbed::search::CellGrid;
using fluidbed::search::Domain;

namespace {
Domain box(Vec3 upper, std::array<bool, 3> periodic = {false, false, false}) {
  Domain d;
  d.lower = Vec3(1.0, -2.0, 0.5);
  d.upper = d.lower + upper;
  d.periodic = periodic;
  return d;
}
}  // namespace

TEST_CASE("cells are at least the cutoff wide and tile the box", "[search]") {
  const CellGrid grid(box(Vec3(10.0, 3.3, 0.7)), 1.0, 100000);
  CHECK(grid.counts() == std::array<int, 3>{9, 3, 1});  // 10 / (1 + 1e-9) floors to 9
  for (int a = 0; a < 3; ++a) {
    // A single cell may be thinner than the cutoff: all pairs across it are scanned anyway.
    CHECK((grid.cell_size()(a) >= 1.0 || grid.counts()[a] == 1));
    CHECK(grid.cell_size()(a) * grid.counts()[a] == Approx(grid.domain().length()(a)));
  }
  // The axis with most cells is the slowest (largest stride).
  CHECK(grid.strides()[0] == 3);
  CHECK(grid.strides()[1] == 1);
  CHECK(grid.strides()[2] == 3);  // one cell: its stride never multiplies a non-zero coordinate
  CHECK(grid.cell_count() == 27);
}

TEST_CASE("a huge sparse box gets wider cells, not a huge grid", "[search]") {
  const CellGrid grid(box(Vec3(1000.0, 1000.0, 1000.0)), 1.0, 5000);
  CHECK(grid.cell_count() <= 5000);
  CHECK(grid.cell_size()(0) >= 1.0);
}

TEST_CASE("cell coordinates clamp on bounded axes and wrap on periodic ones", "[search]") {
  const CellGrid grid(box(Vec3(4.0, 4.0, 4.0), {false, true, false}), 1.0, 1000);
  REQUIRE(grid.counts() == std::array<int, 3>{3, 3, 3});
  // x: bounded, lower face at 1.0, cells 4/3 wide.
  CHECK(grid.coordinate(1.0 - 0.2, 0) == 0);
  CHECK(grid.coordinate(1.0 - 50.0, 0) == 0);
  CHECK(grid.coordinate(1.0 + 1.4, 0) == 1);
  CHECK(grid.coordinate(5.0, 0) == 2);
  CHECK(grid.coordinate(5.3, 0) == 2);
  // y: periodic over [-2, 2).
  CHECK(grid.coordinate(-2.0, 1) == 0);
  CHECK(grid.coordinate(2.0, 1) == 0);
  CHECK(grid.coordinate(-2.1, 1) == 2);
  CHECK(grid.coordinate(2.0 + 4.0 * 7 + 1.5, 1) == 1);
  CHECK(grid.coordinate(-2.0 - 4.0 * 3 + 0.1, 1) == 0);
}

TEST_CASE("neighbour cells are distinct on thin and periodic axes", "[search]") {
  for (int n : {1, 2, 3, 5}) {
    for (bool periodic : {false, true}) {
      const CellGrid grid(box(Vec3(n + 0.5, n + 0.5, n + 0.5), {periodic, periodic, periodic}), 1.0, 1000);
      REQUIRE(grid.counts()[0] == n);
      const int per_axis = std::min(n, 3);  // distinct cells within one step on a periodic axis
      std::int32_t cells[27];
      for (std::int32_t c = 0; c < grid.cell_count(); ++c) {
        const int m = grid.neighbour_cells(c, cells);
        const std::set<std::int32_t> unique(cells, cells + m);
        CHECK(static_cast<int>(unique.size()) == m);
        CHECK(unique.count(c) == 1);
        if (periodic) CHECK(m == per_axis * per_axis * per_axis);
        // Symmetry: c is a neighbour of each of its neighbours.
        for (std::int32_t other : unique) {
          std::int32_t back[27];
          const int k = grid.neighbour_cells(other, back);
          CHECK(std::count(back, back + k, c) == 1);
        }
      }
      if (!periodic && n >= 3) {
        // Corner cell: 8 neighbours including itself.
        CHECK(grid.neighbour_cells(0, cells) == 8);
      }
    }
  }
}

TEST_CASE("counting sort is stable and complete", "[search]") {
  CellBins bins;
  bins.cell = {3, 0, 3, 1, 0, 3, 2, 0};
  bins.sort(5);
  CHECK(bins.cell_start == std::vector<std::int32_t>{0, 3, 4, 5, 8, 8});
  CHECK(bins.particle_of == std::vector<std::int32_t>{1, 4, 7, 3, 6, 0, 2, 5});
  for (std::size_t i = 0; i < bins.cell.size(); ++i)
    CHECK(bins.particle_of[static_cast<std::size_t>(bins.rank[i])] == static_cast<std::int32_t>(i));
}
