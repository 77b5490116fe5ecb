// The sound-wave study's stages on a tiny bed (CI size): settle, fluidize, lift, record. The bed
// is too short for a resolved standing wave, so this checks the pipeline's physics invariants;
// the quick case (tagged [long]) checks the wave itself against eq. 2.
#include <fluidbed/analysis/sound_speed.hpp>
#include <fluidbed/analysis/sound_wave_summary.hpp>
#include <fluidbed/analysis/standing_wave_fit.hpp>
#include <fluidbed/scene/bed_measures.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;

TEST_CASE("sound-wave pipeline on a tiny bed: fluidized pressure drop, lift disturbance, finite probes",
          "[physics][sound_wave]") {
  scene::SoundWaveConfig config = scene::SoundWaveConfig::for_case("quick");
  config.particles = 1500;        // a ~4 mm bed, 7 cell rows
  config.cells_x = 2;             // two cells across, voidage every step, full fluidize time
  config.voidage_every = 1;
  config.steady_tolerance = 0.0;
  config.cells_y = 30;            // 18 mm domain
  config.ramp_time = 0.001;
  config.fluidize_time = 0.005;
  config.velocity_factor = 2.0;  // well above U_mf: a 12-layer bed has loose wall layers (eps_mf higher)
  config.record_time = 0.001;
  config.probe_every = 10;
  scene::SoundWaveBed<> study(config);
  io::Progress quiet(false);
  const particles::ParticleStore settled = study.settle(quiet);
  // The expand stage stretches the settled packing vertically to the drag law's fluidized voidage:
  // the bulk voidage lands on the target, x and z stay, and no pair comes closer (a stretch only
  // opens gaps). Tolerance 0.02: the bulk value is the median of 2-diameter slabs over the middle
  // of a 27-diameter bed (bed_measures.hpp), and a round-off-level change of the settle moved the
  // measured expanded voidage by 0.010 from the target (perf4's reverted kernel variant).
  scene::SoundWaveBed<>::Expansion expansion;
  const particles::ParticleStore expanded = study.expand(settled, &expansion);
  INFO("settled eps " << expansion.settled_voidage << " -> target " << expansion.target_voidage << ", dilation "
                      << expansion.dilation);
  REQUIRE(expansion.target_voidage > expansion.settled_voidage);
  CHECK(expansion.dilation == Approx((1.0 - expansion.settled_voidage) / (1.0 - expansion.target_voidage)));
  CHECK(scene::summarize_bed(expanded, study.domain()).voidage == Approx(expansion.target_voidage).margin(0.02));
  CHECK((expanded.position.row(0).array() == settled.position.row(0).array()).all());
  CHECK((expanded.position.row(2).array() == settled.position.row(2).array()).all());
  const auto min_gap = [](const particles::ParticleStore& p) {
    real gap = 1.0;
    for (Index i = 0; i < p.size(); ++i)
      for (Index j = i + 1; j < p.size(); ++j)
        gap = std::min(gap, (p.position.col(i) - p.position.col(j)).norm() - p.radius(i) - p.radius(j));
    return gap;
  };
  CHECK(min_gap(expanded) >= min_gap(settled));
  auto scene = study.make_scene(expanded);
  const real gas_mass_0 = scene->gas().total_mass();
  const auto fluidized = study.fluidize(*scene, quiet);
  // steady_tolerance 0: the stage runs its full time and reports the last window's mean.
  CHECK(fluidized.time == Approx(config.fluidize_time).margin(config.dt));  // whole steps of dt
  CHECK_FALSE(fluidized.steady);
  CHECK(fluidized.weight_ratio == Approx(1.0).epsilon(0.05));
  CHECK(std::abs(fluidized.mean_velocity_y) < 0.01);  // the fluidized bed is at rest (cf. free fall 0.05 m/s after 5 ms)
  // Above U_mf the bed's pressure drop carries its buoyant weight (SPEC §11). Gas and particle
  // pressure forces telescope (tests/physics/pressure_partition_test.cpp); measured -2.3 % here
  // (7 rows; -5 % before that fix): the bed's bottom row on the inlet face and the 5 ms window.
  const real weight = study.bed_weight_per_area(scene->particles());
  INFO("pressure drop " << study.pressure_drop(*scene) << " Pa, bed weight " << weight << " Pa");
  CHECK(study.pressure_drop(*scene) == Approx(weight).epsilon(0.05));
  // Gas enters at U = 1.1 U_mf; the mass in the domain stays within what the inlet delivered.
  const real inflow = config.inlet_velocity() * config.gas_density * study.domain().length()[0] * study.domain().length()[2] *
                      config.fluidize_time;
  CHECK(std::abs(scene->gas().total_mass() - gas_mass_0) < 2.0 * inflow);
  // The lift empties the bottom rows: there the gas expands (eps rho kept), the pressure drops.
  const real p_bottom_before = scene->gas().pressure(0);
  study.lift(*scene);
  CHECK(scene->gas().voidage()(0) == Approx(1.0));
  CHECK(scene->gas().pressure(0) < p_bottom_before - 100.0);
  const auto probes = study.record(*scene, quiet);
  REQUIRE(probes.time.size() == static_cast<std::size_t>(config.record_time / config.dt / config.probe_every) + 1);
  for (const auto& row : probes.pressure)
    for (real p : row) REQUIRE(std::isfinite(p));
  // The released bed falls: the mean particle velocity turns downward.
  real vy = 0.0;
  for (Index i = 0; i < scene->particles().size(); ++i) vy += scene->particles().velocity(1, i);
  CHECK(vy < 0.0);
}

