// The coupled CFD-DEM step at the paper's case-1 size (107,800 particles, 12 x 208 cells of
// 0.45 x 0.6 x 1.25 mm, Beetstra drag, exact-overlap voidage, inlet at 1.1 U_mf), broken down
// into its parts with CoupledScene's optional timer (wall time; --wall_parts 0: process CPU time,
// std::clock, all threads): DEM pre-force phase (with and without a
// neighbour-list rebuild), voidage weights, gas rates at t_n, contacts, drag + pressure forces,
// gas sub-steps, particle integration; and the same particles DEM-only for the coupled/DEM ratio,
// the two timed in alternating blocks of steps (--block) so that both see the VM's drift.
// Two beds (--bed):
//  - fluidized (the one the study steps): the quick sound-wave column (case 1's height, one cell
//    wide, periodic sides, --particles / 12 particles) settled, expanded and fluidized at 1.1 U_mf
//    by SoundWaveBed as the driver does (~3 min on 2 cores), then tiled 12 times across case 1's
//    width; copies crossing the two side walls are dropped (~3 % of them). The gas carries the
//    bed: few particles touch (~0.05 contacts per particle), and the DEM step is mostly the
//    list's distance tests;
//  - stacked: copies of a smaller settled bed (--input, e.g. the 10^4 bed of docs/performance.md)
//    stacked upwards until --particles are placed (a gap of one diameter between copies), or
//    without --input the bed builder settles --particles from scratch (small runs only: 1.1e5
//    from scratch takes ~2 h). Such a bed is still settling and rebuilds its lists every few
//    steps, which inflates the DEM step.
// --fused 0 runs the drag + pressure force pass as a pass of its own (CoupledScene::Params::
// fused_force_pass), not inside the particle integration, so that the parts time it apart.
// The parts also give the ratio without rebuilds and at a chosen rebuild interval. The bed is
// cached in --state (read if present, whichever --bed). Prints figures and a final JSON line;
// never fails on time.
#include <fluidbed/io/options.hpp>
#include <fluidbed/io/particle_state_file.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace fluidbed;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// Copies of `bed` stacked along y (each raised by its height + one diameter) until n particles.
io::ParticleStateFile stack_beds(const io::ParticleStateFile& bed, Index n, const Vec3& upper) {
  real top = 0.0, d_max = 0.0;
  for (Index i = 0; i < bed.radius.size(); ++i) {
    top = std::max(top, bed.position(1, i) + bed.radius(i));
    d_max = std::max(d_max, 2.0 * bed.radius(i));
  }
  const real lift = top - bed.lower[1] + d_max;
  std::vector<Index> order(static_cast<std::size_t>(bed.radius.size()));
  std::iota(order.begin(), order.end(), Index(0));
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return bed.position(1, a) < bed.position(1, b); });
  io::ParticleStateFile out;
  out.lower = bed.lower;
  out.upper = upper;
  out.position.resize(3, n);
  out.radius.resize(n);
  for (Index k = 0; k < n; ++k) {
    const Index copy = k / bed.radius.size(), i = order[static_cast<std::size_t>(k % bed.radius.size())];
    out.position.col(k) = bed.position.col(i) + Vec3(0.0, real(copy) * lift, 0.0);
    out.radius(k) = bed.radius(i);
    if (out.position(1, k) + out.radius(k) > upper[1])
      throw InvalidParameter("particles", double(n), "few enough that the stacked copies fit the domain height");
  }
  return out;
}

