// Hard cases that must either run within stated physical bounds or stop with a clear
// diagnostic (docs/stability.md): a 10 m/s impact against the set-up dt guard, a dense bed
// released from 1 % overlaps, a coupled bed packed to eps ~ 0.36, nearly empty cells, a
// particle on a cell corner / on the periodic seam / exactly touching a wall, a radius-ratio-10
// pair, and an elastic box (e = 1, no friction) over 1e5 steps (1e6 tagged [long]).
#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/contact/normal_hertz.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/scene/coupled_guards.hpp>
#include <fluidbed/scene/coupled_scene.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::scene;

namespace {

constexpr double paper_dt = 3.25e-7, radius = 75e-6;
const particles::Material material = particles::paper_material();
double particle_mass(double r = radius) { return material.density * sphere_volume(r); }

particles::MaterialTable table_of(const particles::Material& m) {
  particles::MaterialTable t;
  t.add(m);
  return t;
}

using Frictionless = FrictionlessDemRecipe;
using NoWalls = WithWalls<PaperDemRecipe, false>;
using Elastic = WithContactModel<FrictionlessDemRecipe, contact::HertzElastic>;

struct CoupledRecipe : PaperDemRecipe {
  using gas_solver = fluid::GasSolver<>;
  using drag_law = drag::Beetstra;
  using voidage_scheme = voidage::ExactOverlap;
};
using Coupled = CoupledScene<CoupledRecipe>;

// A coupled box of cells_x x cells_y cells (0.45 x 0.6 x 1.25 mm unless dx is given), periodic
// in x, walls elsewhere; gas at rest in hydrostatic balance, or fed from below at `inlet` m/s.
std::unique_ptr<Coupled> coupled_box(const particles::ParticleStore& store, Index cells_x, Index cells_y, double inlet,
                                     double dx = 0.45e-3, double depth = 1.25e-3) {
  search::Domain domain;
  domain.upper = Vec3(double(cells_x) * dx, double(cells_y) * 0.6e-3, depth);
  domain.periodic = {true, false, false};
  fluid::Grid grid;
  grid.cells = {cells_x, cells_y, 1};
  grid.spacing = Vec3(dx, 0.6e-3, depth);
  grid.periodic = {true, false, false};
  fluid::Boundaries bc = fluid::all_faces(fluid::FreeSlipWall{});
  bc.set_axis(0, fluid::Periodic{});
  const double p_ambient = 1.13 * gas_constant_air * 298.15;
  if (inlet > 0.0) {
    fluid::MassFlowInlet::Params in;
    in.target_superficial_velocity = inlet;
    in.initial_superficial_velocity = inlet;
    in.ramp_rate = 1.0;
    bc.set(fluid::Face::y_lower, fluid::MassFlowInlet(in));
    fluid::RiemannOutlet::Params out;
    out.ambient_pressure = p_ambient;
    out.far_field_velocity = inlet;
    bc.set(fluid::Face::y_upper, fluid::RiemannOutlet(out));
  }
  Coupled::Params params;
  params.dem.dt = paper_dt;
  auto scene = std::make_unique<Coupled>(store, table_of(material), domain, grid, bc, params);
  scene->gas().set_hydrostatic(p_ambient, Vec3(0.0, domain.upper[1], 0.0));
  return scene;
}

// Solids volume per cell, (1 - eps_c) V_c, from the scene's voidage.
double solids_in(const Coupled& s, Index i, Index j) {
  return (1.0 - s.gas().voidage()(s.gas().grid().linear(i, j, 0))) * s.gas().grid().cell_volume();
}

// Hertz elastic energy (2/5) k delta^(5/2) of every pair and wall overlap (SPEC §5.1).
template <class Engine>
double contact_energy(const Engine& e) {
  const auto& p = e.particles();
  const particles::PairMaterial pp = particles::mix(material, material), pw = particles::mix_with_rigid_wall(material);
  double energy = 0.0;
  for (Index i = 0; i < p.size(); ++i) {
    for (Index j = i + 1; j < p.size(); ++j) {
      const double d = e.domain().minimum_image(p.position.col(j) - p.position.col(i)).norm();
      const double overlap = p.radius(i) + p.radius(j) - d;
      if (overlap > 0)
        energy += 0.4 * contact::hertz_stiffness(pp.effective_young_modulus, p.radius(i) * p.radius(j) / (p.radius(i) + p.radius(j))) *
                  std::pow(overlap, 2.5);
    }
    for (int a = 0; a < 3; ++a) {
      if (e.domain().periodic[a]) continue;
      for (double gap : {p.position(a, i) - e.domain().lower[a], e.domain().upper[a] - p.position(a, i)})
        if (p.radius(i) - gap > 0)
          energy += 0.4 * contact::hertz_stiffness(pw.effective_young_modulus, p.radius(i)) * std::pow(p.radius(i) - gap, 2.5);
    }
  }
  return energy;
}

}  // namespace

