// The sound-wave study's stages on a tiny bed (CI size): settle, fluidize, lift, record. The bed
// is too short for a resolved standing wave, so this checks the pipeline's physics invariants;
// the quick case (tagged [long]) checks the wave itself against eq. 2.
#include <fluidbed/analysis/sound_wave_summary.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;

TEST_CASE("sound-wave pipeline on a tiny bed: fluidized pressure drop, lift disturbance, finite probes",
          "[physics][sound_wave]") {
  scene::SoundWaveConfig config = scene::SoundWaveConfig::for_case("quick");
  config.particles = 1500;        // a ~4 mm bed, 7 cell rows
  config.cells_y = 30;            // 18 mm domain
  config.ramp_time = 0.001;
  config.fluidize_time = 0.005;
  config.velocity_factor = 2.0;  // well above U_mf: a 12-layer bed has loose wall layers (eps_mf higher)
  config.record_time = 0.001;
  config.probe_every = 10;
  scene::SoundWaveBed<> study(config);
  io::Progress quiet(false);
  const particles::ParticleStore settled = study.settle(quiet);
  auto scene = study.make_scene(settled);
  const real gas_mass_0 = scene->gas().total_mass();
  study.fluidize(*scene, quiet);
  // Above U_mf the bed's pressure drop carries its buoyant weight (SPEC §11). The gas/particle
  // pressure-force split is consistent only to second order where eps jumps inside a cell (the
  // bed surface): measured deficit 14 % for a 3-row bed, 0.6 % for 11 rows; 5 % for 7 rows.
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
