// DemEngine: traits of what a recipe leaves out, pair and wall impacts through the engine,
// history kept across list rebuilds and reorders, guards and run-time checks.
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <type_traits>

using namespace fluidbed;
using scene::DemEngine;

namespace {

particles::MaterialTable paper_table() {
  particles::MaterialTable t;
  t.add(particles::paper_material());
  return t;
}

search::Domain box(real size) {
  search::Domain d;
  d.lower = Vec3::Zero();
  d.upper = Vec3::Constant(size);
  return d;
}

}  // namespace

TEST_CASE("a frictionless recipe stores no history and integrates no rotation", "[scene]") {
  using Frictionless = DemEngine<scene::FrictionlessDemRecipe>;
  using Paper = DemEngine<scene::PaperDemRecipe>;
  STATIC_REQUIRE(Frictionless::history_size == 0);
  STATIC_REQUIRE_FALSE(Frictionless::integrates_rotation);
  STATIC_REQUIRE(Paper::history_size == 3);
  STATIC_REQUIRE(Paper::integrates_rotation);
  // The paper's recipe stores its history as float, its double variant as double.
  STATIC_REQUIRE(std::is_same_v<Paper::HistoryReal, float>);
  STATIC_REQUIRE(std::is_same_v<DemEngine<scene::PaperDemRecipeDoubleHistory>::HistoryReal, double>);
}

TEST_CASE("head-on pair impact through the engine rebounds with the material restitution", "[scene]") {
  // Two paper particles at 0.1 m/s relative speed, no gravity, ~100 steps per contact
  // (t_c = 6.2 us, SPEC §5.5): SPEC §6.4 gives AB3 within 0.0002 of e at 100 steps per contact,
  // so 0.002 is a safe bound that still catches a wrong damping or a missing half of the pair force.
  particles::ParticleStore p;
  p.resize(2);
  const real r = 75e-6;
  p.set_sphere(0, Vec3(0.5e-3, 0.5e-3, 0.5e-3), r, 1000.0);
  p.set_sphere(1, Vec3(0.5e-3 + 2 * r + 1e-7, 0.5e-3, 0.5e-3), r, 1000.0);
  p.velocity.col(0) = Vec3(0.05, 0, 0);
  p.velocity.col(1) = Vec3(-0.05, 0, 0);
  DemEngine<scene::PaperDemRecipe>::Params params;
  params.dt = 6.2e-8;
  params.gravity.setZero();
  DemEngine<scene::PaperDemRecipe> engine(p, paper_table(), box(1e-3), params);
  for (int n = 0; n < 600; ++n) engine.step();
  const auto& q = engine.particles();
  const real relative = q.velocity(0, 1) - q.velocity(0, 0);
  CHECK(relative / 0.1 == Approx(0.986).margin(0.002));
  // Momentum is exchanged in equal and opposite amounts (round-off level).
  CHECK(std::abs(q.velocity(0, 0) + q.velocity(0, 1)) < 1e-15);
}

TEST_CASE("a particle dropped on the floor wall rebounds with the material restitution", "[scene]") {
  particles::ParticleStore p;
  p.resize(1);
  const real r = 75e-6;
  p.set_sphere(0, Vec3(0.5e-3, r + 1e-7, 0.5e-3), r, 1000.0);
  p.velocity.col(0) = Vec3(0, -0.1, 0);
  DemEngine<scene::FrictionlessDemRecipe>::Params params;
  params.dt = 5.4e-8;  // t_c(wall, 0.1 m/s) = 5.41 us: 100 steps per contact, see the pair case
  params.gravity.setZero();
  DemEngine<scene::FrictionlessDemRecipe> engine(p, paper_table(), box(1e-3), params);
  for (int n = 0; n < 500; ++n) engine.step();
  CHECK(engine.particles().velocity(1, 0) / 0.1 == Approx(0.986).margin(0.002));
}

TEST_CASE("tangential history survives list rebuilds and particle reorders", "[scene]") {
  // A sliding, rolling contact: the same run with a rebuild and reorder at every step and
  // without any gives the same trajectory (history is keyed by ids; the sums may be taken in
  // another order, hence a round-off tolerance of 1e-9 relative).
  auto run = [](int sort_every, bool return_memory = false) {
    particles::ParticleStore p;
    p.resize(3);
    const real r = 75e-6;
    p.set_sphere(0, Vec3(0.2e-3, r * 0.999, 0.5e-3), r, 1000.0);
    p.set_sphere(1, Vec3(0.6e-3, r * 0.999, 0.5e-3), r, 1000.0);
    p.set_sphere(2, Vec3(0.6e-3 + 2 * r * 0.999, r * 0.999, 0.5e-3), r, 1000.0);
    p.velocity.col(0) = Vec3(0.02, 0, 0.01);
    DemEngine<scene::PaperDemRecipe>::Params params;
    params.dt = 1e-7;
    params.sort_every_rebuilds = sort_every;
    params.return_memory_on_rebuild = return_memory;
    params.skin = 1e-12;  // rebuild on (almost) every step
    DemEngine<scene::PaperDemRecipe> engine(p, paper_table(), box(1e-3), params);
    for (int n = 0; n < 2000; ++n) engine.step();
    Matrix3X v(3, 3);
    const auto& q = engine.particles();
    for (Index i = 0; i < 3; ++i) v.col(q.id[static_cast<std::size_t>(i)]) = q.velocity.col(i);
    return std::make_pair(v, engine.list_rebuilds());
  };
  const auto [sorted, rebuilds] = run(1);
  const auto [unsorted, rebuilds2] = run(0);
  CHECK(rebuilds > 100);
  CHECK(rebuilds2 > 100);
  CHECK((sorted - unsorted).norm() <= 1e-9 * unsorted.norm());
  CHECK(unsorted.norm() > 1e-3);  // the particles do move
  // Handing free memory back at each rebuild changes where the buffers live, never the sums.
  CHECK(run(1, true).first == sorted);
}