TEST_CASE("10 m/s impact: the dt guard refuses the paper's dt, and at an accepted dt e is right", "[stability][hard]") {
  const particles::PairMaterial wall = particles::mix_with_rigid_wall(material);
  // SPEC §5.1: Hertz wall contact at 10 m/s lasts 2.94328 delta_max / v = 2.15 us: 6.6 steps of 3.25e-7 s.
  const double tc10 = contact::hertz_contact_time(wall.effective_young_modulus, radius, particle_mass(), 10.0);
  CHECK(tc10 / paper_dt == Approx(6.6).margin(0.1));
  particles::ParticleStore one;
  one.resize(1);
  one.set_sphere(0, Vec3(0.5e-3, radius + 2e-6, 0.5e-3), radius, material.density);
  search::Domain box;
  box.upper = Vec3::Constant(1e-3);
  DemEngine<Frictionless>::Params params;
  params.dt = paper_dt;
  params.gravity.setZero();
  params.dt_guard.impact_speed = 10.0;
  try {
    DemEngine<Frictionless> refused(one, table_of(material), box, params);
    FAIL("the guard accepted the paper's dt for a 10 m/s impact");
  } catch (const InvalidParameter& e) {
    CHECK(e.parameter() == "dt");
    CHECK(std::string(e.what()).find("dt_guard.impact_speed") != std::string::npos);
  }
  // A settle stage at 30 g: sqrt(30) x 0.5 m/s = 2.74 m/s, 8.6 steps per wall contact (dem_guards.hpp).
  const DtGuard settle = DtGuard{}.for_gravity_factor(30.0);
  CHECK(settle.effective_impact_speed() == Approx(0.5 * std::sqrt(30.0)).epsilon(1e-12));
  CHECK(contact::hertz_contact_time(wall.effective_young_modulus, radius, particle_mass(), settle.effective_impact_speed()) /
            paper_dt ==
        Approx(8.6).margin(0.05));
  params.dt_guard = settle;
  CHECK_THROWS_AS(DemEngine<Frictionless>(one, table_of(material), box, params), InvalidParameter);
  // At 50 steps per contact (SPEC §6.4: |e_num - e| < 0.002 from 50 steps; +0.001 for this
  // single onset phase, SPEC's +-0.002 phase spread being for coarser steps).
  params.dt_guard = DtGuard{};
  params.dt_guard.impact_speed = 10.0;
  params.dt_guard.min_steps_per_contact = 50.0;
  params.dt = 0.98 * tc10 / 50.0;
  one.velocity.col(0) = Vec3(0.0, -10.0, 0.0);
  DemEngine<Frictionless> engine(one, table_of(material), box, params);
  bool touched = false;
  for (int n = 0; n < 4000; ++n) {
    engine.step();
    touched = touched || engine.wall_contact_count() > 0;
    if (touched && engine.wall_contact_count() == 0 && engine.particles().velocity(1, 0) > 0) break;
  }
  REQUIRE(touched);
  CHECK(engine.wall_contact_count() == 0);
  CHECK(engine.particles().velocity(1, 0) / 10.0 == Approx(material.restitution).margin(0.003));
}

