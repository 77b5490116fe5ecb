// Bit-identical restart (scene/scene_checkpoint.hpp): N + M steps without stopping equal N steps,
// a checkpoint on disk, a fresh scene loaded from it and M more steps, bit for bit (memcmp), for
// a frictional DemEngine (tangential history, rotation, walls, list rebuilds and reorders inside
// the window) and for a CoupledScene (gas AB3 history, inlet ramp mid-way, held voidage weights).
// Negative controls show that the compared bits do depend on the restored histories, so the
// equality cannot hold by accident. Rejections: wrong dt, wrong kind, truncated file; seeded
// byte flips in the records are refused or run, never crash.
#include "robust_scenes.hpp"

#include <fluidbed/scene/scene_checkpoint.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace fluidbed;
using namespace robust;

namespace {

// `tag` names the checkpoint file: ctest runs the test cases as parallel processes, so each
// case needs a file of its own.
template <class E = Engine>
void check_dem_restart(int threads, const std::string& tag) {
  const int n_steps = 40, m_steps = 60;
  const BasicDemSetup<E> setup(threads);
  auto straight = setup.make(setup.initial);
  for (int s = 0; s < n_steps + m_steps; ++s) straight->step();

  auto first = setup.make(setup.initial);
  for (int s = 0; s < n_steps; ++s) first->step();
  const Index rebuilds_at_save = first->list_rebuilds();
  REQUIRE(first->pair_contact_count() > 500);  // the friction history is far from empty
#ifdef _OPENMP
  REQUIRE(first->force_threads() == threads);
#endif
  const std::string path = scratch("dem_" + tag + ".bin");
  scene::save_checkpoint(*first, path, "dem test");

  auto resumed = setup.make(scene::checkpoint_particles<E>(path));
  CHECK(scene::load_checkpoint(*resumed, path).tag == "dem test");
  REQUIRE(resumed->step_count() == n_steps);
  REQUIRE(same_particles(resumed->particles(), first->particles()));
  // The same thread chunks as the saved run: they are cut on the contacts at the list's build,
  // which the checkpoint's reference positions restore (a cut on the current positions differs).
  CHECK(resumed->pair_partition().begin == first->pair_partition().begin);
  CHECK(resumed->pair_partition().inner_begin == first->pair_partition().inner_begin);
  CHECK(resumed->pair_partition().inner_end == first->pair_partition().inner_end);
  for (int s = 0; s < m_steps; ++s) resumed->step();

  // The window holds list rebuilds (history remapped by id) and at least one reorder.
  REQUIRE(straight->list_rebuilds() >= rebuilds_at_save + 2);
  CHECK(resumed->list_rebuilds() == straight->list_rebuilds());
  CHECK(resumed->step_count() == straight->step_count());
  CHECK(same_particles(resumed->particles(), straight->particles()));
  CHECK(same_bits(resumed->particles().force, straight->particles().force));

  // Negative control: the same particles without the histories (AB3 ramp restarts, friction
  // springs start at zero) give other bits, so the equality above is not vacuous.
  auto amnesiac = setup.make(scene::checkpoint_particles<E>(path));
  for (int s = 0; s < m_steps; ++s) amnesiac->step();
  CHECK_FALSE(same_bits(amnesiac->particles().velocity, straight->particles().velocity));
}

}  // namespace

TEST_CASE("DemEngine restart from a checkpoint is bit-identical, one chunk", "[physics][restart]") { check_dem_restart(1, "one_chunk"); }

TEST_CASE("DemEngine restart from a checkpoint is bit-identical, two OpenMP chunks", "[physics][restart]") {
  check_dem_restart(2, "two_chunks");
}

TEST_CASE("DemEngine restart is bit-identical with the history stored as double", "[physics][restart]") {
  check_dem_restart<scene::DemEngine<scene::PaperDemRecipeDoubleHistory>>(1, "double_history");
}

