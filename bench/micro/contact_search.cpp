// Broad-phase contact search: build and iterate times (ns per particle) of brute force (N = 1e4
// only), linked cells and Verlet lists (skin 0.1 d and 0.3 d; half and full stencils) on a
// dense bed of the paper's particles (d = 0.15 +- 0.00625 mm, box 5.4 mm x H x 1.25 mm with
// walls), with the particles sorted by cell or shuffled; plus the Verlet displacement check,
// the cell sort, and the packing generators.
//
// The bed: lattice_packing, hexagonal layers at a bulk solid fraction of 0.59 (the paper's
// settled voidage, about 0.41), a fifth of the free space as gap and the rest as random jitter,
// then every particle moved by a random offset of up to 0.06 d per axis so that some neighbouring
// pairs touch or overlap slightly, as in a settled bed (the contact count is printed).
// Run: micro_contact_search [--benchmark_filter=...] [--benchmark_format=json]
#include <fluidbed/core/random.hpp>
#include <fluidbed/particles/packing.hpp>
#include <fluidbed/search/brute_force.hpp>
#include <fluidbed/search/linked_cells.hpp>
#include <fluidbed/search/verlet_list.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

using fluidbed::ArrayX;
using fluidbed::Index;
using fluidbed::Matrix3X;
using fluidbed::real;
using fluidbed::Vec3;
using fluidbed::search::Domain;
using fluidbed::search::LinkedCells;
using fluidbed::search::Stencil;
using fluidbed::search::VerletList;

namespace {

constexpr real d_mean = 0.15e-3;
constexpr real d_half = 0.00625e-3;
constexpr real bed_fraction = 0.59;

struct Bed {
  Matrix3X position;
  ArrayX radius;
  Domain domain;
};

fluidbed::particles::PackingParams bed_params(Index n, real height) {
  fluidbed::particles::PackingParams p;
  p.lower = Vec3::Zero();
  p.upper = Vec3(5.4e-3, height, 1.25e-3);
  p.count = n;
  p.mean_diameter = d_mean;
  p.diameter_half_width = d_half;
  const real mean_cube = d_mean * (d_mean * d_mean + d_half * d_half);
  p.lattice_spacing = std::cbrt(std::sqrt(2.0) * fluidbed::pi / 6.0 * mean_cube / bed_fraction);
  p.gap = 0.2 * (p.lattice_spacing - p.max_diameter());
  p.seed = 2024;
  return p;
}

// The bed of n particles in cell order (sorted = true) or in a random order.
const Bed& bed(Index n, bool sorted) {
  static std::map<std::pair<Index, bool>, Bed> cache;
  const auto key = std::make_pair(n, sorted);
  auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  // Height of the lattice bed plus a margin (walls thin the layers a little).
  real height = 1.3 * static_cast<real>(n) * fluidbed::pi / 6.0 * d_mean * d_mean * d_mean / (bed_fraction * 5.4e-3 * 1.25e-3);
  fluidbed::particles::Packing packing;
  for (;; height *= 1.1) {
    try {
      packing = fluidbed::particles::lattice_packing(bed_params(n, height));
      break;
    } catch (const fluidbed::InvalidParameter&) {
    }
  }
  fluidbed::Random random(99);
  for (Index i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) packing.position(a, i) += 0.06 * d_mean * random.uniform(-1.0, 1.0);
  Bed out;
  out.domain.lower = Vec3::Zero();
  out.domain.upper = Vec3(5.4e-3, height, 1.25e-3);
  std::vector<Index> order(static_cast<std::size_t>(n));
  if (sorted) {
    LinkedCells cells;
    order = cells.cell_order(packing.position, packing.radius, out.domain);
  } else {
    std::iota(order.begin(), order.end(), Index{0});
    for (Index k = n - 1; k > 0; --k)
      std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(random.below(static_cast<std::uint64_t>(k + 1)))]);
  }
  out.position.resize(3, n);
  out.radius.resize(n);
  for (Index k = 0; k < n; ++k) {
    out.position.col(k) = packing.position.col(order[static_cast<std::size_t>(k)]);
    out.radius(k) = packing.radius(order[static_cast<std::size_t>(k)]);
  }
  return cache.emplace(key, std::move(out)).first->second;
}

void per_particle(benchmark::State& state, Index n, Index pairs) {
  state.counters["per_particle"] = benchmark::Counter(static_cast<double>(n),
                                                         benchmark::Counter::kIsIterationInvariantRate |
                                                             benchmark::Counter::kInvert);
  state.counters["pairs_per_particle"] = static_cast<double>(pairs) / static_cast<double>(n);
}