TEST_CASE("dense bed released from 1 % overlaps stays within its energy bound and in the box", "[stability][hard]") {
  // 6 x 6 x 6 simple-cubic lattice at spacing 0.99 d on the floor of a walled box.
  const int n = 6;
  const double d = 2 * radius, s = 0.99 * d, overlap = d - s;
  particles::ParticleStore store;
  store.resize(n * n * n);
  Index k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l)
        store.set_sphere(k++, Vec3(0.6e-3 + i * s, radius + j * s, 0.6e-3 + l * s), radius, material.density);
  search::Domain box;
  box.upper = Vec3(2e-3, 3e-3, 2e-3);
  DemEngine<Frictionless>::Params params;
  params.dt = paper_dt;
  params.check_every_steps = 100;  // the engine's own check: NaN, runaway speed, out of the box
  DemEngine<Frictionless> engine(store, table_of(material), box, params);
  // Initial elastic energy, analytically: 3 n^2 (n-1) pairs at overlap 0.01 d (SPEC §5.1).
  const particles::PairMaterial pp = particles::mix(material, material);
  const double e0 = 3.0 * n * n * (n - 1) * 0.4 * contact::hertz_stiffness(pp.effective_young_modulus, radius / 2) *
                    std::pow(overlap, 2.5);
  CHECK(contact_energy(engine) == Approx(e0).epsilon(1e-9));
  // Energy bound: the contacts only dissipate (e < 1, AB3 inside its region, SPEC §6.1), so
  // KE <= E0 + the potential energy gravity can release, at most M g (mean initial height -
  // radius). 1 % slack for AB3's phase-dependent onset errors (SPEC §6.4). Any single particle
  // then has |v| <= sqrt(2 bound / m).
  const double total_mass = particle_mass() * store.size();
  const double bound = 1.01 * (e0 + total_mass * standard_gravity * (0.5 * (n - 1) * s));
  const double speed_bound = std::sqrt(2 * bound / particle_mass());
  double peak_ke = 0.0, peak_speed = 0.0;
  for (int step = 1; step <= 20000; ++step) {
    REQUIRE_NOTHROW(engine.step());
    if (step % 100 == 0) {
      peak_ke = std::max(peak_ke, engine.kinetic_energy());
      const auto& p = engine.particles();
      for (Index i = 0; i < p.size(); ++i) peak_speed = std::max(peak_speed, p.velocity.col(i).norm());
    }
  }
  INFO("E0 " << e0 << " J, peak KE " << peak_ke << " J, peak speed " << peak_speed << " m/s (bound " << speed_bound << ")");
  CHECK(peak_ke > 0.1 * e0);  // the overlaps did push the particles apart
  CHECK(peak_ke <= bound);
  CHECK(peak_speed <= speed_bound);
  const auto& p = engine.particles();
  for (Index i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      CHECK(p.position(a, i) >= box.lower[a]);
      CHECK(p.position(a, i) <= box.upper[a]);
    }
}

