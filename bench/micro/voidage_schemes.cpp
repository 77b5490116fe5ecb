// Run time against error of the voidage schemes on the paper's grid (SPEC §7; docs/coupling.md):
// ns per particle to build the transfer weights with ExactOverlap (and with each of its fast
// paths off: planar batch, inside-one-cell shortcut, 2-D (uncut depth), small-sphere path),
// Divided (three sub-point sets) and Centroid, and the error each makes in the cell voidage
// against ExactOverlap (max and RMS over cells). Grid: 12 x 82 x 1 cells of 0.45 x 0.6 x 1.25 mm
// (2-D, case 1 height 0.049 m), 109,000 spheres of d = 150 um at random positions (mean eps 0.42).
// Also the voidage field, the Beetstra interphase-force kernel per particle, and its pass with
// the drag coefficients held (apply_held) on 1 and 2 threads.
// Prints Google Benchmark's table (counters: ns_per_particle from thread CPU time, eps_err_max,
// eps_err_rms, weights_per_particle) and, at exit, one JSON line with the same for every variant
// (ns_per_particle there is the fastest of the repetitions, e.g. --benchmark_repetitions=5).
#include <fluidbed/coupling/interphase_forces.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/voidage/centroid.hpp>
#include <fluidbed/voidage/divided.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::voidage;