// The cheap pair loop: count the listed pairs that overlap.
template <class List>
Index count_overlaps(const List& list, const Matrix3X& x, const ArrayX& r) {
  const auto& offsets = list.offsets();
  const auto& neighbors = list.neighbors();
  Index overlaps = 0;
  const Index n = x.cols();
  for (Index i = 0; i < n; ++i) {
    const real xi = x(0, i), yi = x(1, i), zi = x(2, i), ri = r(i);
    for (Index k = offsets[static_cast<std::size_t>(i)]; k < offsets[static_cast<std::size_t>(i + 1)]; ++k) {
      const Index j = neighbors[static_cast<std::size_t>(k)];
      const real dx = x(0, j) - xi, dy = x(1, j) - yi, dz = x(2, j) - zi, s = ri + r(j);
      overlaps += dx * dx + dy * dy + dz * dz < s * s;
    }
  }
  return overlaps;
}

// Arguments: N, sorted (1) or shuffled (0), threads (0: all).
template <class List>
List make_list(real skin_in_d, Stencil stencil, int threads) {
  typename List::Params params;
  params.skin = skin_in_d * d_mean;
  params.stencil = stencil;
  params.max_threads = threads;
  params.parallel_threshold = threads == 1 ? std::numeric_limits<Index>::max() : 0;
  return List(params);
}

template <class List>
void build(benchmark::State& state, real skin_in_d, Stencil stencil) {
  const Bed& b = bed(state.range(0), state.range(1) != 0);
  List list = make_list<List>(skin_in_d, stencil, static_cast<int>(state.range(2)));
  list.build(b.position, b.radius, b.domain);  // warm the buffers, as in a run
  for (auto _ : state) {
    list.build(b.position, b.radius, b.domain);
    benchmark::DoNotOptimize(list.neighbors().data());
  }
  per_particle(state, b.position.cols(), list.pair_count());
  state.counters["MiB"] = static_cast<double>(list.memory_bytes()) / (1024.0 * 1024.0);
}

template <class List>
void iterate(benchmark::State& state, real skin_in_d) {
  const Bed& b = bed(state.range(0), state.range(1) != 0);
  List list = make_list<List>(skin_in_d, Stencil::half, 1);
  list.build(b.position, b.radius, b.domain);
  Index overlaps = 0;
  for (auto _ : state) {
    overlaps = count_overlaps(list, b.position, b.radius);
    benchmark::DoNotOptimize(overlaps);
  }
  per_particle(state, b.position.cols(), list.pair_count());
  state.counters["overlaps_per_particle"] = static_cast<double>(overlaps) / static_cast<double>(b.position.cols());
}

void BM_BruteForce_Build(benchmark::State& state) {
  const Bed& b = bed(state.range(0), state.range(1) != 0);
  Index pairs = 0;
  for (auto _ : state) {
    const auto list = fluidbed::search::brute_force_pairs(b.position, b.radius, b.domain, 0.0);
    pairs = static_cast<Index>(list.size());
    benchmark::DoNotOptimize(list.data());
  }
  per_particle(state, b.position.cols(), pairs);
}

void BM_BruteForce_Iterate(benchmark::State& state) {
  const Bed& b = bed(state.range(0), state.range(1) != 0);
  const auto list = fluidbed::search::brute_force_pairs(b.position, b.radius, b.domain, 0.0);
  Index overlaps = 0;
  for (auto _ : state) {
    overlaps = 0;
    for (const auto& pr : list) {
      const Vec3 d = b.position.col(pr.second) - b.position.col(pr.first);
      const real s = b.radius(pr.first) + b.radius(pr.second);
      overlaps += d.squaredNorm() < s * s;
    }
    benchmark::DoNotOptimize(overlaps);
  }
  per_particle(state, b.position.cols(), static_cast<Index>(list.size()));
}

void BM_LinkedCells_Build_Half(benchmark::State& s) { build<LinkedCells>(s, 0.0, Stencil::half); }
void BM_LinkedCells_Build_Full(benchmark::State& s) { build<LinkedCells>(s, 0.0, Stencil::full); }
void BM_Verlet01_Build_Half(benchmark::State& s) { build<VerletList>(s, 0.1, Stencil::half); }
void BM_Verlet03_Build_Half(benchmark::State& s) { build<VerletList>(s, 0.3, Stencil::half); }
void BM_Verlet03_Build_Full(benchmark::State& s) { build<VerletList>(s, 0.3, Stencil::full); }
void BM_LinkedCells_Iterate(benchmark::State& s) { iterate<LinkedCells>(s, 0.0); }
void BM_Verlet01_Iterate(benchmark::State& s) { iterate<VerletList>(s, 0.1); }
void BM_Verlet03_Iterate(benchmark::State& s) { iterate<VerletList>(s, 0.3); }