TEST_CASE("coupled bed packed to eps 0.36: finite drag, no NaN, solids volume exact", "[stability][hard][coupled]") {
  // Body-centred cubic lattice of touching spheres (a = 2 d / sqrt(3), solids fraction
  // pi sqrt(3)/8 = 0.680), 5 periods across the periodic x and 7 across z (walls), 8 up. Without
  // body centres on the z walls the bed holds 13/14 of that: eps = 1 - 0.680 x 13/14 = 0.369.
  // A relative gap of 1e-9 keeps the lattice off the exact-touching case (overlap rounding to
  // 0 inside a contact), which has its own test below.
  const double a = 4 * radius / std::sqrt(3.0) * (1 + 1e-9);
  particles::ParticleStore store;
  std::vector<Vec3> sites;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 5; ++i) {
      for (int l = 0; l < 7; ++l) sites.emplace_back((i + 0.5) * a, (j + 0.5) * a, (l + 0.5) * a);
      if (j < 7)
        for (int l = 0; l < 6; ++l) sites.emplace_back((i + 1.0) * a, (j + 1.0) * a, (l + 1.0) * a);
    }
  store.resize(static_cast<Index>(sites.size()));
  for (Index i = 0; i < store.size(); ++i) {
    Vec3 x = sites[static_cast<std::size_t>(i)];
    if (x[0] >= 5 * a) x[0] -= 5 * a;  // onto the periodic seam x = 0
    store.set_sphere(i, x, radius, material.density);
  }
  auto scene = coupled_box(store, 2, 6, 0.0085, 2.5 * a, 7 * a);
  // The second row of cells (y in [0.6, 1.2] mm, inside the bed's 8 a = 1.39 mm) spans 3.46
  // lattice periods; its part-period can hold 0 to 2x the mean solids, +-0.04 in eps.
  const double row1 = solids_in(*scene, 0, 1) + solids_in(*scene, 1, 1);
  const double eps_row1 = 1.0 - row1 / (2 * scene->gas().grid().cell_volume());
  INFO("eps of the second row " << eps_row1);
  CHECK(eps_row1 == Approx(1 - pi * std::sqrt(3.0) / 8 * 13 / 14).margin(0.04));
  // Exact overlap: the cells hold exactly the particles' volume (relative 1e-10, round-off).
  double solids = 0.0;
  for (Index j = 0; j < 6; ++j)
    for (Index i = 0; i < 2; ++i) solids += solids_in(*scene, i, j);
  CHECK(solids == Approx(store.size() * sphere_volume(radius)).epsilon(1e-10));
  CoupledRunGuard guard;
  guard.every_steps = 10;
  for (int step = 0; step < 400; ++step) {
    REQUIRE_NOTHROW(scene->step());
    REQUIRE_NOTHROW(guard_coupled_step(*scene, guard));
  }
  const Matrix3X& reaction = scene->cell_force_density();
  CHECK(reaction.allFinite());
  // The gas entering from below pushes the particles up, so the particles push the gas down.
  CHECK(reaction(1, scene->gas().grid().linear(0, 0, 0)) < 0.0);
  CHECK(scene->particles().force.allFinite());
  CHECK(scene->voidage_report().min_voidage > scene->voidage_report().floor);
}

TEST_CASE("nearly empty cells: a 1 um cap in a cell gives eps = 1 - cap/V and a finite run", "[stability][hard][coupled]") {
  const double dx = 0.45e-3, h = 1e-6;
  particles::ParticleStore store;
  store.resize(2);
  store.set_sphere(0, Vec3(0.25e-3, 2.1e-3, 0.6e-3), radius, material.density);           // alone in cell (0, 3)
  store.set_sphere(1, Vec3(dx + radius - h, 1.5e-3, 0.6e-3), radius, material.density);  // a 1 um cap in cell (0, 2)
  auto scene = coupled_box(store, 2, 6, 0.05);
  // Spherical cap volume pi h^2 (3 r - h) / 3; round-off in the exact overlap is ~1e-16 of V_p.
  const double cap = pi * h * h * (3 * radius - h) / 3;
  CHECK(solids_in(*scene, 0, 2) == Approx(cap).epsilon(1e-6));
  CHECK(scene->gas().voidage()(scene->gas().grid().linear(0, 2, 0)) < 1.0);
  CoupledRunGuard guard;
  guard.every_steps = 10;
  for (int step = 0; step < 2000; ++step) {
    REQUIRE_NOTHROW(scene->step());
    REQUIRE_NOTHROW(guard_coupled_step(*scene, guard));
  }
  CHECK(scene->cell_force_density().allFinite());
  CHECK(scene->particles().velocity.allFinite());
  // 0.65 ms of fall with drag: slower than free fall g t = 6.4 mm/s, and still falling.
  CHECK(scene->particles().velocity(1, 0) < 0.0);
  CHECK(scene->particles().velocity(1, 0) > -standard_gravity * 2000 * paper_dt);
}

