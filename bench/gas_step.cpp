// Cost of one gas step (compute_rates + AB3 advance + boundaries + checks) on the paper's grids
// (12 x 208..520 x 1 interior cells of 0.45 x 0.6 x 1.25 mm) and a 64^3 box, for the scheme
// variants, in thread CPU time and wall time; prints a table and a final JSON line. Never fails
// on time. With --threads T the face sweeps run on T threads (GasSolver::set_threads) on grids of
// at least --min_cells cells (default: GasSolver's threshold): compare the wall times of
// --threads 1 and T (the CPU time is the calling thread's only).
//   usage: bench_gas_step [--seconds S] [--threads T] [--min_cells N]   (S default 0.5, T 1)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fluidbed/fluid/gas_solver.hpp>
#include <random>
#include <string>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {

double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Result {
  std::string name;
  Index cells;
  double seconds_per_step, cell_updates_per_second, wall_seconds_per_step;
};

template <class Gas>
Result time_case(const std::string& name, const Grid& grid, const Boundaries& b, TimeScheme scheme, double seconds,
                 int threads, Index min_cells) {
  typename Gas::Params params;
  params.time_scheme = scheme;
  Gas gas(grid, b, params);
  gas.set_threads(threads, min_cells);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> eps(0.40, 0.45);
  ArrayX e(grid.cell_count());
  for (Index c = 0; c < e.size(); ++c) e[c] = eps(rng);
  gas.set_voidage(e);
  gas.set_hydrostatic(1.0e5, grid.upper());
  const double dt = gas.max_stable_dt(0.8 * gas.cfl_limit());
  for (int n = 0; n < 20; ++n) gas.step(dt);
  // Thread CPU time: the figures stay meaningful on a loaded machine (wall time is printed too).
  long long steps = 0;
  const double cpu0 = thread_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    for (int n = 0; n < 50; ++n) gas.step(dt);
    steps += 50;
    elapsed = thread_seconds() - cpu0;
  } while (elapsed < seconds);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double per_step = elapsed / double(steps);
  std::fprintf(stderr, "  %-48s cpu %.1f us/step, wall %.1f us/step\n", name.c_str(), per_step * 1e6,
               wall / steps * 1e6);
  return {name, grid.cell_count(), per_step, double(grid.cell_count()) / per_step, wall / double(steps)};
}

Grid paper_grid(Index ny) {
  Grid g;
  g.cells = {12, ny, 1};
  g.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  return g;
}
Boundaries bed_boundaries() {
  Boundaries b;
  b.set_axis(0, FreeSlipWall{}).set(Face::y_lower, MassFlowInlet({0.00935, 1.0, 0.0}));
  b.set(Face::y_upper, RelaxedLodiOutlet({1.0e5, 0.25, 0.2}));
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0.5;
  int threads = 1;
  long long min_cells = -1;  // GasSolver's default
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
      if (threads < 1 || threads > 1024) {
        std::fprintf(stderr, "--threads %d: must be in [1, 1024]\n", threads);
        return 2;
      }
    } else if (std::strcmp(argv[i], "--min_cells") == 0 && i + 1 < argc) {
      min_cells = std::atoll(argv[++i]);
      if (min_cells < 0) {
        std::fprintf(stderr, "--min_cells %lld: must be >= 0\n", min_cells);
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: %s [--seconds S] [--threads T] [--min_cells N]\n", argv[0]);
      return 2;
    }
  }
  using Default = GasSolver<Rusanov, Muscl<VanLeer>, NewtonianViscosity>;
  using NoVisc = GasSolver<Rusanov, Muscl<VanLeer>, Inviscid>;
  using Hll2 = GasSolver<Hll, Muscl<VanLeer>, NewtonianViscosity>;
  using Minmod2 = GasSolver<Rusanov, Muscl<Minmod>, NewtonianViscosity>;
  using First = GasSolver<Rusanov, FirstOrder, NewtonianViscosity>;
  const Index cut = min_cells < 0 ? GasSolver<>::default_parallel_cells : Index(min_cells);
  const TimeScheme ab3 = TimeScheme::adams_bashforth3, rk3 = TimeScheme::ssp_rk3;
  std::vector<Result> results;
  const auto bed = bed_boundaries();
  for (Index ny : {208, 312, 416, 520})
    results.push_back(time_case<Default>("paper 12x" + std::to_string(ny) + " rusanov-vanleer-viscous-ab3",
                                         paper_grid(ny), bed, ab3, seconds, threads, cut));
  const Grid case1 = paper_grid(208);
  results.push_back(
      time_case<NoVisc>("paper 12x208 rusanov-vanleer-inviscid-ab3", case1, bed, ab3, seconds, threads, cut));
  results.push_back(time_case<Hll2>("paper 12x208 hll-vanleer-viscous-ab3", case1, bed, ab3, seconds, threads, cut));
  results.push_back(
      time_case<Minmod2>("paper 12x208 rusanov-minmod-viscous-ab3", case1, bed, ab3, seconds, threads, cut));
  results.push_back(time_case<First>("paper 12x208 rusanov-first-viscous-ab3", case1, bed, ab3, seconds, threads, cut));
  results.push_back(
      time_case<Default>("paper 12x208 rusanov-vanleer-viscous-ssprk3", case1, bed, rk3, seconds, threads, cut));
  Grid cube;
  cube.spacing = Vec3(1e-3, 1e-3, 1e-3);
  const auto box = all_faces(FreeSlipWall{});
  for (Index n : {32, 48}) {
    cube.cells = {n, n, n};
    const std::string side = std::to_string(n);
    results.push_back(
        time_case<Default>("cube " + side + "^3 rusanov-vanleer-viscous-ab3", cube, box, ab3, seconds, threads, cut));
  }
  cube.cells = {64, 64, 64};
  results.push_back(time_case<Default>("cube 64^3 rusanov-vanleer-viscous-ab3", cube, box, ab3, seconds, threads, cut));
  results.push_back(time_case<NoVisc>("cube 64^3 rusanov-vanleer-inviscid-ab3", cube, box, ab3, seconds, threads, cut));

  std::printf("threads %d on grids of >= %lld cells\n%-48s %9s %14s %16s %14s\n", threads, static_cast<long long>(cut),
              "case", "cells", "us/step (cpu)", "cell-updates/s", "us/step (wall)");
  for (const auto& r : results)
    std::printf("%-48s %9lld %14.2f %16.4g %14.2f\n", r.name.c_str(), static_cast<long long>(r.cells),
                r.seconds_per_step * 1e6, r.cell_updates_per_second, r.wall_seconds_per_step * 1e6);
  std::printf("{\"bench\":\"gas_step\",\"threads\":%d,\"min_cells\":%lld,\"cases\":[", threads,
              static_cast<long long>(cut));
  for (std::size_t i = 0; i < results.size(); ++i)
    std::printf(
        "%s{\"name\":\"%s\",\"cells\":%lld,\"seconds_per_step\":%.4e,\"cell_updates_per_second\":%.4e,"
        "\"wall_seconds_per_step\":%.4e}",
        i ? "," : "", results[i].name.c_str(), static_cast<long long>(results[i].cells), results[i].seconds_per_step,
        results[i].cell_updates_per_second, results[i].wall_seconds_per_step);
  std::printf("]}\n");
  return 0;
}
