// Determinism: the same inputs and seed give bit-identical particle (and gas) states after N
// steps, run twice in one process, for a frictional DemEngine and a CoupledScene, with one force
// chunk and with two OpenMP chunks (Params::threads = 2; DemEngine promises bit-identical sums
// for a fixed thread count, dem_engine.hpp). A different seed gives different bits, so the
// comparison can fail.
#include "robust_scenes.hpp"

#include <catch2/catch.hpp>

using namespace fluidbed;
using namespace robust;

namespace {

particles::ParticleStore dem_run(int threads, std::uint64_t seed, int steps) {
  const DemSetup setup(threads, 3.25e-7, seed);
  auto engine = setup.make(setup.initial);
  for (int s = 0; s < steps; ++s) engine->step();
#ifdef _OPENMP
  REQUIRE(engine->force_threads() == threads);
#endif
  REQUIRE(engine->list_rebuilds() > 3);  // rebuilds and reorders happened on the way
  return engine->particles();
}

struct CoupledResult {
  particles::ParticleStore particles;
  ArrayX gas;
};

CoupledResult coupled_run(int threads, std::uint64_t seed, int steps) {
  CoupledSetup setup(threads > 1 ? 4000 : 600, seed);
  setup.threads = threads;
  setup.voidage_every = 1;
  auto scene = setup.make(setup.initial);
  for (int s = 0; s < steps; ++s) scene->step();
#ifdef _OPENMP
  REQUIRE(scene->dem().force_threads() == threads);
#endif
  return {scene->particles(), scene->gas().conserved()};
}

// The force pass run block by block inside the particle advance against the two-pass step:
// the same arithmetic in the same order, so only exact equality is right. Held weights and
// drag coefficients (every 3rd step), so fresh, held and reused-plan steps all occur.
CoupledResult coupled_run_pass(int threads, bool fused, int steps) {
  CoupledSetup setup(threads > 1 ? 4000 : 600, 3);
  setup.threads = threads;
  setup.voidage_every = 3;
  setup.drag_every = 3;
  setup.fused_force_pass = fused;
  auto scene = setup.make(setup.initial);
  for (int s = 0; s < steps; ++s) scene->step();
  REQUIRE(scene->interphase_forces().reaction_blocks().blocks() > (threads > 1 ? 4 : 1));
  return {scene->particles(), scene->gas().conserved()};
}

void check_dem(int threads) {
  const auto a = dem_run(threads, 11, 80);
  const auto b = dem_run(threads, 11, 80);
  CHECK(same_particles(a, b));
  CHECK(same_bits(a.force, b.force));
  CHECK(same_bits(a.torque, b.torque));
  const auto other = dem_run(threads, 12, 80);
  CHECK_FALSE(same_bits(a.velocity, other.velocity));
}

void check_coupled(int threads) {
  const auto a = coupled_run(threads, 1, 80);
  const auto b = coupled_run(threads, 1, 80);
  CHECK(same_particles(a.particles, b.particles));
  CHECK(same_bits(a.gas, b.gas));
  const auto other = coupled_run(threads, 2, 80);
  CHECK_FALSE(same_bits(a.particles.velocity, other.particles.velocity));
}

}  // namespace

TEST_CASE("DemEngine runs are bit-identical for the same seed, one chunk", "[physics][determinism]") { check_dem(1); }

TEST_CASE("DemEngine runs are bit-identical for the same seed, two OpenMP chunks", "[physics][determinism]") {
  check_dem(2);
}

TEST_CASE("CoupledScene runs are bit-identical for the same seed, one chunk", "[physics][determinism]") {
  check_coupled(1);
}

TEST_CASE("CoupledScene runs are bit-identical for the same seed, two OpenMP chunks", "[physics][determinism]") {
  check_coupled(2);
}

TEST_CASE("CoupledScene: the fused force pass gives the two-pass step's bits", "[physics][determinism]") {
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    const auto fused = coupled_run_pass(threads, true, 60);
    const auto two_pass = coupled_run_pass(threads, false, 60);
    CHECK(same_particles(fused.particles, two_pass.particles));
    CHECK(same_bits(fused.particles.force, two_pass.particles.force));
    CHECK(same_bits(fused.gas, two_pass.gas));
  }
}