TEST_CASE("particle on a cell corner, on the periodic seam, and exactly touching a wall", "[stability][hard][coupled]") {
  const double dx = 0.45e-3, dy = 0.6e-3;
  particles::ParticleStore store;
  store.resize(3);
  store.set_sphere(0, Vec3(dx, 2 * dy, 0.6e-3), radius, material.density);      // on the node of 4 cells
  store.set_sphere(1, Vec3(0.0, 4.5 * dy, 0.6e-3), radius, material.density);   // on the periodic seam x = 0
  store.set_sphere(2, Vec3(0.15e-3, radius, 0.6e-3), radius, material.density); // touching the floor, no overlap
  auto scene = coupled_box(store, 2, 6, 0.0);
  const double vp = sphere_volume(radius);
  // Symmetry: a quarter of the sphere in each of the 4 cells round the node, half either side of the seam.
  for (Index i : {0, 1})
    for (Index j : {1, 2}) CHECK(solids_in(*scene, i, j) == Approx(vp / 4).epsilon(1e-10));
  CHECK(solids_in(*scene, 0, 4) == Approx(vp / 2).epsilon(1e-10));
  CHECK(solids_in(*scene, 1, 4) == Approx(vp / 2).epsilon(1e-10));
  CHECK(solids_in(*scene, 0, 0) == Approx(vp).epsilon(1e-10));
  // Dropped from zero overlap at rest, the wall particle compresses at most to (5/2)^(2/3)
  // delta_eq (energy: m g delta = (2/5) k delta^(5/2)), delta_eq = (m g / k)^(2/3), and moves at
  // most sqrt(1.2 g delta_eq) (speed at delta_eq), buoyancy and drag only lowering both.
  const double k = contact::hertz_stiffness(particles::mix_with_rigid_wall(material).effective_young_modulus, radius);
  const double delta_eq = std::pow(particle_mass() * standard_gravity / k, 2.0 / 3.0);
  CoupledRunGuard guard;
  guard.every_steps = 10;
  double deepest = 0.0, fastest = 0.0;
  for (int step = 0; step < 3000; ++step) {
    REQUIRE_NOTHROW(scene->step());
    REQUIRE_NOTHROW(guard_coupled_step(*scene, guard));
    const auto& p = scene->particles();
    for (Index i = 0; i < p.size(); ++i)
      if (p.id[static_cast<std::size_t>(i)] == 2) {
        deepest = std::max(deepest, radius - p.position(1, i));
        fastest = std::max(fastest, p.velocity.col(i).norm());
      }
  }
  INFO("delta_eq " << delta_eq << " m, deepest " << deepest << " m, fastest " << fastest << " m/s");
  CHECK(deepest > 0.5 * delta_eq);  // it did load the wall
  CHECK(deepest <= std::pow(2.5, 2.0 / 3.0) * delta_eq * 1.01);  // 1 %: AB3 onset phase, SPEC §6.4
  CHECK(fastest <= std::sqrt(1.2 * standard_gravity * delta_eq) * 1.01);
}

// A big sphere (radius ratio 10) hit head-on by a small one; returns after the impact.
// `momentum_bound`: the allowed |total momentum change| over m2 v0 for the recipe's AB3 rings.
template <class Recipe>
void ratio_10_head_on(double momentum_bound) {
  const double big = 10 * radius, v0 = 0.1716;
  particles::ParticleStore store;
  store.resize(2);
  store.set_sphere(0, Vec3(2e-3, 2e-3, 2e-3), big, material.density);
  store.set_sphere(1, Vec3(2e-3 + big + radius + 2e-6, 2e-3, 2e-3), radius, material.density);
  store.velocity.col(1) = Vec3(-v0, 0, 0);
  search::Domain box;
  box.upper = Vec3::Constant(4e-3);
  const double m1 = store.mass(0), m2 = store.mass(1);
  const double r_eff = big * radius / (big + radius), m_eff = m1 * m2 / (m1 + m2);
  const double tc = contact::hertz_contact_time(particles::mix(material, material).effective_young_modulus, r_eff, m_eff, v0);
  typename DemEngine<Recipe>::Params params;
  params.gravity.setZero();
  params.dt = tc / 60.0;  // >= 50 steps per contact (SPEC §6.4)
  DemEngine<Recipe> engine(store, table_of(material), box, params);
  const Vec3 p0 = m1 * store.velocity.col(0) + m2 * store.velocity.col(1);
  bool touched = false;
  for (int n = 0; n < 2000; ++n) {
    engine.step();
    touched = touched || engine.pair_contact_count() > 0;
    if (touched && engine.pair_contact_count() == 0) break;
  }
  REQUIRE(touched);
  REQUIRE(engine.pair_contact_count() == 0);
  const auto& p = engine.particles();
  Vec3 v_big, v_small;
  for (Index i = 0; i < 2; ++i) (p.id[static_cast<std::size_t>(i)] == 0 ? v_big : v_small) = p.velocity.col(i);
  CHECK((m1 * v_big + m2 * v_small - p0).norm() <= momentum_bound * m2 * v0);
  // Tsuji's alpha(e) is exact for any masses and radii (SPEC §5.2): SPEC §6.4's 0.002 at >= 50
  // steps, +0.001 for the single onset phase.
  CHECK((v_small - v_big)[0] / v0 == Approx(material.restitution).margin(0.003));
  CHECK(std::abs(v_small[1]) + std::abs(v_small[2]) < 1e-12);  // head-on stays head-on
}

