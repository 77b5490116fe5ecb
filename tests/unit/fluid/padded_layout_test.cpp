// Padded layout: ghosts on active axes only, x fastest, consistent with Grid::linear.
#include <fluidbed/fluid/padded_layout.hpp>

#include <catch2/catch.hpp>

using namespace fluidbed;
using namespace fluidbed::fluid;

TEST_CASE("padded layout of the paper's 2-D grid", "[fluid][layout]") {
  Grid grid;
  grid.cells = {12, 208, 1};
  const PaddedLayout layout(grid, 2);
  CHECK(layout.active[0]);
  CHECK(layout.active[1]);
  CHECK_FALSE(layout.active[2]);
  CHECK(layout.padded[0] == 16);  // the paper's "14 with guards" has one guard layer; MUSCL needs two
  CHECK(layout.padded[1] == 212);
  CHECK(layout.padded[2] == 1);
  CHECK(layout.size() == 16 * 212);
  CHECK(layout.at(-2, -2, 0) == 0);
  CHECK(layout.at(0, 0, 0) == 2 + 16 * 2);
  CHECK(layout.at(1, 0, 0) - layout.at(0, 0, 0) == 1);
  CHECK(layout.at(0, 1, 0) - layout.at(0, 0, 0) == layout.stride[1]);
  CHECK(layout.active_axes() == 2);
  CHECK(transverse_axes(1)[0] == 0);
  CHECK(transverse_axes(1)[1] == 2);
}