// A Verlet update() that finds every displacement under skin/2: the per-step cost between builds.
void BM_Verlet01_UpdateNoRebuild(benchmark::State& state) {
  const Bed& b = bed(state.range(0), state.range(1) != 0);
  VerletList list = make_list<VerletList>(0.1, Stencil::half, static_cast<int>(state.range(2)));
  list.build(b.position, b.radius, b.domain);
  for (auto _ : state) benchmark::DoNotOptimize(list.update(b.position, b.radius, b.domain));
  per_particle(state, b.position.cols(), list.pair_count());
}

// cell_order plus the permutation of positions and radii (what the engine does to sort).
void BM_CellOrder_Permute(benchmark::State& state) {
  const Bed& b = bed(state.range(0), state.range(1) != 0);
  VerletList list = make_list<VerletList>(0.1, Stencil::half, 1);
  Matrix3X x(3, b.position.cols());
  ArrayX r(b.position.cols());
  for (auto _ : state) {
    const auto order = list.cell_order(b.position, b.radius, b.domain);
    for (Index k = 0; k < x.cols(); ++k) {
      x.col(k) = b.position.col(order[static_cast<std::size_t>(k)]);
      r(k) = b.radius(order[static_cast<std::size_t>(k)]);
    }
    benchmark::DoNotOptimize(x.data());
  }
  per_particle(state, b.position.cols(), 0);
}

// The generators at the paper's 430,360 particles: a lattice bed (solid fraction 0.59) and
// random sequential addition at solid fraction 0.25 in a box tall enough for it.
void BM_LatticePacking(benchmark::State& state) {
  const Index n = state.range(0);
  const auto p = bed_params(n, 1.3 * static_cast<real>(n) * fluidbed::pi / 6.0 * d_mean * d_mean * d_mean /
                                   (bed_fraction * 5.4e-3 * 1.25e-3));
  for (auto _ : state) benchmark::DoNotOptimize(fluidbed::particles::lattice_packing(p).position.data());
  per_particle(state, n, 0);
}
void BM_RandomPacking(benchmark::State& state) {
  const Index n = state.range(0);
  auto p = bed_params(n, 1.0);
  const real mean_cube = d_mean * (d_mean * d_mean + d_half * d_half);
  p.gap = 0.0;
  p.upper(1) = static_cast<real>(n) * fluidbed::pi / 6.0 * mean_cube / (0.25 * 5.4e-3 * 1.25e-3);
  for (auto _ : state) benchmark::DoNotOptimize(fluidbed::particles::random_packing(p).position.data());
  per_particle(state, n, 0);
}

void sizes_and_orders(benchmark::internal::Benchmark* b) {
  for (Index n : {10000, 100000, 430360})
    for (int sorted : {1, 0}) b->Args({n, sorted, 1});
  b->Unit(benchmark::kMillisecond);
}
void parallel(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2, 4, 8, 16}) b->Args({430360, 1, threads});
  b->Unit(benchmark::kMillisecond)->UseRealTime();  // CPU time would count the calling thread only
}

}  // namespace

BENCHMARK(BM_BruteForce_Build)->Args({10000, 1, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BruteForce_Iterate)->Args({10000, 1, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LinkedCells_Build_Half)->Apply(sizes_and_orders);
BENCHMARK(BM_LinkedCells_Build_Full)->Apply(sizes_and_orders);
BENCHMARK(BM_Verlet01_Build_Half)->Apply(sizes_and_orders);
BENCHMARK(BM_Verlet03_Build_Half)->Apply(sizes_and_orders);
BENCHMARK(BM_Verlet03_Build_Full)->Apply(sizes_and_orders);
BENCHMARK(BM_LinkedCells_Iterate)->Apply(sizes_and_orders);
BENCHMARK(BM_Verlet01_Iterate)->Apply(sizes_and_orders);
BENCHMARK(BM_Verlet03_Iterate)->Apply(sizes_and_orders);
BENCHMARK(BM_Verlet01_UpdateNoRebuild)->Apply(sizes_and_orders);
BENCHMARK(BM_CellOrder_Permute)->Apply(sizes_and_orders);
BENCHMARK(BM_LinkedCells_Build_Half)->Name("BM_LinkedCells_Build_Half_Threads")->Apply(parallel);
BENCHMARK(BM_Verlet03_Build_Half)->Name("BM_Verlet03_Build_Half_Threads")->Apply(parallel);
BENCHMARK(BM_LatticePacking)->Arg(430360)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RandomPacking)->Arg(430360)->Unit(benchmark::kMillisecond);
