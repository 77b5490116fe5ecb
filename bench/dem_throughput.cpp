// DEM throughput on the paper's dense settled bed (Table 1 material, box 5.4 mm x h x 1.25 mm,
// walls, dt 3.25e-7 s, Hertz + Mindlin + Tsuji damping, AB3). Prints figures and a final JSON
// line. The settled bed is cached (--state) so repeated runs and the LIGGGHTS race
// (bench/peers) start from the same state. Besides wall time it reports the process CPU time
// of the timed steps (all threads summed): on a shared, loaded machine the single-thread CPU
// rate is the stable figure (docs/performance.md). --relax settles an --input bed (e.g. stacked
// copies of a smaller settled bed) with the bed builder's 1 g low-restitution stage first;
// --output writes the final state (to compare two builds' trajectories). --compare_history 1
// times the history stored as double against float, interleaved in one process; --compare_ring 1
// the same for the AB3 rings of past rates; --compare_prefetch 1 the pair kernel's lookahead
// prefetch against none.
#include <fluidbed/io/options.hpp>
#include <fluidbed/io/particle_state_file.hpp>
#include <fluidbed/scene/bed_builder.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <fluidbed/scene/settle.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace fluidbed;

namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// A field of /proc/self/status in KiB ("VmRSS", "VmHWM": the peak), 0 where unavailable.
long status_kib(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.compare(0, key.size(), key) == 0) return std::atol(line.c_str() + key.size());
  return 0;
}