// The default quick case end to end (about 5-10 CPU minutes, so [long]). Targets (issue 5, SPEC
// §12.3): omega within 5 % of the linear two-phase theory at the bed's measured height and voidage
// (SPEC: "expect agreement within about 5 %"; contacts and AB3 add damping the theory lacks);
// the speed of sound within 5 % of eq. 2 at the bed's voidage, estimated from omega and tau
// (analysis::speed_from_damped_frequency: drag damping lowers omega below u_s k, by 4-6 % at this
// bed's omega tau ~ 3, so the paper's 2 omega h / pi is reported but not held to 5 %); and the
// impedance P0/Up0 within 15 % of rho_m u_s (SPEC §12.3).
TEST_CASE("sound-wave quick case: speed of sound and impedance against eq. 2", "[physics][sound_wave][long]") {
  const scene::SoundWaveConfig config = scene::SoundWaveConfig::for_case("quick");
  scene::SoundWaveBed<> study(config);
  io::Progress quiet(false);
  auto scene = study.make_scene(study.expand(study.settle(quiet)));
  const auto fluidized = study.fluidize(*scene, quiet);
  // Expanded to the fluidized voidage, the gas carries the bed (SPEC §11) within the stage's criterion.
  CHECK(fluidized.weight_ratio == Approx(1.0).epsilon(config.weight_tolerance));
  const scene::BedSummary bed = scene::summarize_bed(scene->particles(), study.domain());
  study.lift(*scene);
  const auto probes = study.record(*scene, quiet);
  analysis::ProbeSeries pressure, velocity;
  scene::bed_probe_series(probes, bed.height, pressure, velocity);
  analysis::StandingWaveFitOptions options;
  options.time_origin = 0.0;
  options.bottom = 0.0;
  options.height_guess = bed.height;
  const auto fit = analysis::fit_standing_wave(pressure, velocity, options);
  const auto e = analysis::estimate_sound_wave(fit, scene::bed_properties(config, bed.voidage));
  const real from_omega = analysis::speed_from_frequency(e.omega.value, bed.height);
  const real undamped = analysis::speed_from_damped_frequency(e.omega.value, e.damping_time.value, bed.height);
  const auto theory = scene::linear_theory_mode(config, bed.voidage, bed.height);
  INFO("h " << bed.height << " m, eps " << bed.voidage << ", omega " << e.omega.value << " rad/s (theory " << theory.omega
            << "), tau " << e.damping_time.value << " s (theory " << theory.damping_time << "), u_s " << from_omega
            << " m/s from omega, " << undamped << " from omega and tau, eq. 2 " << e.speed_theory_eq2
            << " m/s, impedance ratio " << e.impedance_ratio);
  CHECK(e.omega.value == Approx(theory.omega).epsilon(0.05));
  CHECK(undamped == Approx(e.speed_theory_eq2).epsilon(0.05));
  CHECK(e.impedance_ratio == Approx(1.0).epsilon(0.15));
}
