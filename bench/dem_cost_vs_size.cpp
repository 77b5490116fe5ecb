// DEM cost per particle-step against bed size (issue 6: flat within 15 % from 10^4 to 4.3e5
// particles), measured in one process: one engine per bed (the paper recipe and parameters of
// bench_dem_throughput), stepped in turn, round after round, each for about --seconds. A VM
// whose speed drifts by tens of percent over minutes then moves all beds of a round together,
// and each round's ratio (largest bed's cost over the first bed's) is a fair sample; separate
// processes minutes apart were not (docs/performance.md, "Session 11"). While one engine steps,
// the others' arrays leave the caches: a bed that fits the cache re-warms it in its first step,
// well under 1 % of a round's steps. Prints ns per particle-step per bed and round, medians,
// the ratios, and a final JSON line; never fails on time.
#include <fluidbed/io/options.hpp>
#include <fluidbed/io/particle_state_file.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace fluidbed;

namespace {

using Engine = scene::DemEngine<scene::PaperDemRecipe>;

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::unique_ptr<Engine> engine_for(const std::string& file, const io::Options& opt) {
  const io::ParticleStateFile state = io::read_particle_state(file);
  particles::ParticleStore store;
  store.resize(state.radius.size());
  for (Index i = 0; i < store.size(); ++i)
    store.set_sphere(i, state.position.col(i), state.radius(i), particles::paper_material().density);
  search::Domain domain;
  domain.lower = state.lower;
  domain.upper = state.upper;
  particles::MaterialTable table;
  table.add(particles::paper_material());
  Engine::Params params;
  params.dt = opt.real("dt");
  params.threads = static_cast<int>(opt.integer("threads"));
  params.prefetch_ahead = opt.integer("prefetch_ahead");
  return std::make_unique<Engine>(std::move(store), table, domain, params);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

int main(int argc, char** argv) {
  io::Options opt("bench_dem_cost_vs_size", "DEM cost per particle-step against bed size, the beds stepped in turn.");
  opt.add_string("inputs", "", "comma-separated particle state files (x y z radius, '# box' header), smallest first");
  opt.add_int("rounds", 5, "rounds (each bed stepped once per round)", 1, 1000);
  opt.add_real("seconds", 1.0, "s", "stepping time per bed and round (sets its steps)", 0.01, 600.0);
  opt.add_int("warmup", 20, "untimed steps per bed first (the list build among them)", 1);
  opt.add_int("threads", 1, "OpenMP threads", 1, 256);
  opt.add_real("dt", 3.25e-7, "s", "time step", 1e-12, 1e-3);
  opt.add_int("prefetch_ahead", -1, "pair kernel lookahead in particles (-1: the list's reach, 0: none)", -1);
  try {
    if (!opt.parse(argc, argv)) {
      std::printf("%s", opt.help().c_str());
      return 0;
    }
#ifdef _OPENMP
    omp_set_num_threads(static_cast<int>(opt.integer("threads")));
#endif
    const std::vector<std::string> files = split_list(opt.string("inputs"));
    if (files.size() < 2)
      throw InvalidParameter("inputs (files)", static_cast<double>(files.size()), "at least 2 comma-separated files");
    std::vector<std::unique_ptr<Engine>> engines;
    std::vector<long long> steps;
    for (const std::string& file : files) {
      engines.push_back(engine_for(file, opt));
      Engine& e = *engines.back();
      const auto t0 = std::chrono::steady_clock::now();
      for (long long s = 0; s < opt.integer("warmup"); ++s) e.step();
      // The warm-up's rate (with its list build) sets the round's steps: the beds get about
      // equal time whatever their size.
      const double rate = double(e.particles().size()) * double(opt.integer("warmup")) /
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      steps.push_back(std::max<long long>(1, std::llround(opt.real("seconds") * rate / double(e.particles().size()))));
    }
    const std::size_t beds = engines.size();
    std::vector<std::vector<double>> ns(beds);  // ns per particle-step, per bed and round
    for (long long round = 0; round < opt.integer("rounds"); ++round) {
      for (std::size_t b = 0; b < beds; ++b) {
        Engine& e = *engines[b];
        const auto t0 = std::chrono::steady_clock::now();
        for (long long s = 0; s < steps[b]; ++s) e.step();
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ns[b].push_back(1e9 * seconds / (double(e.particles().size()) * double(steps[b])));
      }
      std::printf("round %lld:", round + 1);
      for (std::size_t b = 0; b < beds; ++b) std::printf(" %.1f", ns[b].back());
      std::printf(" ns per particle-step; largest / first %.3f\n", ns[beds - 1].back() / ns[0].back());
    }
    std::vector<double> ratio_last, ratio_worst;  // per round: largest bed / first; costliest / cheapest
    for (std::size_t r = 0; r < ns[0].size(); ++r) {
      double lo = ns[0][r], hi = ns[0][r];
      for (std::size_t b = 1; b < beds; ++b) {
        lo = std::min(lo, ns[b][r]);
        hi = std::max(hi, ns[b][r]);
      }
      ratio_last.push_back(ns[beds - 1][r] / ns[0][r]);
      ratio_worst.push_back(hi / lo);
    }
    std::printf("threads %d, %lld rounds of about %.2f s per bed\n", engines[0]->threads(), opt.integer("rounds"),
                opt.real("seconds"));
    for (std::size_t b = 0; b < beds; ++b) {
      const auto [lo, hi] = std::minmax_element(ns[b].begin(), ns[b].end());
      std::printf("  %-40s %8lld particles, %6lld steps per round: median %.1f ns per particle-step [%.1f-%.1f], "
                  "%.2f contacts/particle\n",
                  files[b].c_str(), (long long)engines[b]->particles().size(), steps[b], median(ns[b]), *lo, *hi,
                  double(engines[b]->contact_count()) / double(engines[b]->particles().size()));
    }
    const auto [rl, rh] = std::minmax_element(ratio_last.begin(), ratio_last.end());
    std::printf("largest / first bed: median %.3f [%.3f-%.3f] over the rounds; costliest / cheapest bed per round: median "
                "%.3f (the target is flat within 15 %%: at most 1.15)\n",
                median(ratio_last), *rl, *rh, median(ratio_worst));
    std::printf("{\"bench\": \"dem_cost_vs_size\", \"threads\": %d, \"rounds\": %lld, \"particles\": [", engines[0]->threads(),
                opt.integer("rounds"));
    for (std::size_t b = 0; b < beds; ++b)
      std::printf("%s%lld", b ? ", " : "", (long long)engines[b]->particles().size());
    std::printf("], \"median_ns_per_particle_step\": [");
    for (std::size_t b = 0; b < beds; ++b) std::printf("%s%.2f", b ? ", " : "", median(ns[b]));
    std::printf("], \"largest_over_first_median\": %.4f, \"costliest_over_cheapest_median\": %.4f}\n", median(ratio_last),
                median(ratio_worst));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_cost_vs_size: %s\n", e.what());
    return 2;
  }
}