TEST_CASE("DemEngine restart is bit-identical with double AB3 rings; a float-ring engine refuses it", "[physics][restart]") {
  using DoubleRing = scene::DemEngine<scene::PaperDemRecipeDoubleRing>;
  check_dem_restart<DoubleRing>(1, "double_ring_restart");
  // The rings' records carry their element size: a double-ring checkpoint cannot be read into the
  // paper recipe's float rings (nor the reverse), which would otherwise be a silent conversion.
  const BasicDemSetup<DoubleRing> setup(1);
  auto engine = setup.make(setup.initial);
  for (int s = 0; s < 5; ++s) engine->step();
  const std::string path = scratch("dem_double_ring.bin");
  scene::save_checkpoint(*engine, path);
  const DemSetup float_setup(1);
  auto float_ring = float_setup.make(scene::checkpoint_particles<Engine>(path));
  CHECK_THROWS_WITH(scene::load_checkpoint(*float_ring, path),
                    Catch::Contains("dem.motion.position.history") && Catch::Contains("wrong element size"));
}

namespace {

void check_coupled_restart(int drag_every) {
  // 61 = 20 x 3 + 1: the checkpoint falls inside a held-weights interval of voidage_every = 3
  // (and, with drag_every = 5, inside a held-drag-coefficient interval: 61 = 12 x 5 + 1).
  const int n_steps = 61, m_steps = 60;
  CoupledSetup setup;
  setup.drag_every = drag_every;
  auto straight = setup.make(setup.initial);
  for (int s = 0; s < n_steps + m_steps; ++s) straight->step();

  auto first = setup.make(setup.initial);
  for (int s = 0; s < n_steps; ++s) first->step();
  REQUIRE(first->gas_substeps() >= 1);
  // One file per drag_every: ctest runs the test cases as parallel processes, and a shared name
  // let one case read the other's half-written checkpoint (a sanitize run failed so).
  const std::string path = scratch("coupled_drag" + std::to_string(drag_every) + ".bin");
  scene::save_checkpoint(*first, path, "coupled test");

  auto resumed = setup.make(scene::checkpoint_particles<CoupledSetup::Scene::Dem>(path));
  scene::load_checkpoint(*resumed, path);
  REQUIRE(same_gas(*resumed, *first));
  for (int s = 0; s < m_steps; ++s) resumed->step();
  CHECK(resumed->step_count() == straight->step_count());
  CHECK(same_particles(resumed->particles(), straight->particles()));
  CHECK(same_gas(*resumed, *straight));
  CHECK(same_bits(resumed->cell_force_density(), straight->cell_force_density()));

  // Negative control: the same state with the gas's AB3 history forgotten gives other gas bits.
  auto amnesiac = setup.make(scene::checkpoint_particles<CoupledSetup::Scene::Dem>(path));
  scene::load_checkpoint(*amnesiac, path);
  amnesiac->gas().reset_history();
  for (int s = 0; s < m_steps; ++s) amnesiac->step();
  CHECK_FALSE(same_bits(amnesiac->gas().conserved(), straight->gas().conserved()));
}

}  // namespace

TEST_CASE("CoupledScene restart from a checkpoint is bit-identical", "[physics][restart]") { check_coupled_restart(1); }

TEST_CASE("CoupledScene restart is bit-identical with held drag coefficients (drag_every 5)", "[physics][restart]") {
  check_coupled_restart(5);
}

TEST_CASE("checkpoint loads refuse a scene that does not match, another kind or a truncated file", "[physics][restart]") {
  const DemSetup setup(1);
  auto engine = setup.make(setup.initial);
  for (int s = 0; s < 5; ++s) engine->step();
  const std::string path = scratch("dem_small.bin");
  scene::save_checkpoint(*engine, path);
  CHECK(scene::is_scene_checkpoint(path));

  const DemSetup other_dt(1, 2.0e-7);
  auto wrong = other_dt.make(setup.initial);
  CHECK_THROWS_WITH(scene::load_checkpoint(*wrong, path), Catch::Contains("checkpoint dem.dt"));

  const CoupledSetup coupled;
  auto scene_c = coupled.make(coupled.initial);
  CHECK_THROWS_AS(scene::load_checkpoint(*scene_c, path), io::CheckpointError);

  // A file cut in the middle stops inside a record, with its name.
  const std::string cut = scratch("dem_cut.bin");
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  auto fresh = setup.make(setup.initial);
  CHECK_THROWS_AS(scene::load_checkpoint(*fresh, cut), io::CheckpointError);
  const std::string not_scene = scratch("not_a_scene.txt");
  std::ofstream(not_scene) << "hello\n";
  CHECK_FALSE(scene::is_scene_checkpoint(not_scene));
}

