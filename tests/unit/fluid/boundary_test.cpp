// Boundary conditions: validation of the face set, the inlet ramp (paper eq. 14), and the ghost
// values each kind writes (boundary.hpp states the equations).
#include <fluidbed/fluid/ghost_cells.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {
constexpr double a2 = 287.0 * 298.15;

Grid small_grid() {
  Grid g;
  g.cells = {4, 3, 1};
  g.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  return g;
}

// Interior cells get distinct values: rho = 1 + 0.01 (i + 4 j), u = (i, j, 0.5) * 0.1, eps = 0.5 + 0.1 i.
GasFields interior_fields(const PaddedLayout& layout) {
  GasFields f;
  f.resize(layout.size());
  for (Index j = 0; j < 3; ++j)
    for (Index i = 0; i < 4; ++i) {
      const Index p = layout.at(i, j, 0);
      f.density[p] = 1.0 + 0.01 * double(i + 4 * j);
      f.velocity[0][p] = 0.1 * double(i);
      f.velocity[1][p] = 0.1 * double(j) + 0.05;
      f.velocity[2][p] = 0.05;
      f.voidage[p] = 0.5 + 0.1 * double(i);
    }
  return f;
}
}  // namespace

TEST_CASE("an unspecified boundary face is an error", "[fluid][boundary]") {
  const Grid g = small_grid();
  Boundaries b;
  b.set_axis(0, FreeSlipWall{});
  b.set(Face::y_lower, FreeSlipWall{});
  CHECK_THROWS_WITH(b.validate(g), Catch::Contains("boundary.y_upper") && Catch::Contains("none was given"));
  b.set(Face::y_upper, NoSlipWall{});
  CHECK_NOTHROW(b.validate(g));  // z is collapsed: no condition needed
}

TEST_CASE("periodic faces come in pairs that agree with the grid", "[fluid][boundary]") {
  Grid g = small_grid();
  Boundaries b = all_faces(FreeSlipWall{});
  b.set(Face::x_lower, Periodic{});
  CHECK_THROWS_AS(b.validate(g), InvalidParameter);
  b.set(Face::x_upper, Periodic{});
  CHECK_THROWS_AS(b.validate(g), InvalidParameter);  // grid.periodic[0] still false
  g.periodic[0] = true;
  CHECK_NOTHROW(b.validate(g));
}

TEST_CASE("mass-flow inlet ramps at the given rate and holds the target (eq. 14)", "[fluid][boundary]") {
  const MassFlowInlet inlet({0.00935, 2.0, 0.001});
  CHECK(inlet.superficial_velocity(0.0) == 0.001);
  CHECK(inlet.superficial_velocity(1e-3) == Approx(0.003).epsilon(1e-14));
  CHECK(inlet.superficial_velocity(1.0) == 0.00935);
  // Eq. 14: dU/dt = mdot_rate / (rho_g dx dz) for one 0.45 mm x 1.25 mm inlet face.
  CHECK(MassFlowInlet::ramp_rate_from_mass_flow(1.13 * 0.45e-3 * 1.25e-3, 1.13, 0.45e-3 * 1.25e-3) ==
        Approx(1.0).epsilon(1e-14));
  CHECK_THROWS_AS(MassFlowInlet({0.01, 0.0, 0.0}), InvalidParameter);
  CHECK_THROWS_AS(MassFlowInlet({0.01, 1.0, 0.02}), InvalidParameter);
  CHECK_THROWS_AS(MassFlowInlet({-0.01, 1.0, 0.0}), InvalidParameter);
}

TEST_CASE("ghost values of walls, inlet and outlets without gravity", "[fluid][boundary]") {
  const Grid g = small_grid();
  const PaddedLayout layout(g, 2);
  Boundaries b;
  b.set(Face::x_lower, FreeSlipWall{}).set(Face::x_upper, NoSlipWall{});
  b.set(Face::y_lower, MassFlowInlet({0.02, 1e9, 0.02})).set(Face::y_upper, PressureOutlet({1.0e5}));
  GhostCells ghosts(layout, g, b, a2, Vec3::Zero());
  GasFields f = interior_fields(layout);
  ghosts.fill(f, 0.0, nullptr, nullptr);
  const Index j = 1;
  // Free slip at x_lower: ghost -m mirrors cell m-1.
  for (int m = 1; m <= 2; ++m) {
    const Index gi = layout.at(-m, j, 0), mi = layout.at(m - 1, j, 0);
    CHECK(f.density[gi] == f.density[mi]);
    CHECK(f.velocity[0][gi] == -f.velocity[0][mi]);
    CHECK(f.velocity[1][gi] == f.velocity[1][mi]);
    CHECK(f.voidage[gi] == f.voidage[mi]);
  }
  // No slip at x_upper: every component mirrored.
  CHECK(f.velocity[1][layout.at(4, j, 0)] == -f.velocity[1][layout.at(3, j, 0)]);
  CHECK(f.velocity[2][layout.at(5, j, 0)] == -f.velocity[2][layout.at(2, j, 0)]);
  // Inlet at y_lower: face velocity (ghost + mirror)/2 = U/eps into the domain, no tangential velocity.
  for (Index i = 0; i < 4; ++i) {
    const Index gi = layout.at(i, -1, 0), mi = layout.at(i, 0, 0);
    CHECK(0.5 * (f.velocity[1][gi] + f.velocity[1][mi]) == Approx(0.02 / f.voidage[mi]).epsilon(1e-14));
    CHECK(0.5 * (f.velocity[0][gi] + f.velocity[0][mi]) == Approx(0.0).margin(1e-15));
  }
  // Pressure outlet at y_upper: rho_ghost rho_mirror = rho_b^2 (p' mirrored), velocity copied.
  const double rho_b = 1.0e5 / a2;
  for (int m = 1; m <= 2; ++m) {
    const Index gi = layout.at(2, 2 + m, 0), mi = layout.at(2, 3 - m, 0);
    CHECK(f.density[gi] * f.density[mi] == Approx(rho_b * rho_b).epsilon(1e-14));
    CHECK(f.velocity[1][gi] == f.velocity[1][mi]);
  }
}

