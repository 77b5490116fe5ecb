// DemEngine with OpenMP chunks (Params::threads): bit-identical run to run for a fixed thread
// count, and equal to the serial run up to the round-off of re-associated force sums.
#include "jammed_block.hpp"

#include <fluidbed/particles/packing.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace fluidbed;

namespace {

// Two threads only: the test machines have two cores, and an oversubscribed OpenMP team spends
// its time spinning in barriers.
// A jammed, jostling block of 4000 paper particles: spheres grown by 5 % after a lattice
// placement (so most neighbours overlap at once) with random velocities, in a walled box.
template <class Recipe>
struct Run {
  Matrix3X position, velocity, angular_velocity;
  Index contacts = 0, rebuilds = 0;
  int chunks = 0;
};

template <class Recipe>
Run<Recipe> run(int threads) {
  test::JammedBlock block = test::jammed_block(4000, 8e-3, 7);
  typename scene::DemEngine<Recipe>::Params params;
  params.threads = threads;
  params.skin = 3e-6;  // rebuild (and every 2nd time reorder) often, so partitions are redone
  params.sort_every_rebuilds = 2;
  scene::DemEngine<Recipe> engine(block.particles, block.materials, block.domain, params);
  for (int n = 0; n < 80; ++n) engine.step();
  Run<Recipe> out;
  const auto& q = engine.particles();
  out.position.resize(3, q.size());
  out.velocity.resize(3, q.size());
  out.angular_velocity.resize(3, q.size());
  for (Index i = 0; i < q.size(); ++i) {  // by id: the runs may have sorted differently
    const Index id = q.id[static_cast<std::size_t>(i)];
    out.position.col(id) = q.position.col(i);
    out.velocity.col(id) = q.velocity.col(i);
    out.angular_velocity.col(id) = q.angular_velocity.col(i);
  }
  out.contacts = engine.pair_contact_count();
  out.rebuilds = engine.list_rebuilds();
  out.chunks = engine.force_chunks();
  return out;
}

template <class Recipe>
void check_threads() {
  const auto serial = run<Recipe>(1);
  const auto two = run<Recipe>(2);
  const auto two_again = run<Recipe>(2);
  REQUIRE(serial.chunks == 1);
  REQUIRE(serial.contacts > 1000);  // still jammed at the end: the pair loop has real work
  REQUIRE(serial.rebuilds > 3);
#ifdef _OPENMP
  REQUIRE(two.chunks == 2);
#endif
  // Bit-identical for a fixed thread count: exact equality, no tolerance.
  CHECK((two.position.array() == two_again.position.array()).all());
  CHECK((two.velocity.array() == two_again.velocity.array()).all());
  CHECK((two.angular_velocity.array() == two_again.angular_velocity.array()).all());
  // Against the serial run only the association of each particle's force sum differs (a few
  // ulp per step, amplified by the chaotic contact network over 80 steps): velocities agree
  // to 1e-6 of their norm, far below the 0.05 m/s they change by. A lost or doubled chunk
  // contribution would move them by O(1) of the force.
  CHECK((two.velocity - serial.velocity).norm() <= 1e-6 * serial.velocity.norm());
  CHECK((two.position - serial.position).norm() <= 1e-9 * serial.position.norm());
}

}  // namespace

TEST_CASE("threaded pair loop: bit-identical per thread count, equal to serial up to round-off", "[scene][threads]") {
  SECTION("paper recipe (history, torques)") { check_threads<scene::PaperDemRecipe>(); }
  SECTION("frictionless recipe") { check_threads<scene::FrictionlessDemRecipe>(); }
}