// The quick column settled, expanded and fluidized (SoundWaveBed, as the driver does), tiled
// `wide.cells_x` times along x into the walled box of `wide`; copies crossing a side wall dropped.
io::ParticleStateFile fluidized_columns(const scene::SoundWaveConfig& wide, Index column_particles) {
  scene::SoundWaveConfig c = scene::SoundWaveConfig::for_case("quick");
  c.particles = column_particles;
  c.cells_y = wide.cells_y;
  c.threads = wide.threads;
  const scene::SoundWaveBed<> column(c);
  io::Progress progress(true, 10.0);
  auto bed = column.make_scene(column.expand(column.settle(progress)));
  column.fluidize(*bed, progress);
  const particles::ParticleStore& p = bed->particles();
  const real width = real(c.cells_x) * c.cell_dx, outer = real(wide.cells_x) * wide.cell_dx;
  std::vector<Vec3> x;
  std::vector<real> r;
  for (Index copy = 0; copy < wide.cells_x; ++copy)
    for (Index i = 0; i < p.size(); ++i) {
      const Vec3 at = p.position.col(i) + Vec3(real(copy) * width, 0.0, 0.0);
      if (at[0] - p.radius(i) < 0.0 || at[0] + p.radius(i) > outer) continue;  // across a side wall
      x.push_back(at);
      r.push_back(p.radius(i));
    }
  io::ParticleStateFile out;
  out.lower = Vec3::Zero();
  out.upper = wide.domain_upper();
  out.position.resize(3, static_cast<Index>(r.size()));
  out.radius.resize(static_cast<Index>(r.size()));
  for (std::size_t k = 0; k < r.size(); ++k) {
    out.position.col(static_cast<Index>(k)) = x[k];
    out.radius(static_cast<Index>(k)) = r[k];
  }
  return out;
}

// SoundWaveBed::make_scene with voidage_every set and the inlet at its target from the start.
std::unique_ptr<scene::SoundWaveBed<>::Scene> make_scene(const scene::SoundWaveBed<>& study, const particles::ParticleStore& store,
                                                         long long voidage_every, long long drag_every, bool fused,
                                                         int chunks_per_thread) {
  using Scene = scene::SoundWaveBed<>::Scene;
  const scene::SoundWaveConfig& config = study.config();
  particles::MaterialTable table;
  table.add(config.material);
  Scene::Params params;
  params.dem.dt = config.dt;
  params.dem.threads = config.threads;
  params.dem.chunks_per_thread = chunks_per_thread;
  params.gas.eos.temperature = config.temperature;
  params.gas.eos.gas_constant = config.gas_constant;
  params.gas.viscosity.viscosity = config.viscosity;
  params.viscosity = config.viscosity;
  params.voidage_every = static_cast<int>(voidage_every);
  params.drag_every = static_cast<int>(drag_every);
  params.fused_force_pass = fused;
  fluid::Boundaries bc;
  if (config.periodic_x)
    bc.set_axis(0, fluid::Periodic{});
  else
    bc.set_axis(0, fluid::FreeSlipWall{});
  fluid::MassFlowInlet::Params inlet;
  inlet.target_superficial_velocity = config.inlet_velocity();
  inlet.ramp_rate = config.inlet_velocity() / config.ramp_time;
  inlet.initial_superficial_velocity = config.inlet_velocity();
  bc.set(fluid::Face::y_lower, fluid::MassFlowInlet(inlet));
  fluid::RiemannOutlet::Params outlet;
  outlet.ambient_pressure = config.ambient_pressure();
  outlet.far_field_velocity = config.inlet_velocity();
  bc.set(fluid::Face::y_upper, fluid::RiemannOutlet(outlet));
  auto s = std::make_unique<Scene>(store, table, study.domain(), study.grid(), bc, params);
  s->gas().set_hydrostatic(config.ambient_pressure(), Vec3(0.0, study.domain().upper[1], 0.0));
  return s;
}

struct Part {
  const char* name;
  double seconds;
};

}  // namespace

