// Output of the sound_wave_bed driver: checkpoints of the settled bed, VTK snapshots, probes.csv,
// the standing-wave fit (fit.json), summary.json and the PNG plots.
#pragma once

#include <fluidbed/analysis/sound_wave_files.hpp>
#include <fluidbed/analysis/sound_wave_summary.hpp>
#include <fluidbed/io/checkpoint.hpp>
#include <fluidbed/io/options.hpp>
#include <fluidbed/io/particle_state_file.hpp>
#include <fluidbed/io/vtk.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace examples {

using namespace fluidbed;

// Exact binary copy of a settled bed: a restart from it is bit-identical to a run that did not stop.
inline void save_particles(const std::string& path, const particles::ParticleStore& p) {
  io::CheckpointWriter w(path);
  w.write_value("count", static_cast<long long>(p.size()));
  w.write("position", p.position.data(), static_cast<std::size_t>(p.position.size()));
  w.write("velocity", p.velocity.data(), static_cast<std::size_t>(p.velocity.size()));
  w.write("angular_velocity", p.angular_velocity.data(), static_cast<std::size_t>(p.angular_velocity.size()));
  w.write("radius", p.radius.data(), static_cast<std::size_t>(p.radius.size()));
  w.write("mass", p.mass.data(), static_cast<std::size_t>(p.mass.size()));
  w.write("inverse_mass", p.inverse_mass.data(), static_cast<std::size_t>(p.inverse_mass.size()));
  w.write("inverse_inertia", p.inverse_inertia.data(), static_cast<std::size_t>(p.inverse_inertia.size()));
  w.write("material", p.material);
  w.write("id", p.id);
  w.close();
}

// The settled bed as a plain-text state (x y z radius, '# box' header; io/particle_state_file.hpp),
// the input of bench_dem_throughput and of the LIGGGHTS race (bench/peers).
inline void save_particle_state_text(const std::string& path, const particles::ParticleStore& p,
                                     const search::Domain& domain) {
  io::ParticleStateFile s;
  s.lower = domain.lower;
  s.upper = domain.upper;
  s.position = p.position;
  s.radius = p.radius;
  io::write_particle_state(path, s);
}

inline particles::ParticleStore load_particles(const std::string& path) {
  io::CheckpointReader r(path);
  particles::ParticleStore p;
  p.resize(static_cast<Index>(r.read_value<long long>("count")));
  r.read("position", p.position.data(), static_cast<std::size_t>(p.position.size()));
  r.read("velocity", p.velocity.data(), static_cast<std::size_t>(p.velocity.size()));
  r.read("angular_velocity", p.angular_velocity.data(), static_cast<std::size_t>(p.angular_velocity.size()));
  r.read("radius", p.radius.data(), static_cast<std::size_t>(p.radius.size()));
  r.read("mass", p.mass.data(), static_cast<std::size_t>(p.mass.size()));
  r.read("inverse_mass", p.inverse_mass.data(), static_cast<std::size_t>(p.inverse_mass.size()));
  r.read("inverse_inertia", p.inverse_inertia.data(), static_cast<std::size_t>(p.inverse_inertia.size()));
  r.read("material", p.material);
  r.read("id", p.id);
  return p;
}

template <class Scene>
void write_snapshot(const std::filesystem::path& out, const std::string& name, const Scene& scene, const fluid::Grid& grid) {
  io::write_vtk_particles((out / ("particles_" + name + ".vtk")).string(), scene.particles());
  ArrayX pressure, density;
  Matrix3X velocity;
  scene.gas().fill_pressure(pressure);
  scene.gas().fill_density(density);
  scene.gas().fill_velocity(velocity);
  io::write_vtk_grid((out / ("gas_" + name + ".vtk")).string(), grid,
                     {io::scalar_field("pressure", pressure), io::scalar_field("density", density),
                      io::scalar_field("voidage", scene.gas().voidage()), io::vector_field("velocity", velocity)});
}

struct RunFacts {
  scene::BedSummary bed;        // fluidized bed before the lift
  real pressure_drop = 0.0;     // [Pa] bottom - top row before the lift
  real bed_weight = 0.0;        // [Pa] buoyant weight per area
  real mean_velocity_y = 0.0;   // [m/s] mass-weighted mean particle vertical velocity before the lift
  bool fluidize_ran = false;    // false on a restart from the fluidized checkpoint
  real fluidize_time = 0.0;     // [s] gas-on time of the fluidize stage
  bool fluidize_steady = false; // the stage's criterion was met before fluidize_time
  bool expand_ran = false;      // false on a restart from the fluidized checkpoint
  real settled_voidage = 0.0;   // [-] bulk voidage of the settled bed
  real target_voidage = 0.0;    // [-] fluidized voidage of the drag law at the inlet velocity
  real dilation = 1.0;          // [-] vertical stretch of the expand stage
  bool settle_ran = false;      // false on any restart
  scene::BedBuildReport settle; // the settle's two stages: did each reach its rms-speed criterion?
  double wall_seconds = 0.0;
  long long steps = 0;          // coupled steps (fluidize + record)
  Index particles = 0;
};

