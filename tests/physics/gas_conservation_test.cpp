// Gas mass is conserved to round-off in a closed box over 1e4 steps while the voidage field
// changes every step (the coupling overwrites eps before each rate evaluation; rho is
// recovered as (eps rho)/eps, and the flux form makes the interior faces cancel).
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::fluid;

TEMPLATE_TEST_CASE("closed box conserves gas mass with a moving voidage field", "[fluid][physics][conservation]",
                   Rusanov, Hll) {
  Grid grid;
  grid.cells = {16, 32, 1};
  grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  GasSolver<TestType> gas(grid, all_faces(FreeSlipWall{}));
  auto voidage_at = [&](double t) {
    ArrayX eps(grid.cell_count());
    for (Index c = 0; c < eps.size(); ++c) {
      const auto x = grid.cell_centre(grid.triple(c)[0], grid.triple(c)[1], 0);
      // A "bubble" of eps = 0.4..0.95 sweeping through the box at 2 m/s.
      const double r2 = std::pow((x[0] - 2.7e-3) / 1.5e-3, 2) + std::pow((x[1] - 4e-3 - 2.0 * t) / 3e-3, 2);
      eps[c] = 0.4 + 0.55 * std::exp(-r2);
    }
    return eps;
  };
  gas.set_voidage(voidage_at(0.0));
  gas.set_uniform(1.13);
  const double mass0 = gas.total_mass();
  const double dt = gas.max_stable_dt(0.25);
  for (int n = 0; n < 10000; ++n) {
    gas.voidage() = voidage_at(gas.time());
    gas.step(dt);
  }
  double umax = 0.0;
  for (Index c = 0; c < grid.cell_count(); ++c) umax = std::max(umax, gas.velocity(c).norm());
  const double drift = std::abs(gas.total_mass() / mass0 - 1.0);
  INFO("relative mass change " << drift << " after 1e4 steps; the moving voidage drove |u| up to " << umax << " m/s");
  // 1e-12: round-off of 1e4 steps x 512 cells accumulating as a random walk is ~1e-16 sqrt(5e6) = 2e-13.
  CHECK(drift < 1e-12);
  CHECK(umax > 1e-3);  // the test is not trivial: the gas did move
}
