// DemEngine with OpenMP chunks (Params::threads, chunks_per_thread): bit-identical run to run
// for a fixed thread count and chunks per thread, and equal to the serial run up to the
// round-off of re-associated force sums; also on an unsorted bed, whose seams
// (scene/chunk_partition.hpp) are most of the rows.
#include "jammed_block.hpp"

#include <fluidbed/particles/packing.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

using namespace fluidbed;

namespace {

// Two threads, but for one 3-thread case: the test machines have two cores, and an
// oversubscribed OpenMP team spends its time in barriers.
// A jammed, jostling block of paper particles (4000 unless said): spheres grown by 5 % after a
// lattice placement (so most neighbours overlap at once) with random velocities, in a walled box.
template <class Recipe>
struct Run {
  Matrix3X position, velocity, angular_velocity;
  Index contacts = 0, rebuilds = 0, seam_rows = 0, prefetch_ahead = 0;
  int chunks = 0, threads = 0;
  bool seams_disjoint = true;
};

// The block's particles in a random order (the engine keeps it when it never sorts).
particles::ParticleStore shuffled(const particles::ParticleStore& p, std::uint64_t seed) {
  std::vector<Index> order(static_cast<std::size_t>(p.size()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Index>(i);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(seed));
  particles::ParticleStore q;
  q.resize(p.size());
  for (Index i = 0; i < p.size(); ++i) {
    const Index from = order[static_cast<std::size_t>(i)];
    q.set_sphere(i, p.position.col(from), p.radius(from), p.mass(from) / sphere_volume(p.radius(from)));
    q.velocity.col(i) = p.velocity.col(from);
    q.id[static_cast<std::size_t>(i)] = p.id[static_cast<std::size_t>(from)];
  }
  return q;
}

template <class Recipe>
bool same_state(const Run<Recipe>& a, const Run<Recipe>& b) {
  return (a.position.array() == b.position.array()).all() && (a.velocity.array() == b.velocity.array()).all() &&
         (a.angular_velocity.array() == b.angular_velocity.array()).all();
}

// count particles; unsorted: shuffled and never re-sorted; prefetch: Params::prefetch_ahead.
template <class Recipe>
Run<Recipe> run(int threads, Index count = 4000, bool unsorted = false, Index prefetch = -1, int chunks_per_thread = 2) {
  test::JammedBlock block = test::jammed_block(count, 2e-6 * real(count), 7);
  typename scene::DemEngine<Recipe>::Params params;
  params.threads = threads;
  params.skin = 3e-6;  // rebuild (and every 2nd time reorder) often, so partitions are redone
  params.sort_every_rebuilds = unsorted ? 0 : 2;
  params.prefetch_ahead = prefetch;
  params.chunks_per_thread = chunks_per_thread;
  if (unsorted) block.particles = shuffled(block.particles, 13);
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
  out.chunks = engine.pair_partition().chunks();
  out.threads = engine.force_threads();
  out.seam_rows = engine.seam_rows();
  out.seams_disjoint = engine.pair_partition().seams_disjoint;
  out.prefetch_ahead = engine.prefetch_ahead();
  return out;
}

// `chunks`: the pair loop's chunks expected with `threads` threads and `chunks_per_thread`.
template <class Recipe>
void check_threads(int threads = 2, Index count = 4000, bool unsorted = false, int chunks_per_thread = 2,
                   int chunks = 2) {
  const auto serial = run<Recipe>(1, count, unsorted, -1, chunks_per_thread);
  const auto two = run<Recipe>(threads, count, unsorted, -1, chunks_per_thread);
  const auto two_again = run<Recipe>(threads, count, unsorted, -1, chunks_per_thread);
  REQUIRE(serial.chunks == 1);
  REQUIRE(serial.threads == 1);
  REQUIRE(serial.contacts > 1000);  // still jammed at the end: the pair loop has real work
  REQUIRE(serial.rebuilds > 3);
#ifdef _OPENMP
  REQUIRE(two.threads == threads);
  REQUIRE(two.chunks == chunks);
  REQUIRE(two.seam_rows > 0);  // the seams' pass ran
  if (unsorted) {
    CHECK(two.seam_rows > count / 2);  // neighbours anywhere: most rows cross a boundary
    CHECK_FALSE(two.seams_disjoint);   // and the seams run one after the other
  }
#endif
  // Bit-identical for a fixed thread count: exact equality, no tolerance.
  CHECK(same_state(two, two_again));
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

TEST_CASE("threaded pair loop on an unsorted bed: seams in one pass, still equal to serial", "[scene][threads]") {
  // 3 chunks (6000 particles, >= 2000 each) on a shuffled bed that is never re-sorted: the seams'
  // windows overlap, so they run one after another (the single-thread path of the seam pass).
  check_threads<scene::PaperDemRecipe>(3, 6000, true, 2, 3);
}

TEST_CASE("threaded pair loop with several chunks per thread: bit-identical, equal to serial", "[scene][threads]") {
  // 12,000 particles allow 6 chunks of >= 2000: 2 threads x 3 chunks each (five seams, two of
  // them inside a thread's run), and 1 per thread; a bed of 4000 allows only 2.
  SECTION("three per thread") { check_threads<scene::PaperDemRecipe>(2, 12000, false, 3, 6); }
  SECTION("one per thread") { check_threads<scene::PaperDemRecipe>(2, 12000, false, 1, 2); }
  SECTION("capped by the bed's size") { check_threads<scene::FrictionlessDemRecipe>(2, 4000, false, 8, 2); }
  CHECK_THROWS_WITH(run<scene::PaperDemRecipe>(2, 4000, false, -1, 0), Catch::Contains("chunks_per_thread"));
  CHECK_THROWS_WITH(run<scene::PaperDemRecipe>(2, 4000, false, -1, 65), Catch::Contains("chunks_per_thread"));
}

TEST_CASE("the pair kernel's lookahead prefetch changes no value", "[scene][threads]") {
  // Params::prefetch_ahead only requests cache lines: off, the list's reach (-1), a short and a
  // past-the-end distance (clipped to the rows' write window) must give the same bits, on one
  // thread and on two (where the window is the chunk's own particles).
  for (int threads : {1, 2}) {
    const auto none = run<scene::PaperDemRecipe>(threads, 4000, false, 0);
    const auto reach = run<scene::PaperDemRecipe>(threads, 4000, false, -1);
    CHECK(none.prefetch_ahead == 0);
    // Cell-sorted, a row's partners lie within a few cell layers ahead: well inside the bed.
    CHECK(reach.prefetch_ahead > 16);
    CHECK(reach.prefetch_ahead < 4000);
    CHECK(same_state(none, reach));
    CHECK(same_state(none, run<scene::PaperDemRecipe>(threads, 4000, false, 3)));
    CHECK(same_state(none, run<scene::PaperDemRecipe>(threads, 4000, false, 1000000)));
  }
  CHECK_THROWS_WITH(run<scene::PaperDemRecipe>(1, 4000, false, -2), Catch::Contains("prefetch_ahead"));
}

namespace {

// Consecutive blocks of `size` particles (the interface finish_step_blocks takes).
struct FixedBlocks {
  Index count = 0, size = 1;
  Index blocks() const { return (count + size - 1) / size; }
  Index begin(Index b) const { return b * size; }
  Index end(Index b) const { return std::min(count, (b + 1) * size); }
};

// finish_step_blocks with a per-block force (a fixed push per particle, different for each)
// against the same force added first and finish_step(): the same arithmetic per value, so only
// exact equality is right. AB3 takes the fused per-block advance; velocity Verlet the fallback.
template <class Recipe>
void check_finish_step_blocks(int threads) {
  using Engine = scene::DemEngine<Recipe>;
  const test::JammedBlock block = test::jammed_block(1500, 3.2e-3, 5);
  typename Engine::Params params;
  params.threads = threads;
  Engine by_blocks(block.particles, block.materials, block.domain, params);
  Engine reference(block.particles, block.materials, block.domain, params);
  const Index n = block.particles.size();
  const FixedBlocks blocks{n, 97};
  auto push = [&](Engine& e, Index p) {
    e.particles().force.col(p) += Vec3(1e-9 * real(p % 7), -2e-9, 3e-10 * real(p % 3));
  };
  for (int s = 0; s < 40; ++s) {
    for (Engine* e : {&by_blocks, &reference}) {
      e->begin_step();
      e->compute_contact_forces();
    }
    by_blocks.finish_step_blocks(blocks, [&](Index b) {
      for (Index p = blocks.begin(b); p < blocks.end(b); ++p) push(by_blocks, p);
    });
    for (Index p = 0; p < n; ++p) push(reference, p);
    reference.finish_step();
  }
  CHECK(by_blocks.step_count() == reference.step_count());
  CHECK(by_blocks.particles().position == reference.particles().position);
  CHECK(by_blocks.particles().velocity == reference.particles().velocity);
  CHECK(by_blocks.particles().angular_velocity == reference.particles().angular_velocity);
  CHECK_FALSE(by_blocks.particles().velocity == block.particles.velocity);  // it moved
}

}  // namespace

TEST_CASE("finish_step_blocks: a per-block force before the advance gives finish_step's bits", "[scene][threads]") {
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    check_finish_step_blocks<scene::PaperDemRecipe>(threads);
    check_finish_step_blocks<scene::WithMotion<scene::PaperDemRecipe, integrate::VelocityVerletMotion>>(threads);
  }
}