// The state before the lift: does the gas carry the bed (SPEC §11), and is the bed at rest?
inline io::Json fluidized_json(const RunFacts& facts) {
  io::Json j = io::Json::object({{"pressure_drop_Pa", facts.pressure_drop},
                                 {"bed_weight_per_area_Pa", facts.bed_weight},
                                 {"pressure_drop_over_weight", facts.pressure_drop / facts.bed_weight},
                                 {"mean_particle_velocity_y_m_s", facts.mean_velocity_y}});
  if (facts.fluidize_ran) {
    j.set("time_s", facts.fluidize_time);
    j.set("steady", facts.fluidize_steady);
  }
  if (facts.settle_ran) {
    auto stage = [](const scene::SettleResult& r) {
      return io::Json::object({{"settled", r.settled}, {"time_s", r.simulated_time}, {"rms_speed_m_s", r.rms_speed},
                               {"steps", r.steps}});
    };
    j.set("settle", io::Json::object({{"fast", stage(facts.settle.fast)}, {"relax", stage(facts.settle.relax)}}));
  }
  if (facts.expand_ran)
    j.set("expansion", io::Json::object({{"settled_voidage", facts.settled_voidage},
                                         {"target_voidage", facts.target_voidage},
                                         {"vertical_dilation", facts.dilation}}));
  return j;
}