TEST_CASE("radius ratio 10: restitution and momentum of a head-on pair", "[stability][hard]") {
  // Double AB3 rings: equal and opposite pair forces, so momentum is kept to round-off.
  ratio_10_head_on<WithMotion<NoWalls, integrate::AB3Motion>>(1e-12);
  // The paper recipe's float rings round each particle's past F/m on its own, so the pair's
  // momentum changes by at most (21/12) 2^-24 of each particle's integral of |F| dt, i.e. 2 x
  // 1.04e-7 (1 + e) m_eff v0 <= 4.2e-7 m2 v0 (m_eff < m2): the price of the float ring, unbiased
  // (rounding to nearest) and far below the 1e-3 restitution tolerance below.
  ratio_10_head_on<NoWalls>(4.2e-7);
}

TEST_CASE("two spheres whose overlap rounds to exactly 0 inside a frictional contact stay finite",
          "[stability][hard]") {
  // |d|^2 < (r_i + r_j)^2 (a contact) while r_i + r_j - sqrt(|d|^2) == 0 in floating point: the
  // Mindlin stiffness and dashpot and the Coulomb limit are then all 0, and the spring step's
  // slip reset (scale - 1) damping / stiffness is 0/0. Found with an exactly touching bcc
  // lattice; tangential_spring_step now resets the history to 0 there.
  const double rsum = 2 * radius;
  double s = rsum / std::sqrt(2.0);
  bool found = false;
  for (int k = 0; k < 64 && !found; ++k) {
    const double d2 = s * s + s * s;
    if (d2 < rsum * rsum && rsum - std::sqrt(d2) == 0.0)
      found = true;
    else
      s = std::nextafter(s, d2 < rsum * rsum ? 1.0 : 0.0);
  }
  REQUIRE(found);
  particles::ParticleStore store;
  store.resize(2);
  // Centre differences exactly (s, s, 0), as the engine computes them.
  store.set_sphere(0, Vec3(0.0, 0.0, 1e-3), radius, material.density);
  store.set_sphere(1, Vec3(s, s, 1e-3), radius, material.density);
  search::Domain box;
  box.upper = Vec3::Constant(2e-3);
  DemEngine<NoWalls>::Params params;
  params.gravity.setZero();
  DemEngine<NoWalls> engine(store, table_of(material), box, params);
  for (int n = 0; n < 5; ++n) engine.step();
  CHECK(engine.particles().velocity.allFinite());
  CHECK(engine.particles().position.allFinite());
}