namespace {

// Thread CPU time [s]: the machine is shared, so wall time would count other processes' work.
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Bed {
  fluid::Grid grid;
  Matrix3X position;
  ArrayX radius, volume, exact_eps;
  Bed() {
    grid.cells = {12, 82, 1};
    grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
    const double R = 75e-6, mean_eps = 0.42;
    const Index n = static_cast<Index>(std::lround((1 - mean_eps) * grid.cell_count() * grid.cell_volume() / sphere_volume(R)));
    std::mt19937_64 rng(2012);
    std::uniform_real_distribution<double> u01(0, 1);
    position.resize(3, n);
    radius = ArrayX::Constant(n, R);
    const Vec3 extent = grid.extent();
    for (Index p = 0; p < n; ++p)  // anywhere in x, y (some spheres cross the side walls); inside the depth
      position.col(p) = Vec3(extent[0] * u01(rng), extent[1] * u01(rng), R + (extent[2] - 2 * R) * u01(rng));
    volume = sphere_volumes(radius);
    TransferWeights w;
    ExactOverlap{}.build(grid, position, radius, w);
    voidage_field(grid, w, volume, exact_eps, VoidageFieldParams{1e-6});
  }
};

const Bed& bed() {
  static const Bed b;
  return b;
}

struct Summary {
  double ns_per_particle = 0, eps_err_max = 0, eps_err_rms = 0, weights_per_particle = 0;
};
struct JsonAtExit {
  std::map<std::string, Summary> rows;
  ~JsonAtExit() {
    std::printf("{\"bench\":\"voidage_schemes\",\"particles\":%lld,\"cells\":%lld,\"schemes\":{",
                static_cast<long long>(bed().radius.size()), static_cast<long long>(bed().grid.cell_count()));
    bool first = true;
    for (const auto& [name, s] : rows) {
      std::printf("%s\"%s\":{\"ns_per_particle\":%.2f,\"eps_err_max\":%.3e,\"eps_err_rms\":%.3e,\"weights_per_particle\":%.3f}",
                  first ? "" : ",", name.c_str(), s.ns_per_particle, s.eps_err_max, s.eps_err_rms, s.weights_per_particle);
      first = false;
    }
    std::printf("}}\n");
  }
};
JsonAtExit json;

template <class Scheme>
void run_scheme(benchmark::State& state, const Scheme& scheme, const std::string& label) {
  const Bed& b = bed();
  TransferWeights w;
  scheme.build(b.grid, b.position, b.radius, w);  // warm-up: capacities reserved
  double seconds = 0;
  std::int64_t builds = 0;
  for (auto _ : state) {
    const double t0 = cpu_seconds();
    scheme.build(b.grid, b.position, b.radius, w);
    seconds += cpu_seconds() - t0;
    ++builds;
    benchmark::DoNotOptimize(w.weights.data());
  }
  ArrayX eps;
  voidage_field(b.grid, w, b.volume, eps, VoidageFieldParams{1e-6});
  const ArrayX error = (eps - b.exact_eps).abs();
  double max_error = 0, sum_sq = 0;
  for (Index c = 0; c < error.size(); ++c) {
    max_error = std::max(max_error, error(c));
    sum_sq += error(c) * error(c);
  }
  const Index n = b.radius.size();
  Summary s;
  s.ns_per_particle = 1e9 * seconds / (double(builds) * double(n));
  s.eps_err_max = max_error;
  s.eps_err_rms = std::sqrt(sum_sq / double(error.size()));
  s.weights_per_particle = double(w.cells.size()) / double(n);
  // Keep the fastest repetition: on a shared machine the minimum is the least disturbed figure.
  const auto seen = json.rows.find(label);
  if (seen != json.rows.end() && seen->second.ns_per_particle < s.ns_per_particle)
    s.ns_per_particle = seen->second.ns_per_particle;
  json.rows[label] = s;
  state.counters["ns_per_particle"] = s.ns_per_particle;
  state.counters["eps_err_max"] = s.eps_err_max;
  state.counters["eps_err_rms"] = s.eps_err_rms;
  state.counters["weights_per_particle"] = s.weights_per_particle;
  state.SetItemsProcessed(state.iterations() * n);
}

ExactOverlap exact_with(bool shortcut, bool cut_depth, bool small_path = true, bool planar_batch = true) {
  ExactOverlap::Params p;
  p.planar_batch = planar_batch;
  p.inside_one_cell_shortcut = shortcut;
  p.cut_single_cell_axes = cut_depth;
  p.small_sphere_path = small_path;
  return ExactOverlap(p);
}
Divided divided_with(int shells, int points, bool shortcut = true) {
  Divided::Params p;
  p.radial_shells = shells;
  p.points_per_shell = points;
  p.inside_one_cell_shortcut = shortcut;
  return Divided(p);
}

void BM_Exact(benchmark::State& s) { run_scheme(s, exact_with(true, false), "Exact"); }
void BM_Exact_ScalarPath(benchmark::State& s) { run_scheme(s, exact_with(true, false, true, false), "Exact_scalar_path"); }
void BM_Exact_NoInsideShortcut(benchmark::State& s) { run_scheme(s, exact_with(false, false), "Exact_no_inside_shortcut"); }
void BM_Exact_CutDepth(benchmark::State& s) { run_scheme(s, exact_with(true, true), "Exact_cut_depth_faces"); }
void BM_Exact_GeneralPath(benchmark::State& s) { run_scheme(s, exact_with(true, false, false), "Exact_general_path"); }
void BM_Exact_NoFastPaths(benchmark::State& s) { run_scheme(s, exact_with(false, true, false), "Exact_no_fast_paths"); }
void BM_Divided_2x8(benchmark::State& s) { run_scheme(s, divided_with(2, 8), "Divided_16"); }
void BM_Divided_3x10(benchmark::State& s) { run_scheme(s, divided_with(3, 10), "Divided_30_default"); }
void BM_Divided_4x16(benchmark::State& s) { run_scheme(s, divided_with(4, 16), "Divided_64"); }
void BM_Divided_3x10_NoInsideShortcut(benchmark::State& s) {
  run_scheme(s, divided_with(3, 10, false), "Divided_30_no_inside_shortcut");
}
void BM_Centroid(benchmark::State& s) { run_scheme(s, Centroid{}, "Centroid"); }

void BM_VoidageField(benchmark::State& state) {
  const Bed& b = bed();
  TransferWeights w;
  ExactOverlap{}.build(b.grid, b.position, b.radius, w);
  ArrayX eps;
  for (auto _ : state) {
    benchmark::DoNotOptimize(voidage_field(b.grid, w, b.volume, eps, VoidageFieldParams{1e-6}));
  }
  state.SetItemsProcessed(state.iterations() * b.radius.size());
}

// A fluidized bed's gas on the bed's grid, with the exact voidage of `position`: weights, eps,
// rho, u (0.02 m/s up) and grad p (the bed's weight), for the interphase-force benches.
struct GasOnBed {
  TransferWeights weights;
  ArrayX eps, rho;
  Matrix3X u, grad_p;
  GasOnBed(const Bed& b, const Matrix3X& position) {
    ExactOverlap{}.build(b.grid, position, b.radius, weights);
    voidage_field(b.grid, weights, b.volume, eps);
    const Index cells = b.grid.cell_count();
    rho = ArrayX::Constant(cells, 1.13);
    u = Matrix3X::Zero(3, cells);
    grad_p = Matrix3X::Zero(3, cells);
    u.row(1).setConstant(0.02);
    grad_p.row(1).setConstant(-5890.0);
  }
  coupling::GasAtCells at_cells(const Bed& b) const { return {&eps, &rho, &u, &grad_p, 1.8e-5, b.grid.cell_volume()}; }
};

void BM_InterphaseForces_Beetstra(benchmark::State& state) {
  const Bed& b = bed();
  const GasOnBed bed_gas(b, b.position);
  const TransferWeights& w = bed_gas.weights;
  const coupling::GasAtCells gas = bed_gas.at_cells(b);
  const Index cells = b.grid.cell_count(), n = b.radius.size();
  const Matrix3X v = Matrix3X::Zero(3, n);
  Matrix3X f(3, n), cell_f(3, cells);
  const coupling::InterphaseForces<drag::Beetstra> kernel;
  for (auto _ : state) {
    f.setZero();
    cell_f.setZero();
    kernel.apply(w, gas, v, b.radius, f, cell_f);
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}

// The held-coefficient pass (CoupledScene between drag-law evaluations): the gather of u and
// grad p, the forces and the reaction scatter, with the scatter's index kept (as between two
// voidage updates). Argument: OpenMP threads.
void BM_InterphaseForces_Held(benchmark::State& state) {
  const Bed& b = bed();
  // The particles in the DEM's order (sorted along y, then x, in 0.18 mm layers, like its cell
  // sort), so that a cell's particles are near one another in memory, as in CoupledScene.
  const Index n = b.radius.size();
  std::vector<Index> order(static_cast<std::size_t>(n));
  for (Index p = 0; p < n; ++p) order[static_cast<std::size_t>(p)] = p;
  auto layer = [&](Index p, int a) { return std::floor(b.position(a, p) / 0.18e-3); };
  std::sort(order.begin(), order.end(), [&](Index p, Index q) {
    return std::make_tuple(layer(p, 1), layer(p, 2), b.position(0, p)) < std::make_tuple(layer(q, 1), layer(q, 2), b.position(0, q));
  });
  Matrix3X position(3, n);
  for (Index p = 0; p < n; ++p) position.col(p) = b.position.col(order[static_cast<std::size_t>(p)]);
  const GasOnBed bed_gas(b, position);
  const TransferWeights& w = bed_gas.weights;
  const coupling::GasAtCells gas = bed_gas.at_cells(b);
  const Index cells = b.grid.cell_count();
  const Matrix3X v = Matrix3X::Zero(3, n);
  Matrix3X f = Matrix3X::Zero(3, n), cell_f = Matrix3X::Zero(3, cells);
  const coupling::InterphaseForces<drag::Beetstra> kernel;
  const int threads = static_cast<int>(state.range(0));
  kernel.apply(w, gas, v, b.radius, f, cell_f, nullptr, threads);
  for (auto _ : state) {
    kernel.apply_held(w, gas, v, b.radius, f, cell_f, threads);
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}

}  // namespace

BENCHMARK(BM_Exact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Exact_ScalarPath)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Exact_NoInsideShortcut)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Exact_CutDepth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Exact_GeneralPath)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Exact_NoFastPaths)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Divided_2x8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Divided_3x10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Divided_4x16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Divided_3x10_NoInsideShortcut)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Centroid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoidageField)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InterphaseForces_Beetstra)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InterphaseForces_Held)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