// Returns false (after writing probes.csv and a summary with "fit_error") when the probes
// cannot be fitted, e.g. a bed too short or a recording too brief.
inline bool report(const std::filesystem::path& out, const scene::SoundWaveConfig& config,
                   const scene::SoundWaveProbes& probes, const RunFacts& facts, const io::Options& options) {
  {
    analysis::ProbeCsvWriter csv((out / "probes.csv").string());
    for (std::size_t i = 0; i < probes.time.size(); ++i)
      csv.write(probes.time[i], probes.height, probes.pressure[i], probes.particle_velocity[i]);
    csv.flush();
  }
  analysis::ProbeSeries pressure, velocity;
  scene::bed_probe_series(probes, facts.bed.height, pressure, velocity);
  analysis::StandingWaveFitOptions fit_options;
  fit_options.time_origin = 0.0;
  fit_options.bottom = 0.0;
  fit_options.height_guess = facts.bed.height;
  analysis::StandingWaveFit fit;
  try {
    fit = analysis::fit_standing_wave(pressure, velocity, fit_options);
  } catch (const std::exception& e) {
    io::write_json((out / "summary.json").string(),
                   io::Json::object({{"case", config.case_name},
                                     {"particles", (long long)facts.particles},
                                     {"bed_height_measured_m", facts.bed.height},
                                     {"voidage", facts.bed.voidage},
                                     {"fluidized", fluidized_json(facts)},
                                     {"fit_error", std::string(e.what())},
                                     {"steps", facts.steps},
                                     {"wall_seconds", facts.wall_seconds}}));
    std::fprintf(stderr, "sound_wave_bed: the standing-wave fit failed: %s\n  (probes are in %s/probes.csv)\n", e.what(),
                 out.string().c_str());
    return false;
  }
  analysis::write_fit_json((out / "fit.json").string(), fit, pressure, velocity);
  const analysis::SoundWaveEstimates e = analysis::estimate_sound_wave(fit, scene::bed_properties(config, facts.bed.voidage));

  io::Json parameters = io::Json::object();
  for (const auto& kv : options.values()) parameters.set(kv.first, kv.second);
  const double rate = double(facts.particles) * double(facts.steps) / facts.wall_seconds;
  // The paper's u_s = 2 omega h / pi uses the bed's geometric height; the fit's h (where the
  // pressure mode's node sits) is lower when the top of the bed is loose. Both are reported.
  const real speed_measured_height = 2.0 * e.omega.value * facts.bed.height / pi;
  // Drag damping lowers omega below u_s k (SPEC §2's damped wave equation): the undamped estimate.
  const real speed_undamped = analysis::speed_from_damped_frequency(e.omega.value, e.damping_time.value, facts.bed.height);
  // SPEC §12.3's reference: the linear two-phase theory at the bed's voidage and height.
  const auto theory_measured = scene::linear_theory_mode(config, facts.bed.voidage, facts.bed.height);
  const auto theory_fitted = scene::linear_theory_mode(config, facts.bed.voidage, e.bed_height.value);
  io::Json summary = io::Json::object(
      {{"case", config.case_name},
       {"particles", (long long)facts.particles},
       {"bed_height_m", e.bed_height.value},
       {"bed_height_measured_m", facts.bed.height},
       {"voidage", facts.bed.voidage},
       {"P0_Pa", e.pressure_amplitude.value},
       {"Up0_m_s", e.velocity_amplitude.value},
       {"tau_s", e.damping_time.value},
       {"omega_rad_s", e.omega.value},
       {"speed_of_sound_m_s", io::Json::object({{"from_omega", e.speed_from_omega.value},
                                               {"from_omega_measured_height", speed_measured_height},
                                               {"from_omega_and_tau_measured_height", speed_undamped},
                                               {"from_eq22", e.speed_from_eq22.value},
                                               {"theory_eq2", e.speed_theory_eq2}})},
       {"linear_theory", io::Json::object({{"omega_rad_s", theory_measured.omega},
                                            {"damping_time_s", theory_measured.damping_time},
                                            {"omega_at_fitted_height_rad_s", theory_fitted.omega}})},
       {"damping_time_eq3_s", e.damping_time_eq3},
       {"particle_viscosity_Pa_s", io::Json::object({{"eq23_printed", e.viscosity_printed.value},
                                                     {"corrected", e.viscosity_corrected.value}})},
       {"impedance_ratio", e.impedance_ratio},
       {"fluidized_pressure_drop_Pa", facts.pressure_drop},
       {"bed_weight_per_area_Pa", facts.bed_weight},
       {"fluidized", fluidized_json(facts)},
       {"fit_converged", fit.joint_converged},
       {"estimates", analysis::to_json(e)},
       {"steps", facts.steps},
       {"dt_s", config.dt},
       {"wall_seconds", facts.wall_seconds},
       {"particle_steps_per_second", rate},
       {"parameters", parameters}});
  io::write_json((out / "summary.json").string(), summary);
  std::printf("sound_wave_bed: case %s, %lld particles, h = %.4f m, eps = %.4f\n", config.case_name.c_str(),
              (long long)facts.particles, e.bed_height.value, facts.bed.voidage);
  std::printf("  omega = %.1f rad/s, tau = %.5f s, P0 = %.1f Pa, Up0 = %.4f m/s\n", e.omega.value, e.damping_time.value,
              e.pressure_amplitude.value, e.velocity_amplitude.value);
  std::printf("  speed of sound: from omega %.2f m/s (fitted h), %.2f m/s (measured h %.4f m), from omega and tau "
              "%.2f m/s (measured h), eq. 22 %.2f m/s, eq. 2 theory %.2f m/s\n", e.speed_from_omega.value,
              speed_measured_height, facts.bed.height, speed_undamped, e.speed_from_eq22.value, e.speed_theory_eq2);
  std::printf("  linear theory (SPEC 12.3) at eps %.4f: omega %.1f rad/s (measured h), %.1f rad/s (fitted h)\n",
              facts.bed.voidage, theory_measured.omega, theory_fitted.omega);
  if (facts.expand_ran)
    std::printf("  expanded: settled eps %.4f -> %.4f (fluidized voidage of the drag law), vertical dilation %.4f\n",
                facts.settled_voidage, facts.target_voidage, facts.dilation);
  std::printf("  fluidized: dp/W = %.3f, mean particle v_y %.2e m/s", facts.pressure_drop / facts.bed_weight,
              facts.mean_velocity_y);
  if (facts.fluidize_ran)
    std::printf(", %s after %.4f s%s", facts.fluidize_steady ? "steady" : "NOT steady", facts.fluidize_time,
                facts.fluidize_steady ? "" : " (fluidize-time reached)");
  std::printf("\n");
  std::printf("  wall %.1f s, %.3e particle-steps/s\n", facts.wall_seconds, rate);
  // Plots, when an interpreter with matplotlib exists (scripts/find_python_with_matplotlib.sh says which).
  const std::string source = FLUIDBED_EXAMPLE_SOURCE_DIR;
  const std::string find = "bash '" + source + "/scripts/find_python_with_matplotlib.sh' 2>/dev/null";
  std::string python;
  if (FILE* pipe = popen(find.c_str(), "r")) {
    char buffer[512];
    if (fgets(buffer, sizeof buffer, pipe)) python = buffer;
    pclose(pipe);
  }
  while (!python.empty() && (python.back() == '\n' || python.back() == ' ')) python.pop_back();
  if (python.empty()) {
    std::printf("  plots: skipped, no python3 with matplotlib found (apt-get install python3-matplotlib)\n");
  } else {
    const std::string cmd = "'" + python + "' '" + source + "/scripts/plot_sound_wave.py' '" + out.string() + "'";
    if (std::system(cmd.c_str()) != 0) std::printf("  plots: the plot script failed (%s)\n", cmd.c_str());
  }
  std::printf("  wrote %s/{summary.json, fit.json, probes.csv, *.vtk, *.png}\n", out.string().c_str());
  return true;
}

}  // namespace examples
