// The pressure partition of model A in the coupled scene (SPEC §3.1; fluid/gas_solver.hpp): the
// gas feels -eps_c G_c and the particles of cell c -(1 - eps_c) G_c, G_c the face-pressure gradient.
// (1) gas + particle momentum: in a periodic box without gravity the gas's momentum rates and the
//     forces on the particles sum to zero to round-off in every step;
// (2) a bed held at minimum fluidization (3 and 11 cell rows): the gas's pressure drop equals the
//     forces on the particles plus its own weight, and (1 - eps) of the buoyant weight is carried
//     by pressure, eps by drag.
// Both failed with the former gas form (flux eps_f P_f + source p grad eps) against -V_p G.
#include <fluidbed/coupling/minimum_fluidization.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/fluid/gas_solver.hpp>
#include <fluidbed/scene/coupled_scene.hpp>
#include <fluidbed/scene/recipes.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace fluidbed;

namespace {

struct Recipe : scene::PaperDemRecipe {
  using gas_solver = fluid::GasSolver<>;
  using drag_law = drag::Beetstra;
  using voidage_scheme = voidage::ExactOverlap;
};
using Scene = scene::CoupledScene<Recipe>;

constexpr real dx = 0.45e-3, dy = 0.6e-3, depth = 1.25e-3;  // the paper's cells [m]

// A simple-cubic lattice of spheres of radius R: nx per cell along x (spacing dx/nx), 4 per
// cell row along y (spacing dy/4) from y0, 8 across the depth; `rows` cell rows of spheres.
// The spheres do not touch (R below half the spacing), so there are no contact forces.
particles::ParticleStore lattice_bed(Index cells_x, Index rows, real radius, real y0, real density) {
  const Index nx = 3 * cells_x, ny = 4 * rows, nz = 8;
  particles::ParticleStore store;
  store.resize(nx * ny * nz);
  Index i = 0;
  for (Index k = 0; k < nz; ++k)
    for (Index j = 0; j < ny; ++j)
      for (Index m = 0; m < nx; ++m)
        store.set_sphere(i++, Vec3((m + 0.5) * dx / 3, y0 + (j + 0.5) * dy / 4, (k + 0.5) * depth / nz), radius, density);
  return store;
}

}  // namespace

