// DemEngine's two pair kernels (Params::pair_kernel): the blocked kernel (contact test, contact
// law across contacts, sums) gives the single-pass kernel's results, serial and with two
// chunks, for a recipe with tangential history and torques (stored as float or as double) and
// for a frictionless one.
#include "jammed_block.hpp"

#include <fluidbed/particles/packing.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace fluidbed;

namespace {

struct Result {
  Matrix3X position, velocity, angular_velocity;
  Index contacts = 0, wall_contacts = 0, rebuilds = 0;
};

// A jammed, jostling block of 3000 paper particles (grown 5 % after a lattice placement, random
// velocities) in a walled box; a small skin makes the lists rebuild and reorder often, so
// contacts start, end and have their history carried across rebuilds.
template <class Recipe>
Result run(scene::PairKernel kernel, int threads) {
  test::JammedBlock block = test::jammed_block(3000, 6e-3, 11);
  typename scene::DemEngine<Recipe>::Params params;
  params.pair_kernel = kernel;
  params.threads = threads;
  params.skin = 3e-6;
  params.sort_every_rebuilds = 2;
  scene::DemEngine<Recipe> engine(block.particles, block.materials, block.domain, params);
  for (int n = 0; n < 80; ++n) engine.step();
  Result out;
  const auto& q = engine.particles();
  out.position.resize(3, q.size());
  out.velocity.resize(3, q.size());
  out.angular_velocity.resize(3, q.size());
  for (Index i = 0; i < q.size(); ++i) {
    const Index id = q.id[static_cast<std::size_t>(i)];
    out.position.col(id) = q.position.col(i);
    out.velocity.col(id) = q.velocity.col(i);
    out.angular_velocity.col(id) = q.angular_velocity.col(i);
  }
  out.contacts = engine.pair_contact_count();
  out.wall_contacts = engine.wall_contact_count();
  out.rebuilds = engine.list_rebuilds();
  return out;
}

template <class Recipe>
void check_kernels(int threads) {
  const Result single = run<Recipe>(scene::PairKernel::single_pass, threads);
  const Result blocked = run<Recipe>(scene::PairKernel::blocked, threads);
  REQUIRE(single.contacts > 1000);  // the pair loop has real work, and more than one block
  REQUIRE(single.rebuilds > 3);     // history went through several remaps
  CHECK(blocked.rebuilds == single.rebuilds);
  // Both kernels evaluate the same expressions and add the forces in the same order; where the
  // blocked one is vectorised (-fno-math-errno) the compiler contracts multiply-adds
  // differently, one rounding (1e-16 relative) per operation, which the chaotic jammed
  // network amplifies over 80 steps (as the re-associated sums of dem_threads_test.cpp: same
  // bounds). A lost, doubled or mis-signed contact force, torque or stale history changes the
  // velocities by O(1) of the 0.05 m/s they change by.
  CHECK((blocked.velocity - single.velocity).norm() <= 1e-6 * single.velocity.norm());
  CHECK((blocked.position - single.position).norm() <= 1e-9 * single.position.norm());
  if constexpr (scene::DemEngine<Recipe>::integrates_rotation) {
    REQUIRE(single.angular_velocity.norm() > 0.0);
    CHECK((blocked.angular_velocity - single.angular_velocity).norm() <= 1e-6 * single.angular_velocity.norm());
  }
}

}  // namespace

TEST_CASE("blocked pair kernel gives the single-pass results", "[scene][kernel]") {
  SECTION("paper recipe, one chunk") { check_kernels<scene::PaperDemRecipe>(1); }
  SECTION("paper recipe, two chunks") { check_kernels<scene::PaperDemRecipe>(2); }
  SECTION("frictionless recipe, one chunk") { check_kernels<scene::FrictionlessDemRecipe>(1); }
  SECTION("paper recipe, history stored as double, one chunk") { check_kernels<scene::PaperDemRecipeDoubleHistory>(1); }
  SECTION("paper recipe, history stored as double, two chunks") { check_kernels<scene::PaperDemRecipeDoubleHistory>(2); }
}