TEST_CASE("guards refuse an unstable dt and bad particles; run-time checks name the particle", "[scene]") {
  particles::ParticleStore p;
  p.resize(1);
  p.set_sphere(0, Vec3(0.5e-3, 0.5e-3, 0.5e-3), 75e-6, 1000.0);
  DemEngine<scene::PaperDemRecipe>::Params params;
  params.dt = 1e-6;  // 0.84 T_R: above the 0.3 T_R guard
  CHECK_THROWS_WITH((DemEngine<scene::PaperDemRecipe>(p, paper_table(), box(1e-3), params)),
                    Catch::Contains("'dt'") && Catch::Contains("Rayleigh"));
  params.dt_guard.enabled = false;  // explicit opt-out
  CHECK_NOTHROW(DemEngine<scene::PaperDemRecipe>(p, paper_table(), box(1e-3), params));
  params.dt_guard.enabled = true;
  params.dt = 3.25e-7;
  particles::ParticleStore outside = p;
  outside.position(1, 0) = 2e-3;
  CHECK_THROWS_WITH((DemEngine<scene::PaperDemRecipe>(outside, paper_table(), box(1e-3), params)),
                    Catch::Contains("position.y"));
  params.check_every_steps = 1;
  DemEngine<scene::PaperDemRecipe> engine(p, paper_table(), box(1e-3), params);
  engine.particles().velocity(0, 0) = std::nan("");
  CHECK_THROWS_WITH(engine.step(), Catch::Contains("particle id 0") && Catch::Contains("velocity.x"));
}

// check_state (at every rebuild and every check_every_steps) flags in one pass without
// messages, then names the first offender in particle order, velocity before position.
TEST_CASE("the state check names the first bad particle and the quantity", "[scene]") {
  particles::ParticleStore p;
  p.resize(3);
  for (Index i = 0; i < 3; ++i) p.set_sphere(i, Vec3(0.2e-3 + 0.3e-3 * real(i), 0.5e-3, 0.5e-3), 75e-6, 1000.0);
  DemEngine<scene::PaperDemRecipe>::Params params;
  params.dt = 3.25e-7;
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* what;
    void (*spoil)(particles::ParticleStore&);
    const char* expected;  // the message names the particle and the quantity
  };
  const Case cases[] = {
      {"fast", [](particles::ParticleStore& q) { q.velocity(1, 1) = -60.0; }, "particle id 1, speed"},
      {"NaN velocity", [](particles::ParticleStore& q) { q.velocity(2, 2) = std::nan(""); }, "particle id 2, velocity.z"},
      {"NaN position", [](particles::ParticleStore& q) { q.position(0, 1) = std::nan(""); }, "particle id 1, position.x"},
      {"outside a wall", [](particles::ParticleStore& q) { q.position(1, 2) = 1.2e-3; }, "particle id 2, position.y"},
      {"infinite", [](particles::ParticleStore& q) { q.position(2, 0) = std::numeric_limits<double>::infinity(); },
       "particle id 0, position.z"},
      {"two bad: the first", [](particles::ParticleStore& q) {
         q.velocity(0, 2) = 70.0;
         q.position(0, 1) = std::nan("");
       }, "particle id 1, position.x"},
      {"velocity before position", [](particles::ParticleStore& q) {
         q.position(0, 1) = std::nan("");
         q.velocity(1, 1) = std::nan("");
       }, "particle id 1, velocity.y"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    DemEngine<scene::PaperDemRecipe> engine(p, paper_table(), box(1e-3), params);
    CHECK_NOTHROW(engine.check_state());
    c.spoil(engine.particles());
    CHECK_THROWS_WITH(engine.check_state(), Catch::Contains(c.expected));
  }
  // On a periodic axis a position past the box is no error (it is wrapped), a non-finite one is.
  search::Domain periodic = box(1e-3);
  periodic.periodic[0] = true;
  DemEngine<scene::PaperDemRecipe> engine(p, paper_table(), periodic, params);
  engine.particles().position(0, 2) = 1.5e-3;
  CHECK_NOTHROW(engine.check_state());
  engine.particles().position(0, 2) = inf;
  CHECK_THROWS_WITH(engine.check_state(), Catch::Contains("particle id 2, position.x"));
}
