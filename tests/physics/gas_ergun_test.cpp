// Flow through a fixed porous block with a prescribed Ergun momentum sink (SPEC §4 two-fluid
// form, applied through external_force_density as the coupling will apply the drag reaction):
//   f = -beta u,  beta = 150 (1-eps)^2 mu/(eps d^2) + 1.75 (1-eps) rho |u|/d,
// so at steady state -dp/dy = beta U/eps^2 + rho g = Ergun (SPEC §11) + gas weight.
// SPEC §11 reference: d 150 um, eps 0.40, U 0.005 m/s, rho 1.13: 3378.09 Pa/m, 165.53 Pa over 0.049 m.
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {
constexpr double d = 150e-6, mu = 1.8e-5, eps_block = 0.4, U = 0.005;
double beta(double rho, double u) {
  return 150.0 * std::pow(1 - eps_block, 2) * mu / (eps_block * d * d) + 1.75 * (1 - eps_block) * rho * std::abs(u) / d;
}
double ergun_gradient(double rho, double superficial) {
  return 150.0 * std::pow(1 - eps_block, 2) * mu * superficial / (std::pow(eps_block, 3) * d * d) +
         1.75 * (1 - eps_block) * rho * superficial * superficial / (std::pow(eps_block, 3) * d);
}
}  // namespace

TEST_CASE("pressure drop across a porous block follows Ergun", "[fluid][physics][ergun]") {
  // Column of 150 cells of 0.49 mm: 20 free cells, the 100-cell (0.049 m) block, 30 free cells.
  Grid grid;
  grid.cells = {1, 150, 1};
  grid.spacing = Vec3(0.45e-3, 0.49e-3, 1.25e-3);
  const Index j0 = 20, j1 = 120;
  const double a2 = 287.0 * 298.15, p_out = 1.13 * a2;  // rho = 1.13 at the outlet, as in SPEC §11
  Boundaries b;
  b.set(Face::y_lower, MassFlowInlet({U, 10.0, 0.0})).set(Face::y_upper, PressureOutlet({p_out}));
  GasSolver<> gas(grid, b);
  ArrayX eps = ArrayX::Ones(grid.cell_count());
  for (Index j = j0; j < j1; ++j) eps[j] = eps_block;
  gas.set_voidage(eps);
  gas.set_hydrostatic(p_out, Vec3(0.0, grid.upper()[1], 0.0));
  // The drag relaxation beta/(eps rho) = 2.4e5 1/s shifts the AB3 eigenvalues left; C = 0.2
  // keeps lambda dt = 0.08 and the acoustic part inside the region.
  const double dt = gas.max_stable_dt(0.2);
  while (gas.time() < 0.06) {  // ~9 times the plenum + block filling time (6.5 ms)
    for (Index j = j0; j < j1; ++j) {
      const double u = gas.velocity(j)[1];
      gas.external_force_density()(1, j) = -beta(gas.density(j), u) * u;
    }
    gas.step(dt);
  }
  gas.compute_rates();
  const Index mid = (j0 + j1) / 2;
  const double rho_mid = gas.density(mid), superficial_mid = eps_block * gas.velocity(mid)[1];
  const double length = (j1 - j0) * grid.spacing[1];
  const double dp = gas.pressure(j0 - 1) - gas.pressure(j1);
  // Probes sit half a cell outside the block: the gas weight acts over length + dy.
  const double expected = ergun_gradient(rho_mid, superficial_mid) * length + rho_mid * 9.81 * (length + grid.spacing[1]);
  INFO("dp = " << dp << " Pa, Ergun + gas weight " << expected << " Pa, U in block " << superficial_mid
               << " m/s, inflow " << -gas.boundary_mass_flow(Face::y_lower) << " kg/s, outflow "
               << gas.boundary_mass_flow(Face::y_upper) << " kg/s");
  // 1 %: the target. The error comes from the eps jumps at the block's ends, where the
  // face voidage is the mean 0.7 of the two cells: measured -0.6 % with 100 block cells and
  // -0.1 % with 200 (docs/gas-solver.md); the 0.17 % density change across the block is taken
  // into account by using the mid-block state.
  CHECK(dp == Approx(expected).epsilon(0.01));
  // SPEC §11: 165.53 Pa over 0.049 m at U = 0.005 m/s (steady state reached: U = the inlet's).
  CHECK(superficial_mid == Approx(U).epsilon(1e-3));
  CHECK(gas.boundary_mass_flow(Face::y_upper) == Approx(-gas.boundary_mass_flow(Face::y_lower)).epsilon(1e-3));
  CHECK(dp - rho_mid * 9.81 * (length + grid.spacing[1]) == Approx(165.53).epsilon(0.01));
}