TEST_CASE("pressure partition: gas + particle momentum sums to zero to round-off in every step",
          "[physics][coupling][partition]") {
  // A periodic 4 x 6 box (x, y periodic, one cell across the depth), no gravity, random gas
  // density (+-2 %) and velocity, particles at jittered lattice sites (no contacts, but the
  // voidage differs from cell to cell: eps jumps at every face). All boundaries periodic, so the
  // only force on gas + particles together is zero: the gas's momentum rates (flux differences,
  // its pressure force -eps G, the drag reaction) plus the particles' drag and pressure forces
  // must cancel.
  const Index cx = 4, cy = 6;
  search::Domain domain;
  domain.upper = Vec3(cx * dx, cy * dy, depth);
  domain.periodic = {true, true, false};
  fluid::Grid grid;
  grid.cells = {cx, cy, 1};
  grid.spacing = Vec3(dx, dy, depth);
  grid.periodic = {true, true, false};
  fluid::Boundaries bc;
  bc.set_axis(0, fluid::Periodic{}).set_axis(1, fluid::Periodic{});
  particles::ParticleStore store = lattice_bed(cx, cy, 70e-6, 0.0, 1000.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> sym(-1.0, 1.0), u01(0.0, 1.0);
  // Thin the lattice at random so eps varies (0.5 .. 0.9) from cell to cell.
  particles::ParticleStore kept;
  {
    std::vector<Index> keep;
    for (Index i = 0; i < store.size(); ++i) {
      const Index row = static_cast<Index>(store.position(1, i) / dy), col = static_cast<Index>(store.position(0, i) / dx);
      const double keep_fraction = 0.2 + 0.8 * ((row * 7 + col * 3) % 5) / 4.0;
      if (u01(rng) < keep_fraction) keep.push_back(i);
    }
    kept.resize(static_cast<Index>(keep.size()));
    for (Index n = 0; n < kept.size(); ++n) {
      const Index i = keep[static_cast<std::size_t>(n)];
      const Vec3 x = store.position.col(i) + 2e-6 * Vec3(sym(rng), sym(rng), sym(rng));
      kept.set_sphere(n, x, store.radius(i), 1000.0);
      kept.velocity.col(n) = 0.01 * Vec3(sym(rng), sym(rng), 0.0);
    }
  }
  particles::MaterialTable table;
  table.add(particles::paper_material());
  Scene::Params params;
  params.dem.dt = 1e-7;
  params.dem.gravity = Vec3::Zero();
  params.gas.gravity = Vec3::Zero();
  params.gas_substeps = 1;  // the rates of step n are then those the gas advanced with
  Scene s(kept, table, domain, grid, bc, params);
  const Index C = grid.cell_count();
  ArrayX rho(C);
  Matrix3X u(3, C);
  for (Index c = 0; c < C; ++c) {
    rho(c) = 1.13 * (1.0 + 0.02 * sym(rng));
    u.col(c) = Vec3(0.05 * sym(rng), 0.05 * sym(rng), 0.0);
  }
  s.gas().set_primitive(rho, u);
  REQUIRE(s.voidage_report().min_voidage < 0.6);
  REQUIRE(s.gas().voidage().maxCoeff() > 0.85);
  const real V = grid.cell_volume();
  for (int step = 0; step < 5; ++step) {
    s.step();
    REQUIRE(s.dem().contact_count() == 0);
    const ArrayX& rates = s.gas().rates();
    Vec3 gas = Vec3::Zero(), solid = Vec3::Zero(), pressure = Vec3::Zero();
    for (Index c = 0; c < C; ++c)
      for (int d = 0; d < 3; ++d) gas[d] += V * rates[(d + 1) * C + c];
    for (Index i = 0; i < s.particles().size(); ++i) {
      solid += s.particles().force.col(i);
      const real vp = 4.0 / 3.0 * pi * std::pow(s.particles().radius(i), 3);
      pressure -= vp * voidage::sample(s.weights(), i, s.particle_pressure_gradient_field());
    }
    // Round-off scale: the flux terms (eps rho u u + the pressure faces P ~ 1e5 Pa) are ~0.06 N
    // per face; their cancellation over ~50 faces leaves ~1e-16 x 50 x 0.06 N = 3e-16 N, against
    // pressure forces of ~4e-4 N (the random 2 % density field): 1e-12 of them is a few times
    // that. Measured: <= 4e-18 N. The former gas form left 3-5e-5 N (5-10 % of the pressure forces).
    INFO("step " << step << ": gas " << gas.transpose() << " N, particles " << solid.transpose() << " N, pressure forces "
                  << pressure.norm() << " N");
    REQUIRE(pressure.norm() > 1e-6);
    CHECK((gas + solid).norm() < 1e-12 * pressure.norm());
  }
}

namespace {

struct HeldBed {
  real buoyant_weight;   // sum_p V_p (rho_p - rho_g) g with the paper's rho_p [N]
  real hydrostatic;      // sum_p V_p rho_g g [N]
  real drag, pressure;   // sums over the particles, y [N]
  real eps;              // the bed's voidage [-]
  real carried;          // (inlet - outlet face pressure) A - gas weight [N]
};

// A lattice bed of `rows` cell rows held in place (heavy particles, no gravity on them) in a
// column 2 cells wide with periodic sides, 3 empty rows above the inlet (so the bed's lower
// face is a voidage jump inside the gas, like its upper one, and not the inlet face), gas
// through it at U_mf of its voidage (Beetstra, the paper's rho_p), run to steady state.
HeldBed held_bed_at_minimum_fluidization(Index rows) {
  const Index below = 3, cells_y = below + rows + 8;
  const real radius = 74.9e-6, rho_g = 1.13, rho_p = 1000.0, g = standard_gravity;
  search::Domain domain;
  domain.upper = Vec3(2 * dx, cells_y * dy, depth);
  domain.periodic = {true, false, false};
  fluid::Grid grid;
  grid.cells = {2, cells_y, 1};
  grid.spacing = Vec3(dx, dy, depth);
  grid.periodic = {true, false, false};
  // The lattice fills whole cell rows: every row of the bed holds the same volume, so eps is
  // uniform in the bed and jumps to 1 at its two faces.
  particles::ParticleStore store = lattice_bed(2, rows, radius, below * dy, 1e12);
  const real vp = 4.0 / 3.0 * pi * radius * radius * radius;
  const real eps = 1.0 - real(store.size()) / real(2 * rows) * vp / (dx * dy * depth);
  coupling::FluidizationCase fc;
  fc.diameter = 2 * radius;
  const real U = coupling::minimum_fluidization_velocity(drag::Beetstra{}, eps, fc);
  particles::MaterialTable table;
  table.add(particles::paper_material());
  Scene::Params params;
  params.dem.gravity = Vec3::Zero();
  params.voidage_every = 1000;  // the particles do not move
  const real a2 = params.gas.eos.gas_constant * params.gas.eos.temperature, p_out = rho_g * a2;
  fluid::Boundaries bc;
  bc.set_axis(0, fluid::Periodic{});
  fluid::MassFlowInlet::Params inlet{U, U / 2e-4, 0.0};
  bc.set(fluid::Face::y_lower, fluid::MassFlowInlet(inlet));
  fluid::RiemannOutlet::Params outlet{p_out, U};
  bc.set(fluid::Face::y_upper, fluid::RiemannOutlet(outlet));
  Scene s(store, table, domain, grid, bc, params);
  s.gas().set_hydrostatic(p_out, Vec3(0.0, domain.upper[1], 0.0));
  // Pressure diffuses through the bed with D = p eps / beta ~ 0.3 m^2/s: (11 x 0.6 mm)^2 / D
  // = 0.15 ms; 4 ms (~25 times that) leaves a residual far below the tolerances.
  while (s.time() < 4e-3) s.step();
  REQUIRE(s.dem().contact_count() == 0);
  HeldBed out{};
  out.eps = eps;
  const auto& p = s.particles();
  for (Index i = 0; i < p.size(); ++i) {
    out.buoyant_weight += vp * (rho_p - rho_g) * g;
    out.hydrostatic += vp * rho_g * g;
    const real pressure = -vp * voidage::sample(s.weights(), i, s.particle_pressure_gradient_field())[1];
    out.pressure += pressure;
    out.drag += p.force(1, i) - pressure;
  }
  const real area = 2 * dx * depth;
  real gas_weight = 0.0;
  for (Index c = 0; c < grid.cell_count(); ++c) gas_weight += s.gas().voidage()(c) * s.gas().density(c) * g * grid.cell_volume();
  out.carried = (s.gas().boundary_pressure(fluid::Face::y_lower).mean() - s.gas().boundary_pressure(fluid::Face::y_upper).mean()) * area -
                gas_weight;
  return out;
}

}  // namespace

TEST_CASE("pressure partition: a bed at minimum fluidization carries (1 - eps) of its buoyant weight by pressure",
          "[physics][coupling][partition]") {
  for (Index rows : {Index(3), Index(11)}) {
    const HeldBed b = held_bed_at_minimum_fluidization(rows);
    const real pressure_share = (b.pressure - b.hydrostatic) / b.buoyant_weight;
    const real drag_share = b.drag / b.buoyant_weight;
    const real on_particles = (b.drag + b.pressure) / b.buoyant_weight;
    INFO(rows << " rows, eps " << b.eps << ": pressure share " << pressure_share << ", drag share " << drag_share
              << " of the buoyant weight; on the particles " << on_particles << ", carried by the gas "
              << b.carried / b.buoyant_weight << " (particles: drag + pressure, buoyancy included); difference "
              << (b.carried - b.drag - b.pressure) / b.buoyant_weight);
    // Momentum: the gas's pressure drop less its weight is what it exerts on the particles. Left
    // over: the steady-state residual and the advective momentum flux through the inlet and
    // outlet (rho U^2 ~ 3e-4 Pa against a bed of 9-32 Pa, and nearly equal at both ends):
    // measured 2e-8 (3 rows) and 3e-9 (11 rows) of the buoyant weight; tolerance 1e-5. The former
    // form missed by 3.4 % and 0.9 %: the pressure force on the particles did not telescope with
    // the gas's.
    CHECK(std::abs(b.carried - (b.drag + b.pressure)) < 1e-5 * b.buoyant_weight);
    // The partition, SPEC §3.1: exact in each uniform cell (the gas takes eps_c, the particles
    // 1 - eps_c of the cell's pressure force). The two rows at the bed's faces are off: the face
    // mass flux eps_f rho (u_L + u_R)/2 with the mean face voidage cannot carry U/eps on both
    // sides of a voidage jump, so their gas velocity is 21 % low and their pressure gradient 67 %
    // of the bed's (measured), a gas-side bias of two rows in `rows`, ~ c/rows. Measured pressure
    // share deficit 6.6 % (3 rows) and 1.7 % (11 rows), 0.2/rows: tolerance 0.25/rows. (The
    // former form: 12.7 % and 3.4 %.)
    CHECK(std::abs(pressure_share / (1.0 - b.eps) - 1.0) < 0.25 / real(rows));
    // Drag share: measured deficit 13.7 % (3 rows) and 3.7 % (11 rows), 0.41/rows, from the same
    // two edge rows: tolerance 0.5/rows.
    CHECK(std::abs(drag_share / b.eps - 1.0) < 0.5 / real(rows));
  }
}
