// DEM throughput on the paper's dense settled bed (Table 1 material, box 5.4 mm x h x 1.25 mm,
// walls, dt 3.25e-7 s, Hertz + Mindlin + Tsuji damping, AB3). Prints figures and a final JSON
// line. The settled bed is cached (--state) so repeated runs and the LIGGGHTS race
// (bench/peers) start from the same state.
#include <fluidbed/io/options.hpp>
#include <fluidbed/io/particle_state_file.hpp>
#include <fluidbed/scene/bed_builder.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace fluidbed;

namespace {

template <class Recipe>
int run(const particles::ParticleStore& store, const search::Domain& domain, const io::Options& opt) {
  particles::MaterialTable table;
  table.add(particles::paper_material());
  typename scene::DemEngine<Recipe>::Params params;
  params.dt = opt.real("dt");
  if (opt.real("skin") > 0) params.skin = opt.real("skin");
  scene::DemEngine<Recipe> engine(store, table, domain, params);
  const long long warmup = opt.integer("warmup"), steps = opt.integer("steps");
  for (long long s = 0; s < warmup; ++s) engine.step();
  const auto t0 = std::chrono::steady_clock::now();
  const Index rebuilds0 = engine.list_rebuilds();
  for (long long s = 0; s < steps; ++s) engine.step();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = double(store.size()) * double(steps) / seconds;
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  const double contacts = double(engine.contact_count()) / double(store.size());
  std::printf("particles %lld, steps %lld, %.3f s, %.3e particle-steps/s, %.2f contacts/particle, %lld rebuilds, "
              "%lld candidate pairs/particle\n",
              (long long)store.size(), steps, seconds, rate, contacts, (long long)(engine.list_rebuilds() - rebuilds0),
              (long long)(engine.broad_phase().pair_count() / std::max<Index>(1, store.size())));
  std::printf("{\"bench\": \"dem_throughput\", \"recipe\": \"%s\", \"particles\": %lld, \"steps\": %lld, \"threads\": %d, "
              "\"wall_seconds\": %.6f, \"particle_steps_per_second\": %.6e, \"contacts_per_particle\": %.4f}\n",
              opt.string("recipe").c_str(), (long long)store.size(), steps, threads, seconds, rate, contacts);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  io::Options opt("bench_dem_throughput", "DEM throughput on a dense settled bed of the paper's particles.");
  opt.add_int("particles", 107800, "particles (when no --input is given)", 1);
  opt.add_string("input", "", "particle state file (x y z radius, '# box' header); empty: build and settle a bed");
  opt.add_string("state", "", "cache file for the settled bed (read if present, else written); empty: no cache");
  opt.add_int("steps", 1000, "timed steps", 1);
  opt.add_int("warmup", 50, "untimed steps first", 0);
  opt.add_int("threads", 1, "OpenMP threads", 1, 256);
  opt.add_real("dt", 3.25e-7, "s", "time step", 1e-12, 1e-3);
  opt.add_real("skin", 0.0, "m", "Verlet skin (0: default 0.4 x smallest radius)", 0.0, 1e-3);
  opt.add_int("seed", 1, "packing seed", 0);
  opt.add_string("recipe", "paper", "contact model", {"paper", "frictionless"});
  try {
    if (!opt.parse(argc, argv)) {
      std::printf("%s", opt.help().c_str());
      return 0;
    }
#ifdef _OPENMP
    omp_set_num_threads(static_cast<int>(opt.integer("threads")));
#endif
    io::ParticleStateFile state;
    std::string source = opt.string("input");
    if (source.empty() && !opt.string("state").empty() && std::ifstream(opt.string("state")).good()) source = opt.string("state");
    if (!source.empty()) {
      state = io::read_particle_state(source);
    } else {
      const Index n = opt.integer("particles");
      scene::BedBuildParams bed;
      const real height = std::max(0.02, 0.1248 * double(n) / 107800.0);
      bed.domain.lower = Vec3::Zero();
      bed.domain.upper = Vec3(5.4e-3, height, 1.25e-3);
      bed.count = n;
      bed.seed = static_cast<std::uint64_t>(opt.integer("seed"));
      io::Progress progress(true, 10.0);
      scene::BedBuildReport report;
      const auto t0 = std::chrono::steady_clock::now();
      particles::ParticleStore settled = scene::build_settled_bed<scene::PaperDemRecipe>(bed, progress, &report);
      std::printf("settled %lld particles in %.1f s wall (%lld steps; accelerated stage %s, rms %.2e m/s; relax %s, rms %.2e m/s)\n",
                  (long long)n, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), report.steps,
                  report.fast.settled ? "at rest" : "NOT at rest", report.fast.rms_speed,
                  report.relax.settled ? "at rest" : "NOT at rest", report.relax.rms_speed);
      state.lower = bed.domain.lower;
      state.upper = bed.domain.upper;
      state.position = settled.position;
      state.radius = settled.radius;
      if (!opt.string("state").empty()) io::write_particle_state(opt.string("state"), state);
    }
    particles::ParticleStore store;
    store.resize(state.radius.size());
    for (Index i = 0; i < store.size(); ++i)
      store.set_sphere(i, state.position.col(i), state.radius(i), particles::paper_material().density);
    search::Domain domain;
    domain.lower = state.lower;
    domain.upper = state.upper;
    if (opt.string("recipe") == "paper") return run<scene::PaperDemRecipe>(store, domain, opt);
    return run<scene::FrictionlessDemRecipe>(store, domain, opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_throughput: %s\n", e.what());
    return 2;
  }
}
