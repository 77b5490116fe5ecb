// sound_wave_bed: the paper's study end to end — settle, fluidize at 1.1 U_mf, lift 1.5 mm and
// drop, record the standing wave, fit eqs. 16-17 and report the speed of sound and damping.
#include "report.hpp"

#include <fluidbed/io/options.hpp>
#include <fluidbed/io/particle_state_file.hpp>
#include <fluidbed/scene/scene_checkpoint.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace fluidbed;

int main(int argc, char** argv) {
  io::Options opt("sound_wave_bed", "Khawaja et al.'s sound-wave study: settle, fluidize, lift and drop, fit the standing wave.");
  opt.add_string("case", "quick", "Table 2 case (1-4) or the quick bed (case 1 height, 1 cell wide, periodic sides)", {"quick", "1", "2", "3", "4"});
  opt.add_int("particles", 0, "override the case's particle count (0: the case's)", 0, 10000000);
  opt.add_int("cells-x", 0, "override the bed width in cells (0: the case's)", 0, 4096);
  opt.add_int("cells-y", 0, "override the domain height in cells (0: the case's)", 0, 65536);
  opt.add_real("diameter", 150e-6, "m", "mean particle diameter", 1e-6, 1e-2);
  opt.add_real("diameter-half-width", 6.25e-6, "m", "half width of the uniform diameter distribution", 0, 5e-3);
  opt.add_real("particle-density", 1000.0, "kg/m^3", "particle density", 1.0, 1e5);
  opt.add_real("young-modulus", 1.2e8, "Pa", "Young's modulus", 1e3, 1e13);
  opt.add_real("poisson-ratio", 0.3, "-", "Poisson ratio", -0.99, 0.49);
  opt.add_real("restitution", 0.986, "-", "coefficient of normal restitution", 1e-3, 1.0);
  opt.add_real("friction", 0.1, "-", "friction coefficient", 0.0, 10.0);
  opt.add_real("gas-density", 1.13, "kg/m^3", "ambient gas density (p = rho R T)", 1e-3, 1e3);
  opt.add_real("temperature", 298.15, "K", "gas temperature", 1.0, 5000.0);
  opt.add_real("viscosity", 1.8e-5, "Pa s", "gas viscosity", 1e-7, 1.0);
  opt.add_real("umf", 0.0085, "m/s", "minimum fluidization velocity U_mf", 1e-5, 100.0);
  opt.add_real("velocity-factor", 1.1, "-", "inlet superficial velocity / U_mf", 0.0, 100.0);
  opt.add_real("ramp-time", 0.004, "s", "inlet ramp duration (eq. 14)", 1e-6, 10.0);
  opt.add_real("fluidize-time", 0.02, "s", "gas-on time before the lift", 1e-6, 100.0);
  opt.add_real("lift", 1.5e-3, "m", "lift of every particle before the drop", 0.0, 0.1);
  opt.add_string("lift-gas", "keep-conserved", "what the gas keeps across the lift: its conserved state (eps rho, eps rho u; "
                 "SPEC 3.1) or its pressure and velocity per cell", {"keep-conserved", "keep-pressure"});
  opt.add_real("record-time", 0.0, "s", "recording time after the release (0: the case's)", 0.0, 100.0);
  opt.add_int("voidage-every", 10, "rebuild the voidage every k steps (1: every step, 1.4x the CPU for < 0.05 % in omega)", 1, 1000);
  opt.add_int("drag-every", 10, "evaluate the drag law every k steps and at voidage updates (between: drag coefficients held; 1: exact, 1.3x the wall time, omega +0.14 %)", 1, 1000);
  opt.add_real("steady-tolerance", 0.01, "-", "fluidized once 1 ms means of the pressure drop change less than this (0: full fluidize-time)", 0.0, 1.0);
  opt.add_real("weight-tolerance", 0.05, "-", "fluidized only once the pressure drop carries at least (1 - this) x the bed's weight", 0.0, 1.0);
  opt.add_int("probe-every", 20, "steps between probe samples", 1, 1000000);
  opt.add_real("dt", 3.25e-7, "s", "time step", 1e-12, 1e-3);
  opt.add_flag("unchecked-dt", "skip the set-up dt guards of the gas-on stages (contact/Rayleigh time, drag relaxation): "
               "for stability experiments; the run-time guards still stop a run that goes unstable");
  opt.add_int("seed", 1, "random seed of the initial placement", 0);
  opt.add_real("settle-gravity-factor", 30.0, "-", "temporary gravity multiplier while settling (SPEC §14)", 1.0, 1000.0);
  opt.add_real("settle-restitution", 0.3, "-", "temporary restitution while settling", 1e-3, 1.0);
  opt.add_flag("no-expand", "fluidize the settled packing as it is (no vertical dilation to the drag law's fluidized voidage)");
  opt.add_int("threads", 2, "OpenMP threads", 1, 256);
  opt.add_int("vtk-every", 0, "steps between VTK snapshots while recording (0: start and end only)", 0);
  opt.add_string("out", "sound_wave_out", "output folder");
  opt.add_string("restart", "", "continue from a settled bed (settled_state.bin: fluidize next) or a fluidized scene "
                 "(fluidized_checkpoint.bin: lift next), bit-identical to the run that wrote it");
  opt.add_flag("quiet", "no progress lines");
  try {
    if (!opt.parse(argc, argv)) {
      std::printf("%s", opt.help().c_str());
      return 0;
    }
    scene::SoundWaveConfig config = scene::SoundWaveConfig::for_case(opt.string("case"));
    if (opt.integer("particles") > 0) config.particles = opt.integer("particles");
    if (opt.integer("cells-x") > 0) config.cells_x = opt.integer("cells-x");
    if (opt.integer("cells-y") > 0) config.cells_y = opt.integer("cells-y");
    if (opt.real("record-time") > 0) config.record_time = opt.real("record-time");
    config.mean_diameter = opt.real("diameter");
    config.diameter_half_width = opt.real("diameter-half-width");
    config.material = particles::Material{opt.real("particle-density"), opt.real("young-modulus"),
                                          opt.real("poisson-ratio"), opt.real("restitution"), opt.real("friction")};
    config.gas_density = opt.real("gas-density");
    config.temperature = opt.real("temperature");
    config.viscosity = opt.real("viscosity");
    config.minimum_fluidization_velocity = opt.real("umf");
    config.velocity_factor = opt.real("velocity-factor");
    config.ramp_time = opt.real("ramp-time");
    config.fluidize_time = opt.real("fluidize-time");
    config.lift = opt.real("lift");
    config.voidage_every = static_cast<int>(opt.integer("voidage-every"));
    config.drag_every = static_cast<int>(opt.integer("drag-every"));
    config.steady_tolerance = opt.real("steady-tolerance");
    config.weight_tolerance = opt.real("weight-tolerance");
    config.lift_gas = opt.string("lift-gas") == "keep-conserved" ? scene::LiftGas::keep_conserved : scene::LiftGas::keep_pressure;
    config.probe_every = static_cast<int>(opt.integer("probe-every"));
    config.dt = opt.real("dt");
    config.seed = static_cast<std::uint64_t>(opt.integer("seed"));
    config.settle_gravity_factor = opt.real("settle-gravity-factor");
    config.settle_restitution = opt.real("settle-restitution");
    config.threads = static_cast<int>(opt.integer("threads"));
    config.check_dt = !opt.flag("unchecked-dt");
    config.expand_to_fluidized = !opt.flag("no-expand");
    config.validate();
#ifdef _OPENMP
    omp_set_num_threads(static_cast<int>(opt.integer("threads")));
#endif
    const std::filesystem::path out = opt.string("out");
    std::filesystem::create_directories(out);
    if (!std::ofstream(out / ".write_test")) throw std::runtime_error("output folder '" + out.string() + "' is not writable");
    std::filesystem::remove(out / ".write_test");

    const auto t0 = std::chrono::steady_clock::now();
    io::Progress progress(!opt.flag("quiet"), 5.0);
    scene::SoundWaveBed<> study(config);
    using Scene = scene::SoundWaveBed<>::Scene;
    const std::string restart = opt.string("restart");
    std::unique_ptr<Scene> scene;
    scene::SoundWaveBed<>::FluidizeResult fluidized;  // filled by the fluidize stage (not on a restart after it)
    bool have_fluidize_stage = false;
    scene::SoundWaveBed<>::Expansion expansion;  // the expand stage (not on a restart after it)
    bool have_expansion = false;
    scene::BedBuildReport settle_report;  // the settle stage (not on a restart)
    bool have_settle = false;
    // A gas-on stage stopped by a run-time guard (DEM or coupled) leaves its last state behind
    // as gas_aborted.vtk / particles_aborted.vtk before the error is reported.
    auto run_guarded = [&](const auto& stage) {
      try {
        stage();
      } catch (const RunAborted&) {
        try {
          examples::write_snapshot(out, "aborted", *scene, study.grid());
          std::fprintf(stderr, "sound_wave_bed: last state written to %s/{gas,particles}_aborted.vtk\n", out.string().c_str());
        } catch (const std::exception& e) {
          std::fprintf(stderr, "sound_wave_bed: could not write the aborted snapshot: %s\n", e.what());
        }
        throw;
      }
    };
    if (!restart.empty() && scene::is_scene_checkpoint(restart)) {
      // The whole coupled state after the fluidize stage: no settle, no fluidize.
      scene = study.make_scene(scene::checkpoint_particles<Scene::Dem>(restart));
      const auto header = scene::load_checkpoint(*scene, restart);
      if (header.tag != "fluidized")
        throw std::runtime_error("'" + restart + "' is a '" + header.tag + "' checkpoint, expected 'fluidized'");
    } else {
      particles::ParticleStore settled;
      if (restart.empty()) {
        settled = study.settle(progress, &settle_report);
        have_settle = true;
        // A stage that ran out of time is reported, not hidden: the builder zeroes the velocities
        // either way and the fluidize stage checks dp = W, but a tall bed may want a longer stage.
        for (const auto* stage : {&settle_report.fast, &settle_report.relax})
          if (!stage->settled)
            std::fprintf(stderr,
                         "sound_wave_bed: warning: a settle stage stopped at its time limit (%.4f s) with rms speed "
                         "%.4g m/s, above its criterion (summary.json: fluidized.settle)\n",
                         stage->simulated_time, stage->rms_speed);
        examples::save_particles((out / "settled_state.bin").string(), settled);
        // The text state's box has walls on all six faces: written for the walled cases only.
        if (!study.domain().any_periodic())
          examples::save_particle_state_text((out / "settled_state.xyzr").string(), settled, study.domain());
      } else {
        settled = examples::load_particles(restart);
      }
      scene = study.make_scene(study.expand(settled, &expansion));
      have_expansion = true;
      run_guarded([&] { fluidized = study.fluidize(*scene, progress); });
      have_fluidize_stage = true;
      scene::save_checkpoint(*scene, (out / "fluidized_checkpoint.bin").string(), "fluidized");
    }
    const scene::BedSummary bed = scene::summarize_bed(scene->particles(), study.domain());
    const real fluidized_drop = study.pressure_drop(*scene);
    const real bed_weight = study.bed_weight_per_area(scene->particles());
    const real fluidized_velocity = study.mean_velocity_y(scene->particles());
    examples::write_snapshot(out, "fluidized", *scene, study.grid());
    study.lift(*scene);
    const long long every = opt.integer("vtk-every");
    scene::SoundWaveProbes probes;
    run_guarded([&] {
      probes = study.record(*scene, progress, [&](const auto& s, long long step) {
        if (every > 0 && step % every == 0) examples::write_snapshot(out, "record_" + std::to_string(step), s, study.grid());
      });
    });
    examples::write_snapshot(out, "final", *scene, study.grid());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    examples::RunFacts facts{bed, fluidized_drop, bed_weight, fluidized_velocity, have_fluidize_stage, fluidized.time,
                             fluidized.steady, have_expansion, expansion.settled_voidage, expansion.target_voidage,
                             expansion.dilation, have_settle, settle_report, wall, scene->step_count(),
                             static_cast<Index>(scene->particles().size())};
    return examples::report(out, config, probes, facts, opt) ? 0 : 3;
  } catch (const RunAborted& e) {  // the run went unstable: exit 4
    std::fprintf(stderr, "sound_wave_bed: %s\n", e.what());
    return 4;
  } catch (const std::exception& e) {  // bad input or an unusable file: exit 2
    std::fprintf(stderr, "sound_wave_bed: %s\n", e.what());
    return 2;
  }
}
