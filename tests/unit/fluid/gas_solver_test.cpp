// Gas solver set-up and run-time checks: bad input names the parameter, value and range; a
// broken state stops the run naming step, cell and quantity; accessors agree with the state.
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace fluidbed;
using namespace fluidbed::fluid;
using Catch::Contains;

namespace {
Grid paper_grid(Index ny = 20) {
  Grid g;
  g.cells = {12, ny, 1};
  g.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  return g;
}
Boundaries closed() { return all_faces(FreeSlipWall{}); }
}  // namespace

TEST_CASE("bad grid, gas and viscosity parameters are refused", "[fluid][solver][input]") {
  Grid g = paper_grid();
  g.spacing[1] = 0.0;
  CHECK_THROWS_WITH(GasSolver<>(g, closed()), Contains("grid.spacing.y") && Contains("(0, inf)"));
  g = paper_grid();
  g.cells[0] = 0;
  CHECK_THROWS_WITH(GasSolver<>(g, closed()), Contains("grid.cells.x"));
  GasSolver<>::Params p;
  p.eos.temperature = -3.0;
  CHECK_THROWS_WITH(GasSolver<>(paper_grid(), closed(), p), Contains("eos.temperature") && Contains("-3"));
  p = {};
  p.viscosity.viscosity = 0.0;
  CHECK_THROWS_WITH(GasSolver<>(paper_grid(), closed(), p), Contains("viscosity"));
  p = {};
  p.gravity[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(GasSolver<>(paper_grid(), closed(), p), Contains("gravity.y"));
}

TEST_CASE("an unspecified boundary is refused", "[fluid][solver][input]") {
  Boundaries b;
  b.set_axis(0, FreeSlipWall{});
  CHECK_THROWS_WITH(GasSolver<>(paper_grid(), b), Contains("boundary.y_lower"));
}

TEST_CASE("bad density and voidage are refused", "[fluid][solver][input]") {
  GasSolver<> gas(paper_grid(), closed());
  CHECK_THROWS_WITH(gas.set_uniform(0.0), Contains("density") && Contains("(0, inf)"));
  CHECK_THROWS_WITH(gas.set_uniform(-1.13), Contains("density"));
  ArrayX eps = ArrayX::Constant(gas.grid().cell_count(), 0.4);
  eps[5] = 1.2;
  CHECK_THROWS_WITH(gas.set_voidage(eps), Contains("voidage") && Contains("(0, 1]"));
  eps[5] = 0.0;
  CHECK_THROWS_AS(gas.set_voidage(eps), InvalidParameter);
  // The coupling writes voidage() directly: the next rate evaluation names the cell.
  gas.set_uniform(1.13);
  gas.voidage()[13] = -0.1;  // cell (1, 1, 0)
  CHECK_THROWS_WITH(gas.compute_rates(), Contains("gas cell (1,1,0)") && Contains("(0, 1]"));
}

TEST_CASE("a time step above the stability limit is refused with the limit", "[fluid][solver][input]") {
  GasSolver<> gas(paper_grid(), closed());
  gas.set_uniform(1.13);
  const double dt_max = gas.max_stable_dt(gas.cfl_limit());
  gas.compute_rates();
  CHECK_NOTHROW(gas.check_time_step(0.999 * dt_max));
  CHECK_THROWS_WITH(gas.step(1.01 * dt_max), Contains("'dt'") && Contains("stability limit") && Contains("0.2727"));
  CHECK_THROWS_WITH(gas.max_stable_dt(0.5), Contains("cfl") && Contains("0.2727"));
  CHECK_THROWS_AS(gas.step(-1e-7), InvalidParameter);
  // Acoustic limit: dt = C / ((|u| + a)(1/dx + 1/dy)) plus the (here tiny) viscous part.
  const double a = gas.eos().sound_speed();
  CHECK(gas.max_stable_dt(0.2) == Approx(0.2 / (a * (1 / 0.45e-3 + 1 / 0.6e-3))).epsilon(1e-3));
}

TEST_CASE("a negative density or NaN stops the run with step, cell and quantity", "[fluid][solver][abort]") {
  GasSolver<> gas(paper_grid(), closed());
  gas.set_uniform(1.13);
  const double dt = gas.max_stable_dt(0.2);
  gas.step(dt);
  gas.step(dt);
  const Index c = gas.grid().linear(3, 7, 0);
  gas.conserved()[c] = -0.01;
  try {
    gas.step(dt);
    FAIL("no exception");
  } catch (const RunAborted& e) {
    CHECK(e.step() == 2);
    CHECK(e.entity() == "gas cell (3,7,0)");
    CHECK(e.quantity() == "gas density");
  }
  gas.set_uniform(1.13);
  gas.conserved()[2 * gas.grid().cell_count() + c] = std::nan("");
  CHECK_THROWS_WITH(gas.step(dt), Contains("gas cell (3,7,0)") && Contains("gas momentum y"));
}

TEST_CASE("gas that speeds up beyond the step's stability limit stops the run at the fastest cell", "[fluid][solver][abort]") {
  GasSolver<> gas(paper_grid(), closed());
  gas.set_uniform(1.13);
  const double dt = 0.9 * gas.max_stable_dt(gas.cfl_limit());
  gas.step(dt);
  gas.step(dt);
  // A jet of 300 m/s in one cell: (|u| + a) almost doubles, so the same dt is now ~1.8x the limit.
  const Index c = gas.grid().linear(2, 5, 0), C = gas.grid().cell_count();
  gas.conserved()[C + c] = gas.conserved()[c] * 300.0;
  try {
    gas.step(dt);
    FAIL("no exception");
  } catch (const RunAborted& e) {
    CHECK(e.step() == 2);
    CHECK(e.entity() == "gas cell (2,5,0)");
    CHECK(e.quantity() == "gas speed [m/s]");
    CHECK_THAT(e.what(), Contains("exceeds") && Contains("stability limit"));
  }
}

TEST_CASE("accessors return the primitive state of the conserved block", "[fluid][solver]") {
  GasSolver<> gas(paper_grid(4), closed());
  ArrayX eps = ArrayX::Constant(gas.grid().cell_count(), 0.5);
  gas.set_voidage(eps);
  gas.set_uniform(1.2, Vec3(0.1, -0.2, 0.3));
  const Index C = gas.grid().cell_count();
  CHECK(gas.conserved()[0] == Approx(0.6).epsilon(1e-15));           // eps rho
  CHECK(gas.conserved()[C + 0] == Approx(0.06).epsilon(1e-15));      // eps rho u_x
  CHECK(gas.conserved()[3 * C + 5] == Approx(0.18).epsilon(1e-15));  // eps rho u_z
  CHECK(gas.density(3) == Approx(1.2).epsilon(1e-15));
  CHECK(gas.velocity(3)[1] == Approx(-0.2).epsilon(1e-15));
  CHECK(gas.pressure(3) == Approx(1.2 * 287.0 * 298.15).epsilon(1e-15));
  // Changing eps keeps the gas mass: rho = (eps rho)/eps.
  const double mass = gas.total_mass();
  gas.voidage().setConstant(0.4);
  CHECK(gas.density(3) == Approx(1.5).epsilon(1e-15));
  CHECK(gas.total_mass() == mass);
  Matrix3X u;
  gas.fill_velocity(u);
  CHECK(u(2, 7) == Approx(0.3).epsilon(1e-15));
}

TEST_CASE("the paper's dt needs two AB3 substeps (or SSP-RK3) on its 2-D grid", "[fluid][solver][stability]") {
  // SPEC §9: a dt (1/dx + 1/dy) = 0.370 at dt = 3.25e-7 s, above the AB3 + MUSCL limit 0.2727.
  const double paper_dt = 3.25e-7;
  Boundaries b;
  b.set_axis(0, FreeSlipWall{}).set(Face::y_lower, MassFlowInlet({0.00935, 1.0, 0.0}));
  b.set(Face::y_upper, RiemannOutlet({1.0e5, 0.0}));
  GasSolver<> plain(paper_grid(), b);
  plain.set_hydrostatic(1.0e5, plain.grid().upper());
  CHECK_THROWS_WITH(plain.step(paper_dt), Contains("stability limit") && Contains("substeps"));
  GasSolver<>::Params two;
  two.substeps = 2;
  GasSolver<> sub(paper_grid(), b, two);
  sub.set_hydrostatic(1.0e5, sub.grid().upper());
  GasSolver<>::Params rk;
  rk.time_scheme = TimeScheme::ssp_rk3;
  GasSolver<> rk3(paper_grid(), b, rk);
  rk3.set_hydrostatic(1.0e5, rk3.grid().upper());
  for (int n = 0; n < 2000; ++n) {
    sub.step(paper_dt);
    rk3.step(paper_dt);
  }
  CHECK(sub.step_count() == 4000);
  CHECK(sub.time() == Approx(2000 * paper_dt).epsilon(1e-12));
  // The inlet has ramped to 1 m/s^2 * 0.65 ms = 6.5e-4 m/s; both integrations agree on the flow.
  const Index c = sub.grid().linear(5, 2, 0);
  CHECK(sub.velocity(c)[1] == Approx(rk3.velocity(c)[1]).epsilon(0.02));
  CHECK(sub.velocity(c)[1] > 1e-4);
  GasSolver<>::Params bad;
  bad.substeps = 0;
  CHECK_THROWS_WITH(GasSolver<>(paper_grid(), b, bad), Contains("substeps"));
}

TEST_CASE("a step reusing the force-free rates of t_n gives the bits of a step computing them again", "[fluid][solver]") {
  // CoupledScene's pattern: rates at t_n with no external force (for the pressure gradient),
  // then a force, then the step. The inlet and the outlet's boundary state (aux) and two
  // sub-steps are on, so every part of the rates is exercised; the force varies per cell and step.
  Boundaries b;
  b.set_axis(0, FreeSlipWall{}).set(Face::y_lower, MassFlowInlet({0.00935, 1.0, 0.0}));
  b.set(Face::y_upper, RiemannOutlet({1.0e5, 0.0}));
  GasSolver<>::Params two;
  two.substeps = 2;
  GasSolver<> fresh(paper_grid(), b, two), reused(paper_grid(), b, two);
  ArrayX eps(fresh.grid().cell_count());
  for (Index c = 0; c < eps.size(); ++c) eps[c] = 0.4 + 0.5 * double(c % 7) / 7.0;
  for (auto* g : {&fresh, &reused}) {
    g->set_voidage(eps);
    g->set_hydrostatic(1.0e5, g->grid().upper());
  }
  const double dt = 3.25e-7;
  for (int n = 0; n < 300; ++n) {
    for (auto* g : {&fresh, &reused}) {
      g->external_force_density().setZero();
      g->compute_rates();
      for (Index c = 0; c < eps.size(); ++c)
        g->external_force_density().col(c) = Vec3(1e3 * std::sin(0.1 * double(n + c)), -2e3 + double(c), 0.0);
    }
    fresh.step(dt);
    reused.step_reusing_rates(dt);
  }
  CHECK(reused.step_count() == fresh.step_count());
  CHECK(reused.time() == fresh.time());
  CHECK((reused.conserved().array() == fresh.conserved().array()).all());
  CHECK((reused.pressure_gradient().array() == fresh.pressure_gradient().array()).all());
  // Rates computed with a force, or a clock moved since: it computes them (as step() does).
  GasSolver<> plain(paper_grid(), b, two), guarded(paper_grid(), b, two);
  for (auto* g : {&plain, &guarded}) {
    g->set_hydrostatic(1.0e5, g->grid().upper());
    g->external_force_density().setConstant(5.0);
    g->compute_rates();
    g->external_force_density().setConstant(-7.0);
  }
  plain.step(dt);
  guarded.step_reusing_rates(dt);
  guarded.step_reusing_rates(dt);  // the last rates are of the step before: recomputed
  plain.step(dt);
  CHECK((guarded.conserved().array() == plain.conserved().array()).all());
}

namespace {
// Runs `steps` AB3 steps of a perturbed gas (random eps, a velocity field, a per-cell force) on
// `threads` threads of the face sweeps and returns it, for a bit-for-bit comparison.
template <class Gas>
Gas run_threaded(const Grid& grid, const Boundaries& b, int threads, int steps) {
  Gas gas(grid, b);
  gas.set_threads(threads, 0);  // bands on any grid (the default keeps small ones on one thread)
  const Index C = grid.cell_count();
  ArrayX eps(C), rho(C);
  Matrix3X u(3, C);
  for (Index c = 0; c < C; ++c) {
    eps[c] = 0.4 + 0.5 * double((c * 37) % 101) / 101.0;
    rho[c] = 1.2 * (1.0 + 0.01 * std::sin(0.3 * double(c)));
    u.col(c) = Vec3(0.3 * std::cos(0.2 * double(c)), 0.5 + 0.1 * std::sin(0.7 * double(c)), 0.05 * std::cos(double(c)));
  }
  gas.set_voidage(eps);
  gas.set_primitive(rho, u);
  for (Index c = 0; c < C; ++c) gas.external_force_density().col(c) = Vec3(10.0 * std::sin(double(c)), -50.0, 3.0);
  const real dt = 0.5 * gas.max_stable_dt(0.5 * gas.cfl_limit());
  for (int n = 0; n < steps; ++n) gas.step(dt);
  gas.compute_rates();
  return gas;
}
template <class Gas>
void check_same_bits(const Gas& a, const Gas& b) {
  CHECK((a.conserved().array() == b.conserved().array()).all());
  CHECK((a.rates().array() == b.rates().array()).all());
  CHECK((a.pressure_gradient().array() == b.pressure_gradient().array()).all());
  for (Face f : {Face::x_lower, Face::x_upper, Face::y_lower, Face::y_upper, Face::z_lower, Face::z_upper}) {
    if (!a.layout().active[face_axis(f)]) continue;
    CHECK((a.boundary_pressure(f).array() == b.boundary_pressure(f).array()).all());
    CHECK(a.boundary_mass_flow(f) == b.boundary_mass_flow(f));
  }
}
}  // namespace

TEMPLATE_TEST_CASE("the face sweeps on several threads give the one-thread bits", "[fluid][solver][threads]",
                   (GasSolver<Rusanov, Muscl<VanLeer>, NewtonianViscosity>),
                   (GasSolver<Hll, Muscl<Minmod>, Inviscid>)) {
  // Bands of y rows, one per thread (fluid/face_sweep.hpp), here on grids below the default
  // threshold; 3 threads do not divide the rows evenly, and 16 are more threads than the 3-D
  // grid has rows (one band per row). Each face flux and cell sum is the serial one, so any
  // difference is a bug: exact equality.
  SECTION("the paper's 2-D grid with the inlet and the LODI outlet") {
    const Grid grid = paper_grid(208);
    Boundaries b;
    b.set_axis(0, FreeSlipWall{}).set(Face::y_lower, MassFlowInlet({0.00935, 1.0, 0.0}));
    b.set(Face::y_upper, RelaxedLodiOutlet({1.0e5, 0.25, 0.2}));
    const TestType one = run_threaded<TestType>(grid, b, 1, 40);
    for (int t : {2, 3}) {
      INFO("threads " << t);
      check_same_bits(one, run_threaded<TestType>(grid, b, t, 40));
    }
  }
  SECTION("a 3-D box, periodic in x, walls in y, inlet and outlet in z") {
    Grid grid;
    grid.cells = {10, 13, 9};
    grid.spacing = Vec3(1e-3, 1e-3, 1e-3);
    grid.periodic = {true, false, false};
    Boundaries b;
    b.set_axis(0, Periodic{}).set_axis(1, NoSlipWall{}).set(Face::z_lower, MassFlowInlet({0.01, 1.0, 0.0}));
    b.set(Face::z_upper, RiemannOutlet({1.0e5, 0.0}));
    const TestType one = run_threaded<TestType>(grid, b, 1, 30);
    for (int t : {2, 3, 16}) {
      INFO("threads " << t);
      check_same_bits(one, run_threaded<TestType>(grid, b, t, 30));
    }
  }
}

TEST_CASE("a bad thread count for the gas is refused", "[fluid][solver][input]") {
  GasSolver<> gas(paper_grid(), closed());
  CHECK_THROWS_WITH(gas.set_threads(0), Contains("threads") && Contains("0"));
  CHECK_THROWS_WITH(gas.set_threads(2, -1), Contains("min_cells") && Contains("-1"));
}
