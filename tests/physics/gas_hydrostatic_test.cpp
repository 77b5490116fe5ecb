// Well-balanced check of SPEC §3.1: a gas at rest with a random voidage field eps(x) and
// gravity stays at rest, |u| < 1e-10 m/s after 1e4 steps, for every boundary kind. Without
// the shared face eps (flux and p grad eps source) and the hydrostatic reconstruction, the
// voidage jumps would drive spurious currents of order (p/rho) (d eps/eps) dt/dx ~ 1 m/s per step.
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {

template <class Gas>
double max_speed_after(Gas& gas, int steps, double courant) {
  const double dt = gas.max_stable_dt(courant);
  for (int n = 0; n < steps; ++n) gas.step(dt);
  double umax = 0.0;
  for (Index c = 0; c < gas.grid().cell_count(); ++c) umax = std::max(umax, gas.velocity(c).norm());
  return umax;
}

ArrayX random_voidage(Index count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> eps(0.35, 1.0);
  ArrayX e(count);
  for (Index c = 0; c < count; ++c) e[c] = eps(rng);
  return e;
}

}  // namespace

TEST_CASE("gas at rest in a random voidage field under gravity stays at rest (2-D bed)", "[fluid][physics][hydrostatic]") {
  Grid grid;
  grid.cells = {12, 64, 1};
  grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  const double p_top = 1.0e5;
  const Vec3 top(0.0, grid.upper()[1], 0.0);
  auto check = [&](const Boundaries& b, const char* name) {
    GasSolver<> gas(grid, b);
    gas.set_voidage(random_voidage(grid.cell_count(), 11));
    gas.set_hydrostatic(p_top, top);
    const double umax = max_speed_after(gas, 10000, 0.25);
    INFO(name << ": max |u| after 1e4 steps = " << umax << " m/s");
    CHECK(umax < 1e-10);
    // The pressure gradient the particles will see is the hydrostatic one, rho g.
    gas.compute_rates();
    const Index c = grid.linear(5, 30, 0);
    CHECK(gas.pressure_gradient()(1, c) == Approx(-9.81 * gas.density(c)).epsilon(1e-6));
    // Round-off of the face pressures: a few ulp(1e5 Pa) / dx = ~1e-7 Pa/m (rho g = 11 Pa/m).
    CHECK(gas.pressure_gradient()(0, c) == Approx(0.0).margin(1e-6));
  };
  Boundaries b;
  b.set_axis(0, FreeSlipWall{}).set(Face::y_lower, FreeSlipWall{}).set(Face::y_upper, RiemannOutlet({p_top, 0.0}));
  check(b, "free-slip walls, Riemann outlet");
  b.set_axis(0, NoSlipWall{}).set(Face::y_lower, MassFlowInlet({0.0, 1.0, 0.0})).set(Face::y_upper, RelaxedLodiOutlet({p_top, 0.25, 0.04}));
  check(b, "no-slip walls, closed inlet, LODI outlet");
  b.set(Face::y_upper, PressureOutlet({p_top}));
  check(b, "no-slip walls, closed inlet, fixed-pressure outlet");
}

TEST_CASE("gas at rest in a random voidage field under oblique gravity stays at rest (3-D box)", "[fluid][physics][hydrostatic]") {
  Grid grid;
  grid.cells = {8, 8, 8};
  grid.spacing = Vec3(0.5e-3, 0.6e-3, 0.7e-3);
  GasSolver<>::Params params;
  params.gravity = Vec3(3.0, -9.81, 1.5);
  GasSolver<> gas(grid, all_faces(FreeSlipWall{}), params);
  gas.set_voidage(random_voidage(grid.cell_count(), 5));
  gas.set_hydrostatic(1.0e5, Vec3::Zero());
  const double umax = max_speed_after(gas, 10000, 0.25);
  INFO("max |u| after 1e4 steps = " << umax << " m/s");
  CHECK(umax < 1e-10);
}