template <class Recipe>
int run(particles::ParticleStore input, const search::Domain& domain, const io::Options& opt) {
  particles::MaterialTable table;
  table.add(particles::paper_material());
  typename scene::DemEngine<Recipe>::Params params;
  params.dt = opt.real("dt");
  if (opt.real("skin") > 0) params.skin = opt.real("skin");
  params.sort_every_rebuilds = static_cast<int>(opt.integer("sort_every"));
  params.threads = static_cast<int>(opt.integer("threads"));
  params.chunks_per_thread = static_cast<int>(opt.integer("chunks_per_thread"));
  params.return_memory_on_rebuild = opt.integer("return_memory") == 1;
  params.prefetch_ahead = opt.integer("prefetch_ahead");
  const std::string kernel = opt.string("pair_kernel");
  params.pair_kernel = kernel == "blocked"       ? scene::PairKernel::blocked
                       : kernel == "single_pass" ? scene::PairKernel::single_pass
                                                 : scene::PairKernel::automatic;
  // The engine takes the store over: peak memory (/usr/bin/time -v) is then the engine's own.
  scene::DemEngine<Recipe> engine(std::move(input), table, domain, params);
  const particles::ParticleStore& store = engine.particles();
  const long long warmup = opt.integer("warmup"), steps = opt.integer("steps");
  const long rss_built = status_kib("VmRSS"), peak_built = status_kib("VmHWM");
  const long long rebuild_every = opt.integer("rebuild_every");
  // --phases 1: DemEngine::step() as its three phases, each timed: begin (the skin check, a list
  // rebuild when due, the force reset), the contact forces, finish (the integrator, the wrap).
  using Clock = std::chrono::steady_clock;
  double phase_seconds[3] = {0.0, 0.0, 0.0};
  bool timing = false;
  const bool phases = opt.integer("phases") == 1;
  auto step = [&](long long s) {
    if (rebuild_every > 0 && s > 0 && s % rebuild_every == 0) engine.invalidate_lists();
    if (!phases) {
      engine.step();
      return;
    }
    const auto a = Clock::now();
    engine.begin_step();
    const auto b = Clock::now();
    engine.compute_contact_forces();
    const auto c = Clock::now();
    engine.finish_step();
    if (timing) {
      phase_seconds[0] += std::chrono::duration<double>(b - a).count();
      phase_seconds[1] += std::chrono::duration<double>(c - b).count();
      phase_seconds[2] += std::chrono::duration<double>(Clock::now() - c).count();
    }
  };
  if (warmup > 0) step(0);  // the first list build
  const long rss_first = status_kib("VmRSS"), peak_first = status_kib("VmHWM");
  for (long long s = 1; s < warmup; ++s) step(s);
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  const Index rebuilds0 = engine.list_rebuilds();
  timing = true;
  for (long long s = 0; s < steps; ++s) step(warmup + s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_seconds = process_cpu_seconds() - cpu0;
  const double rate = double(store.size()) * double(steps) / seconds;
  const double cpu_rate = double(store.size()) * double(steps) / cpu_seconds;
  const int threads = engine.threads();
  const double contacts = double(engine.contact_count()) / double(store.size());
  const double pair_contacts = double(engine.pair_contact_count()) / double(store.size());
  std::printf("particles %lld, steps %lld, threads %d, %.3f s wall, %.3f s CPU, %.3e particle-steps/s wall, %.3e per CPU "
              "second, %.2f contacts/particle (%.2f pairs/particle), %lld rebuilds, %.2f candidate pairs/particle, "
              "%lld seam rows (pairs across a thread chunk boundary, run after the chunks)\n",
              (long long)store.size(), steps, threads, seconds, cpu_seconds, rate, cpu_rate, contacts, pair_contacts,
              (long long)(engine.list_rebuilds() - rebuilds0),
              double(engine.broad_phase().pair_count()) / double(std::max<Index>(1, store.size())),
              (long long)engine.seam_rows());
  if (phases)
    std::printf("phases [ms per step]: begin (skin check, rebuilds, force reset) %.3f, contact forces %.3f, finish "
                "(integrator, wrap) %.3f\n",
                1e3 * phase_seconds[0] / double(steps), 1e3 * phase_seconds[1] / double(steps),
                1e3 * phase_seconds[2] / double(steps));
  const long rss_end = status_kib("VmRSS"), peak_end = status_kib("VmHWM");
  std::printf("memory [KiB]: after construction RSS %ld (peak %ld), after the warm-up's first step %ld (peak %ld), at the end %ld "
              "(peak %ld, %.0f B/particle)\n",
              rss_built, peak_built, rss_first, peak_first, rss_end, peak_end,
              1024.0 * double(peak_end) / double(std::max<Index>(1, store.size())));
  if (!opt.string("output").empty()) {
    io::ParticleStateFile out;
    out.lower = domain.lower;
    out.upper = domain.upper;
    out.position = engine.particles().position;
    out.radius = engine.particles().radius;
    io::write_particle_state(opt.string("output"), out);
  }
  std::printf("{\"bench\": \"dem_throughput\", \"recipe\": \"%s\", \"particles\": %lld, \"steps\": %lld, \"threads\": %d, "
              "\"wall_seconds\": %.6f, \"particle_steps_per_second\": %.6e, \"cpu_seconds\": %.6f, "
              "\"particle_steps_per_cpu_second\": %.6e, \"contacts_per_particle\": %.4f, \"pair_contacts_per_particle\": %.4f, "
              "\"peak_rss_kib\": %ld}\n",
              opt.string("recipe").c_str(), (long long)store.size(), steps, threads, seconds, rate, cpu_seconds, cpu_rate,
              contacts, pair_contacts, peak_end);
  return 0;
}

// Engines a and b: `warmup` untimed steps each, then `steps` each in alternating blocks of
// `block`; seconds[0] and seconds[1] accumulate their stepping times.
template <class A, class B>
void step_alternating(A& a, B& b, long long warmup, long long steps, long long block, double seconds[2]) {
  for (long long s = 0; s < warmup; ++s) {
    a.step();
    b.step();
  }
  for (long long done = 0; done < steps; done += block) {
    const long long count = std::min(block, steps - done);
    for (int which = 0; which < 2; ++which) {
      const auto t0 = std::chrono::steady_clock::now();
      for (long long s = 0; s < count; ++s) which == 0 ? a.step() : b.step();
      seconds[which] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
}

// Two variants of the paper's recipe that differ in one storage type (A: double, B: float),
// stepped in alternating blocks of `block` steps in one process, so that both see the same
// machine state (this VM's speed drifts by tens of percent over minutes). Prints both rates and
// their ratio, and how far the two runs' velocities drifted apart (a dense bed is chaotic: the
// difference grows with the steps; tests/physics/float_storage_test.cpp
// bound it on single impacts). `what` names the stored quantity ("history": the tangential
// history; "ring": the AB3 rings of past rates).
template <class RecipeA, class RecipeB>
int compare_precision(const particles::ParticleStore& input, const search::Domain& domain, const io::Options& opt,
                      const std::string& what) {
  particles::MaterialTable table;
  table.add(particles::paper_material());
  using Double = scene::DemEngine<RecipeA>;
  using Float = scene::DemEngine<RecipeB>;
  typename Double::Params params;
  params.dt = opt.real("dt");
  if (opt.real("skin") > 0) params.skin = opt.real("skin");
  params.sort_every_rebuilds = static_cast<int>(opt.integer("sort_every"));
  params.threads = static_cast<int>(opt.integer("threads"));
  params.chunks_per_thread = static_cast<int>(opt.integer("chunks_per_thread"));
  typename Float::Params float_params;
  float_params.dt = params.dt;
  float_params.skin = params.skin;
  float_params.sort_every_rebuilds = params.sort_every_rebuilds;
  float_params.threads = params.threads;
  float_params.chunks_per_thread = params.chunks_per_thread;
  Double exact(input, table, domain, params);
  Float rounded(input, table, domain, float_params);
  const long long warmup = opt.integer("warmup"), steps = opt.integer("steps"), block = opt.integer("block");
  double seconds[2] = {0.0, 0.0};
  step_alternating(exact, rounded, warmup, steps, block, seconds);
  const double n = double(input.size());
  const double rate_double = n * double(steps) / seconds[0], rate_float = n * double(steps) / seconds[1];
  // Velocities by particle id (the engines reorder their stores).
  Matrix3X v_double(3, input.size()), v_float(3, input.size());
  for (Index i = 0; i < input.size(); ++i) {
    v_double.col(exact.particles().id[static_cast<std::size_t>(i)]) = exact.particles().velocity.col(i);
    v_float.col(rounded.particles().id[static_cast<std::size_t>(i)]) = rounded.particles().velocity.col(i);
  }
  const double drift = (v_float - v_double).norm() / std::max(1e-300, v_double.norm());
  std::printf("%s double %.3e, float %.3e particle-steps/s (float/double %.3f), %lld steps in blocks of %lld after %lld; "
              "relative velocity difference after %lld steps: %.2e\n",
              what.c_str(), rate_double, rate_float, rate_float / rate_double, steps, block, warmup, warmup + steps, drift);
  std::printf("{\"bench\": \"dem_%s_precision\", \"particles\": %lld, \"steps\": %lld, \"threads\": %d, "
              "\"double_particle_steps_per_second\": %.6e, \"float_particle_steps_per_second\": %.6e, \"float_over_double\": %.4f, "
              "\"relative_velocity_difference\": %.3e}\n",
              what.c_str(), (long long)input.size(), steps, exact.threads(), rate_double, rate_float, rate_float / rate_double,
              drift);
  return 0;
}

// The paper recipe without and with the pair kernel's lookahead prefetch (Params::prefetch_ahead
// 0 against --prefetch_ahead), stepped in alternating blocks in one process as
// compare_precision. The prefetch changes no value: the two runs must stay bit-identical, which
// is checked and printed.
int compare_prefetch(const particles::ParticleStore& input, const search::Domain& domain, const io::Options& opt) {
  particles::MaterialTable table;
  table.add(particles::paper_material());
  using Engine = scene::DemEngine<scene::PaperDemRecipe>;
  Engine::Params params;
  params.dt = opt.real("dt");
  if (opt.real("skin") > 0) params.skin = opt.real("skin");
  params.sort_every_rebuilds = static_cast<int>(opt.integer("sort_every"));
  params.threads = static_cast<int>(opt.integer("threads"));
  params.chunks_per_thread = static_cast<int>(opt.integer("chunks_per_thread"));
  params.prefetch_ahead = 0;
  Engine plain(input, table, domain, params);
  params.prefetch_ahead = opt.integer("prefetch_ahead");
  Engine ahead(input, table, domain, params);
  const long long warmup = opt.integer("warmup"), steps = opt.integer("steps"), block = opt.integer("block");
  double seconds[2] = {0.0, 0.0};
  step_alternating(plain, ahead, warmup, steps, block, seconds);
  const bool same = plain.particles().position == ahead.particles().position &&
                    plain.particles().velocity == ahead.particles().velocity &&
                    plain.particles().angular_velocity == ahead.particles().angular_velocity;
  const double n = double(input.size());
  const double rate_plain = n * double(steps) / seconds[0], rate_ahead = n * double(steps) / seconds[1];
  std::printf("prefetch none %.3e, ahead %.3e particle-steps/s (ahead/none %.3f), %lld steps in blocks of %lld after %lld; "
              "states %s\n",
              rate_plain, rate_ahead, rate_ahead / rate_plain, steps, block, warmup,
              same ? "bit-identical" : "DIFFER (a bug: the prefetch must not change values)");
  std::printf("{\"bench\": \"dem_prefetch\", \"particles\": %lld, \"steps\": %lld, \"threads\": %d, "
              "\"none_particle_steps_per_second\": %.6e, \"ahead_particle_steps_per_second\": %.6e, \"ahead_over_none\": %.4f, "
              "\"bit_identical\": %s}\n",
              (long long)input.size(), steps, plain.threads(), rate_plain, rate_ahead, rate_ahead / rate_plain,
              same ? "true" : "false");
  return same ? 0 : 1;
}

// The bed builder's second stage (1 g, restitution 0.3) on a given bed, e.g. copies of a settled
// bed stacked into a taller box, which first fall onto each other and must come to rest.
void relax_bed(io::ParticleStateFile& state, const std::string& cache) {
  scene::BedBuildParams bed;
  particles::ParticleStore store;
  store.resize(state.radius.size());
  for (Index i = 0; i < store.size(); ++i) store.set_sphere(i, state.position.col(i), state.radius(i), bed.material.density);
  particles::Material lossy = bed.material;
  lossy.restitution = bed.restitution;
  particles::MaterialTable table;
  table.add(lossy);
  search::Domain domain;
  domain.lower = state.lower;
  domain.upper = state.upper;
  scene::DemEngine<scene::PaperDemRecipe>::Params params;
  params.dt = bed.dt;
#ifdef _OPENMP
  params.threads = omp_get_max_threads();
#endif
  scene::DemEngine<scene::PaperDemRecipe> engine(store, table, domain, params);
  io::Progress progress(true, 10.0);
  const scene::SettleResult r = scene::settle(engine, bed.relax, progress, "relax (1 g)");
  std::printf("relaxed %lld particles: %lld steps, %s, rms speed %.2e m/s\n", (long long)store.size(), r.steps,
              r.settled ? "at rest" : "NOT at rest", r.rms_speed);
  state.position = engine.particles().position;
  if (!cache.empty()) io::write_particle_state(cache, state);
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
  opt.add_int("chunks_per_thread", 2, "the pair loop's chunks per thread (DemEngine::Params)", 1, 64);
  opt.add_real("dt", 3.25e-7, "s", "time step", 1e-12, 1e-3);
  opt.add_real("skin", 0.0, "m", "Verlet skin (0: default 0.4 x smallest radius)", 0.0, 1e-3);
  opt.add_int("seed", 1, "packing seed", 0);
  opt.add_int("sort_every", 10, "reorder particles by cell every k list rebuilds (0: never)", 0);
  opt.add_string("output", "", "write the final particle state here (empty: no)");
  opt.add_int("return_memory", 0, "malloc_trim at each list rebuild (1: lower peak memory, slower rebuilds)", 0, 1);
  opt.add_int("rebuild_every", 0, "force a list rebuild every k steps (0: only when the skin rule asks)", 0);
  opt.add_int("relax", 0, "settle an --input bed first (1 g, builder's low restitution; 0: no), then cache it in --state", 0, 1);
  opt.add_string("recipe", "paper",
                 "contact model (paper: history and AB3 rings stored as float; paper_double_history, paper_double_ring: "
                 "that one as double)",
                 {"paper", "paper_double_history", "paper_double_ring", "frictionless"});
  opt.add_int("compare_history", 0, "1: time the paper recipe with the history stored as double and as float, alternating", 0, 1);
  opt.add_int("compare_ring", 0, "1: time the paper recipe with the AB3 rings stored as double and as float, alternating", 0, 1);
  opt.add_int("compare_prefetch", 0, "1: time the pair kernel without and with --prefetch_ahead, alternating", 0, 1);
  opt.add_int("block", 20, "steps per block of --compare_history / --compare_ring / --compare_prefetch", 1);
  opt.add_int("prefetch_ahead", -1, "pair kernel lookahead in particles (-1: the list's reach, 0: none)", -1);
  opt.add_int("phases", 0, "1: time the step's phases apart (begin_step, contact forces, finish_step)", 0, 1);
  opt.add_string("pair_kernel", "automatic", "pair-force kernel (automatic: blocked under -fno-math-errno)",
                 {"automatic", "single_pass", "blocked"});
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
      if (opt.integer("relax") == 1 && source == opt.string("input")) relax_bed(state, opt.string("state"));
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
    state = io::ParticleStateFile{};
    if (opt.integer("compare_history") == 1)
      return compare_precision<scene::PaperDemRecipeDoubleHistory, scene::WithHistoryReal<scene::PaperDemRecipe, float>>(
          store, domain, opt, "history");
    if (opt.integer("compare_prefetch") == 1) return compare_prefetch(store, domain, opt);
    if (opt.integer("compare_ring") == 1)
      return compare_precision<scene::PaperDemRecipeDoubleRing,
                               scene::WithMotion<scene::PaperDemRecipe, integrate::AB3FloatRingMotion>>(store, domain, opt,
                                                                                                        "ring");
    if (opt.string("recipe") == "paper") return run<scene::PaperDemRecipe>(std::move(store), domain, opt);
    if (opt.string("recipe") == "paper_double_history")
      return run<scene::PaperDemRecipeDoubleHistory>(std::move(store), domain, opt);
    if (opt.string("recipe") == "paper_double_ring") return run<scene::PaperDemRecipeDoubleRing>(std::move(store), domain, opt);
    return run<scene::FrictionlessDemRecipe>(std::move(store), domain, opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_throughput: %s\n", e.what());
    return 2;
  }
}