int main(int argc, char** argv) {
  io::Options opt("bench_coupled_step", "CPU-time breakdown of the coupled CFD-DEM step at the paper's case-1 size.");
  opt.add_int("particles", 107800, "particles", 1);
  opt.add_int("cells_y", 0, "gas cell rows (0: 208 x particles / 107800, at least 20)", 0, 100000);
  opt.add_string("state", "", "cache file for the bed (read if present, else written); empty: no cache");
  opt.add_string("bed", "fluidized", "the bed when there is no --state: the quick column fluidized and tiled across case 1, "
                 "or a stacked settled bed (--input)", {"fluidized", "stacked"});
  opt.add_string("input", "", "--bed stacked: a settled bed to stack upwards (empty: settle from scratch)");
  opt.add_int("steps", 100, "timed steps", 1);
  opt.add_int("warmup", 20, "untimed coupled steps first (gas on)", 0);
  opt.add_int("threads", 1, "OpenMP threads (DEM force loops, interphase forces)", 1, 256);
  opt.add_int("chunks_per_thread", 2, "the DEM pair loop's chunks per thread (DemEngine::Params)", 1, 64);
  opt.add_int("voidage_every", 1, "rebuild transfer weights every k steps", 1, 1000);
  opt.add_int("drag_every", 1, "evaluate the drag law every k steps (between: drag coefficients held)", 1, 1000);
  opt.add_int("block", 20, "steps per timed block; DEM-only and coupled blocks alternate", 1);
  opt.add_int("rebuild_every", 50, "force a neighbour-list rebuild every k timed steps (0: only when needed)", 0);
  opt.add_int("wall_parts", 1, "time the parts in wall time (1) or in process CPU time (0)", 0, 1);
  opt.add_int("fused", 1, "the force pass inside the particle advance (1) or a pass of its own (0)", 0, 1);
  try {
    if (!opt.parse(argc, argv)) {
      std::printf("%s", opt.help().c_str());
      return 0;
    }
#ifdef _OPENMP
    omp_set_num_threads(static_cast<int>(opt.integer("threads")));
#endif
    Index n = opt.integer("particles");
    const bool fluidized = opt.string("bed") == "fluidized";
    if (fluidized && !opt.string("input").empty())
      throw InvalidParameter("--input '" + opt.string("input") + "'", 0.0, "given with --bed stacked only (the fluidized bed is built)");
    scene::SoundWaveConfig config = scene::SoundWaveConfig::for_case("1");
    config.particles = n;
    config.threads = static_cast<int>(opt.integer("threads"));
    config.cells_y = opt.integer("cells_y") > 0 ? opt.integer("cells_y") : std::max<Index>(20, (208 * n + 53900) / 107800);
    scene::SoundWaveBed<> study(config);
    const Vec3 upper = config.domain_upper();
    io::ParticleStateFile state;
    const std::string cache = opt.string("state");
    if (!cache.empty() && std::ifstream(cache).good()) {
      state = io::read_particle_state(cache);
      std::printf("bed read from %s\n", cache.c_str());
    } else if (fluidized) {
      state = fluidized_columns(config, n / config.cells_x);
      std::printf("bed: the quick column fluidized, tiled %lld times\n", static_cast<long long>(config.cells_x));
    } else if (!opt.string("input").empty()) {
      state = stack_beds(io::read_particle_state(opt.string("input")), n, upper);
      std::printf("bed stacked from copies of %s\n", opt.string("input").c_str());
    } else {
      io::Progress progress(true, 10.0);
      const particles::ParticleStore settled = study.settle(progress);
      state.lower = Vec3::Zero();
      state.upper = upper;
      state.position = settled.position;
      state.radius = settled.radius;
      std::printf("bed settled from scratch\n");
    }
    if (!cache.empty() && !std::ifstream(cache).good()) io::write_particle_state(cache, state);
    // A fluidized bed keeps the copies that fit between the walls: up to --particles.
    if ((fluidized ? state.radius.size() > n : state.radius.size() != n) || (state.upper - upper).norm() > 1e-9)
      throw InvalidParameter("bed in --state", double(state.radius.size()),
                             std::string(fluidized ? "at most" : "exactly") +
                                 " --particles in the case-1 box 5.4 mm x cells_y x 0.6 mm x 1.25 mm");
    n = state.radius.size();
    particles::ParticleStore store;
    store.resize(n);
    for (Index i = 0; i < n; ++i) store.set_sphere(i, state.position.col(i), state.radius(i), config.material.density);

    const long long steps = opt.integer("steps"), rebuild_every = opt.integer("rebuild_every");

    // DEM only and coupled from the same bed (same recipe, dt and threads), timed in alternating
    // blocks of --block steps: this VM's speed drifts by up to 20 % between minutes, and
    // interleaving makes both see the same drift, so their ratio is steady.
    particles::MaterialTable table;
    table.add(config.material);
    scene::DemEngine<scene::SoundWaveRecipe>::Params dem_params;
    dem_params.dt = config.dt;
    dem_params.threads = static_cast<int>(opt.integer("threads"));
    dem_params.chunks_per_thread = static_cast<int>(opt.integer("chunks_per_thread"));
    scene::DemEngine<scene::SoundWaveRecipe> dem(store, table, study.domain(), dem_params);
    // Coupled: the sound-wave bed's scene, inlet at its target from the start.
    const bool fused = opt.integer("fused") != 0;
    auto scene = make_scene(study, store, opt.integer("voidage_every"), opt.integer("drag_every"), fused,
                            static_cast<int>(opt.integer("chunks_per_thread")));
    for (long long s = 0; s < opt.integer("warmup"); ++s) {
      dem.step();
      scene->step();
    }
    scene::CoupledStepTimes times;
    times.wall_clock = opt.integer("wall_parts") != 0;
    scene->set_timer(&times);
    const Index rebuilds0 = scene->dem().list_rebuilds();
    const long long block = opt.integer("block");
    double dem_only = 0.0, dem_only_wall = 0.0, coupled = 0.0, coupled_wall = 0.0;
    for (long long first = 0; first < steps; first += block) {
      const long long last = std::min(steps, first + block);
      const double d0 = cpu_seconds();
      const auto dw0 = std::chrono::steady_clock::now();
      for (long long s = first; s < last; ++s) {
        if (rebuild_every > 0 && s % rebuild_every == 0) dem.invalidate_lists();
        dem.step();
      }
      dem_only += cpu_seconds() - d0;
      dem_only_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - dw0).count();
      const double c0 = cpu_seconds();
      const auto cw0 = std::chrono::steady_clock::now();
      for (long long s = first; s < last; ++s) {
        if (rebuild_every > 0 && s % rebuild_every == 0) scene->dem().invalidate_lists();
        scene->step();
      }
      coupled += cpu_seconds() - c0;
      coupled_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - cw0).count();
    }
    dem_only /= double(steps);
    dem_only_wall /= double(steps);
    coupled /= double(steps);
    coupled_wall /= double(steps);
    const double dem_contacts = double(dem.contact_count()) / double(n);
    const Index rebuilds = scene->dem().list_rebuilds() - rebuilds0;
    const double contacts = double(scene->dem().contact_count()) / double(n);
    const double dem_part = times.begin + times.begin_rebuild + times.contacts + times.finish;
    const double ms = 1e3 / double(steps);
    const long long plain_steps = steps - rebuilds;
    const double rebuild_cost =
        rebuilds > 0 && plain_steps > 0 ? times.begin_rebuild / double(rebuilds) - times.begin / double(plain_steps) : 0.0;
    const Part parts[] = {{"pre-force phase (no rebuild)", times.begin},
                          {"pre-force phase on rebuild steps", times.begin_rebuild},
                          {"voidage weights + eps", times.voidage},
                          {"gas rates at t_n", times.gas_rates},
                          {"contacts", times.contacts},
                          {fused ? "drag law, gather (before the pass)" : "drag + pressure forces", times.interphase_forces},
                          {"gas sub-steps", times.gas_advance},
                          {fused ? "force pass + particle integration" : "particle integration", times.finish}};
    std::printf("particles %lld, cells %lld x %lld, gas sub-steps %d, voidage every %lld, drag every %lld, %lld steps, %lld list rebuilds, "
                "%.2f contacts/particle (DEM only: %.2f)\n",
                (long long)n, (long long)config.cells_x, (long long)config.cells_y, scene->gas_substeps(),
                opt.integer("voidage_every"), opt.integer("drag_every"), steps, (long long)rebuilds, contacts, dem_contacts);
    for (const Part& p : parts)
      std::printf("  %-34s %8.3f ms/step  %5.1f %%\n", p.name, p.seconds * ms, 100.0 * p.seconds / times.total());
    std::printf("  %-34s %8.3f ms per rebuild\n", "list rebuild (rebuild - plain step)", 1e3 * rebuild_cost);
    std::printf("coupled %.3f ms/step CPU (the parts' %s time: sum %.3f; its DEM parts %.3f, coupling parts %.3f: ratio %.2f), "
                "DEM only %.3f ms/step CPU, ratio %.2f\n",
                1e3 * coupled, times.wall_clock ? "wall" : "CPU", times.total() * ms, dem_part * ms, (times.total() - dem_part) * ms, times.total() / dem_part,
                1e3 * dem_only, coupled / dem_only);
    std::printf("wall (%lld threads): coupled %.3f ms/step, DEM only %.3f ms/step, ratio %.2f\n", opt.integer("threads"),
                1e3 * coupled_wall, 1e3 * dem_only_wall, coupled_wall / dem_only_wall);
    // This bed rebuilds its lists every few steps (it is still settling), which inflates the DEM
    // step; a calmer bed rebuilds far less often. The same parts give the ratio for any interval.
    const double plain_dem = (plain_steps > 0 ? times.begin / double(plain_steps) : 0.0) + (times.contacts + times.finish) / double(steps);
    const double coupling_part = (times.total() - dem_part) / double(steps);
    auto ratio_at = [&](double every) { const double dem_step = plain_dem + (every > 0 ? rebuild_cost / every : 0.0); return (dem_step + coupling_part) / dem_step; };
    if (fused)
      std::printf("(--fused 1: the force pass runs inside the particle integration, which the parts count as DEM, so the "
                  "ratios from the parts below are too low; --fused 0 times it apart)\n");
    std::printf("from the parts (%s): DEM step without a rebuild %.3f ms, coupling %.3f ms/step, rebuild %.3f ms: ratio %.2f without rebuilds, "
                "%.2f with a rebuild every 50 steps, %.2f every 10\n", times.wall_clock ? "wall" : "CPU", 1e3 * plain_dem, 1e3 * coupling_part,
                1e3 * rebuild_cost, ratio_at(0), ratio_at(50), ratio_at(10));
    std::printf("{\"bench\": \"coupled_step\", \"coupled_wall_ms_per_step\": %.4f, \"dem_only_wall_ms_per_step\": %.4f, \"particles\": %lld, \"cells\": %lld, \"gas_substeps\": %d, \"steps\": %lld, "
                "\"rebuilds\": %lld, \"contacts_per_particle\": %.4f, \"coupled_cpu_ms_per_step\": %.4f, "
                "\"dem_only_cpu_ms_per_step\": %.4f, \"ratio\": %.4f, \"ratio_to_own_dem_parts\": %.4f, \"pre_force_ms\": %.4f, \"pre_force_rebuild_ms\": %.4f, "
                "\"rebuild_ms_each\": %.4f, \"voidage_ms\": %.4f, \"gas_rates_ms\": %.4f, \"contacts_ms\": %.4f, "
                "\"interphase_forces_ms\": %.4f, \"gas_substeps_ms\": %.4f, \"integration_ms\": %.4f, \"parts_clock\": \"%s\", \"ratio_without_rebuilds\": %.4f}\n",
                1e3 * coupled_wall, 1e3 * dem_only_wall, (long long)n, (long long)(config.cells_x * config.cells_y),
                scene->gas_substeps(), steps, (long long)rebuilds, contacts, 1e3 * coupled, 1e3 * dem_only, coupled / dem_only, times.total() / dem_part, times.begin * ms, times.begin_rebuild * ms,
                1e3 * rebuild_cost, times.voidage * ms, times.gas_rates * ms, times.contacts * ms, times.interphase_forces * ms,
                times.gas_advance * ms, times.finish * ms, times.wall_clock ? "wall" : "cpu", ratio_at(0));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_coupled_step: %s\n", e.what());
    return 2;
  }
}