namespace {
// Elastic, frictionless box: 27 particles with random velocities; returns {E0, E_min, E_max, collisions}.
struct BoxEnergy {
  double e0 = 0, e_min = 1e300, e_max = 0;
  long long collisions = 0;
};
BoxEnergy elastic_box(long long steps) {
  particles::Material elastic = material;
  elastic.restitution = 1.0;
  elastic.friction = 0.0;
  particles::ParticleStore store;
  store.resize(27);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Index k = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int l = 0; l < 3; ++l) {
        store.set_sphere(k, Vec3(0.2e-3 + 0.3e-3 * i, 0.2e-3 + 0.3e-3 * j, 0.2e-3 + 0.3e-3 * l), radius, elastic.density);
        store.velocity.col(k++) = 0.1 * Vec3(u(rng), u(rng), u(rng));
      }
  search::Domain box;
  box.upper = Vec3::Constant(0.9e-3);
  BoxEnergy out;
  double ke0 = 0;
  for (Index i = 0; i < 27; ++i) ke0 += 0.5 * store.mass(i) * store.velocity.col(i).squaredNorm();
  // >= 50 steps per contact for every collision the energy allows: a pair approaches at most at
  // 2 sqrt(E0/m), a wall at sqrt(2 E0/m) (all energy in one particle); Hertz t_c falls as v^(-1/5).
  const double m = particle_mass();
  const double tc_pair = contact::hertz_contact_time(particles::mix(elastic, elastic).effective_young_modulus, radius / 2,
                                                     m / 2, 2 * std::sqrt(ke0 / m));
  const double tc_wall = contact::hertz_contact_time(particles::mix_with_rigid_wall(elastic).effective_young_modulus, radius,
                                                     m, std::sqrt(2 * ke0 / m));
  DemEngine<Elastic>::Params params;
  params.gravity.setZero();
  params.dt = std::min(tc_pair, tc_wall) / 50.0;
  DemEngine<Elastic> engine(store, table_of(elastic), box, params);
  out.e0 = ke0 + contact_energy(engine);
  std::vector<char> touching(27 * 27 + 27 * 6, 0);
  for (long long n = 1; n <= steps; ++n) {
    engine.step();
    const auto& p = engine.particles();
    // Contact onsets by brute force (the particles' order may change at list rebuilds: use ids).
    std::vector<Vec3> x(27);
    for (Index i = 0; i < 27; ++i) x[static_cast<std::size_t>(p.id[static_cast<std::size_t>(i)])] = p.position.col(i);
    for (int i = 0; i < 27; ++i) {
      for (int j = i + 1; j < 27; ++j) {
        const char now = (x[j] - x[i]).squaredNorm() < 4 * radius * radius;
        char& was = touching[static_cast<std::size_t>(27 * i + j)];
        out.collisions += now && !was;
        was = now;
      }
      for (int w = 0; w < 6; ++w) {
        const double gap = w % 2 == 0 ? x[i][w / 2] : 0.9e-3 - x[i][w / 2];
        const char now = gap < radius;
        char& was = touching[static_cast<std::size_t>(27 * 27 + 6 * i + w)];
        out.collisions += now && !was;
        was = now;
      }
    }
    if (n % 100 == 0) {
      const double e = engine.kinetic_energy() + contact_energy(engine);
      out.e_min = std::min(out.e_min, e);
      out.e_max = std::max(out.e_max, e);
    }
  }
  return out;
}
// The bound: AB3 never adds energy on a resolved elastic contact (|r| < 1 inside its region,
// SPEC §6.1; Hertz's smooth onset leaves no phase kick), and mid-contact samples sit off the
// energy curve by at most the local error ~ (omega dt)^4 ~ (pi/50)^4 = 1.6e-5 of a pair's
// energy: E <= E0 (1 + 1e-4). Each collision at >= 50 steps loses at most 1 - 0.9993^2 = 1.4e-3
// of the colliding pair's energy (SPEC §6.4, Hertz e = 1), itself at most E0: E >= E0 (1 - 1.5e-3 n).
void check_box(const BoxEnergy& b) {
  INFO("E0 " << b.e0 << " J, min " << b.e_min << ", max " << b.e_max << ", collisions " << b.collisions);
  CHECK(b.collisions > 20);  // the box did exercise contacts
  CHECK(b.e_max <= b.e0 * (1 + 1e-4));
  CHECK(b.e_min >= b.e0 * (1 - 1.5e-3 * double(b.collisions)));
}
}  // namespace

TEST_CASE("elastic frictionless box: bounded energy drift over 1e5 AB3 steps", "[stability][hard]") {
  check_box(elastic_box(100000));
}

TEST_CASE("elastic frictionless box: bounded energy drift over 1e6 AB3 steps", "[stability][hard][long]") {
  check_box(elastic_box(1000000));
}