namespace {

// Byte ranges of the record payloads of a checkpoint file (after the 8-byte magic, each record
// is three uint64 (name length, element size, count), the name, then the payload).
std::vector<std::pair<std::size_t, std::size_t>> payload_ranges(const std::string& bytes) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t at = 8;
  while (at + 24 <= bytes.size()) {
    std::uint64_t h[3];
    std::memcpy(h, bytes.data() + at, sizeof(h));
    const std::size_t begin = at + 24 + h[0], length = h[1] * h[2];
    if (length > 0) out.emplace_back(begin, length);
    at = begin + length;
  }
  return out;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Flips 1-4 random payload bytes, loads into `fresh()` and takes 3 steps: each trial either runs
// or stops with CheckpointError, InvalidParameter or RunAborted (anything else escapes and fails
// the case; under scripts/sanitize.sh an out-of-bounds access fails it too).
template <class Make>
void corrupt_and_load(const std::string& path, Make&& fresh, int trials, std::uint64_t seed) {
  const std::string clean = file_bytes(path);
  const auto ranges = payload_ranges(clean);
  REQUIRE(ranges.size() > 20);
  std::mt19937_64 rng(seed);
  const std::string bad = path + ".corrupt";
  int loaded = 0, refused = 0;
  for (int t = 0; t < trials; ++t) {
    std::string bytes = clean;
    const int flips = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int f = 0; f < flips; ++f) {
      const auto& r = ranges[std::uniform_int_distribution<std::size_t>(0, ranges.size() - 1)(rng)];
      const std::size_t at = r.first + std::uniform_int_distribution<std::size_t>(0, r.second - 1)(rng);
      bytes[at] = static_cast<char>(bytes[at] ^ (1 << std::uniform_int_distribution<int>(0, 7)(rng)));
    }
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << bytes;
    auto scene = fresh();
    try {
      scene::load_checkpoint(*scene, bad);
      for (int s = 0; s < 3; ++s) scene->step();
      ++loaded;
    } catch (const io::CheckpointError&) {
      ++refused;
    } catch (const InvalidParameter&) {
      ++refused;
    } catch (const RunAborted&) {
      ++refused;
    }
  }
  CHECK(loaded + refused == trials);
  CHECK(refused > 0);  // the checks do fire on corrupt records
}

}  // namespace

TEST_CASE("corrupted checkpoints are refused or run, never read out of bounds", "[physics][restart]") {
  const DemSetup dem(1);
  auto engine = dem.make(dem.initial);
  for (int s = 0; s < 30; ++s) engine->step();
  const std::string dem_path = scratch("dem_fuzz.bin");
  scene::save_checkpoint(*engine, dem_path);
  corrupt_and_load(dem_path, [&] { return dem.make(dem.initial); }, 150, 5);

  const CoupledSetup coupled;
  auto scene_c = coupled.make(coupled.initial);
  for (int s = 0; s < 31; ++s) scene_c->step();
  const std::string coupled_path = scratch("coupled_fuzz.bin");
  scene::save_checkpoint(*scene_c, coupled_path);
  corrupt_and_load(coupled_path, [&] { return coupled.make(coupled.initial); }, 150, 6);
}

TEST_CASE("CoupledScene remakes the voidage weights after a particle reorder, not after every list rebuild",
          "[physics][coupling]") {
  // The weights are indexed by particle: a list rebuild that keeps the order leaves them valid
  // (they are held for voidage_every steps anyway), a reorder makes them stale. voidage_every is
  // beyond the run, so the updates are the constructor's and one per reorder (the first list
  // build sorts). A rebuild that remade them would add one per rebuild.
  CoupledSetup setup;
  setup.voidage_every = 1000;  // the largest allowed: the 999 steps below see none scheduled after step 0
  setup.skin = 1e-7;     // the lattice, falling from rest, rebuilds every hundred steps or so
  setup.sort_every = 3;  // and every third rebuild reorders
  auto scene = setup.make(setup.initial);
  for (int s = 0; s < 999; ++s) scene->step();
  const Index rebuilds = scene->dem().list_rebuilds(), reorders = scene->dem().particle_reorders();
  INFO(rebuilds << " rebuilds, " << reorders << " reorders");
  REQUIRE(reorders >= 2);
  REQUIRE(rebuilds >= reorders + 3);  // rebuilds that kept the order happened
  CHECK(scene->voidage_updates() == 1 + reorders);
}