TEST_CASE("Riemann outlet keeps J_out of the interior and imposes J_in of the far field", "[fluid][boundary]") {
  Grid g = small_grid();
  const PaddedLayout layout(g, 2);
  const double a = std::sqrt(a2), p_inf = 0.98e5;
  Boundaries b = all_faces(FreeSlipWall{});
  b.set(Face::y_upper, RiemannOutlet({p_inf, 0.0}));
  GhostCells ghosts(layout, g, b, a2, Vec3::Zero());
  GasFields f = interior_fields(layout);
  ghosts.fill(f, 0.0, nullptr, nullptr);
  for (Index i = 0; i < 4; ++i) {
    const Index gi = layout.at(i, 3, 0), mi = layout.at(i, 2, 0);
    const double j_out_ghost = f.velocity[1][gi] + a * std::log(f.density[gi]);
    const double j_in_ghost = f.velocity[1][gi] - a * std::log(f.density[gi]);
    CHECK(j_out_ghost == Approx(f.velocity[1][mi] + a * std::log(f.density[mi])).epsilon(1e-13));
    CHECK(j_in_ghost == Approx(-a * std::log(p_inf / a2)).epsilon(1e-13));
    CHECK(f.velocity[0][gi] == f.velocity[0][mi]);  // tangential zero-gradient
  }
}

TEST_CASE("LODI outlet relaxes towards the ambient pressure at rate K", "[fluid][boundary]") {
  const RelaxedLodiOutlet lodi({1.0e5, 0.3, 0.2});
  const double a = std::sqrt(a2);
  CHECK(lodi.relaxation_rate(a, 0.0) == Approx(0.3 * a / 0.2).epsilon(1e-15));
  CHECK(lodi.relaxation_rate(a, 0.5) == Approx(0.3 * a * 0.75 / 0.2).epsilon(1e-15));
  const Grid g = small_grid();
  const PaddedLayout layout(g, 2);
  Boundaries b = all_faces(FreeSlipWall{});
  b.set(Face::y_upper, lodi);
  GhostCells ghosts(layout, g, b, a2, Vec3::Zero());
  REQUIRE(ghosts.aux_size() == 4);
  ArrayX aux(4), rate(4);
  ghosts.initial_aux(aux.data());
  CHECK(aux[0] == Approx(-a * std::log(1.0e5 / a2)).epsilon(1e-14));
  GasFields f = interior_fields(layout);
  ghosts.fill(f, 0.0, aux.data(), rate.data());
  // dJ_in/dt = K (p_b - p_inf)/(rho_b a): positive when the boundary pressure is above ambient.
  const std::size_t slot = 3;  // faces: x_lower, x_upper, y_lower, y_upper
  for (Index i = 0; i < 4; ++i) {
    const double rho_b = ghosts.boundary_density(slot)[i];
    const double mach = f.velocity[1][layout.at(i, 3, 0)] / a;
    CHECK(rate[i] == Approx(lodi.relaxation_rate(a, mach) * (a2 * rho_b - 1.0e5) / (rho_b * a)).epsilon(1e-13));
  }
}

TEST_CASE("ghost densities sit on the hydrostatic level", "[fluid][boundary]") {
  const Grid g = small_grid();
  const PaddedLayout layout(g, 2);
  const Vec3 gravity(0.0, -9.81, 0.0);
  Boundaries b = all_faces(FreeSlipWall{});
  GhostCells ghosts(layout, g, b, a2, gravity);
  GasFields f = interior_fields(layout);
  ghosts.fill(f, 0.0, nullptr, nullptr);
  // Ghost at j = -1 lies dy below its mirror j = 0: rho_g = rho_0 exp(g_y (-dy)/a^2) > rho_0.
  const Index gi = layout.at(1, -1, 0), mi = layout.at(1, 0, 0);
  CHECK(f.density[gi] == Approx(f.density[mi] * std::exp(9.81 * 0.6e-3 / a2)).epsilon(1e-15));
  const Index g2 = layout.at(1, -2, 0), m2 = layout.at(1, 1, 0);
  CHECK(f.density[g2] == Approx(f.density[m2] * std::exp(3.0 * 9.81 * 0.6e-3 / a2)).epsilon(1e-15));
}
