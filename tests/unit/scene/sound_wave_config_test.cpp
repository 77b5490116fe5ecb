// The sound-wave bed's configuration helpers: the linear-theory reference of SPEC §12.3 and the
// validation of the fluidize criterion's parameters.
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;

TEST_CASE("linear_theory_mode reproduces SPEC 12.3's omega for Table 2's bed heights", "[scene][sound_wave]") {
  // SPEC §12.3: Beetstra beta at eps 0.40 gives 625.5, 319.4, 213.8, 160.5 rad/s (printed to 0.1).
  // The config's beta is taken at the Re of 1.1 U_mf (0.088 instead of SPEC's 0.080): Beetstra's
  // Re term changes F by ~0.1 %, and in this strong-drag regime omega depends on beta only at
  // O((omega tau)^-2), so the printed rounding (0.05) plus 0.1 rad/s is the tolerance.
  const scene::SoundWaveConfig config = scene::SoundWaveConfig::for_case("1");
  const double h[] = {0.049, 0.098, 0.147, 0.196}, omega[] = {625.5, 319.4, 213.8, 160.5};
  for (int k = 0; k < 4; ++k) {
    const auto mode = scene::linear_theory_mode(config, 0.40, h[k]);
    INFO("h = " << h[k] << " m: omega " << mode.omega);
    CHECK(mode.oscillatory);
    CHECK(mode.omega == Approx(omega[k]).margin(0.15));
  }
  // The damped mode s = -1/tau + i omega of a strong-drag bed is that of the damped wave equation
  // (SPEC §2): omega^2 + 1/tau^2 = (u_s k)^2 with u_s from eq. 2 at the bed's voidage. SPEC §3.3
  // puts model A's phase speed within 0.2 % of eq. 2; 0.5 % allows the finite drag at eps 0.45.
  const analysis::MixtureSoundSpeed eq2{analysis::MixtureSoundSpeed::Params{}};  // Table 1 gas and solid
  for (real eps : {0.372, 0.40, 0.45}) {
    const auto mode = scene::linear_theory_mode(config, eps, 0.049);
    INFO("eps " << eps << ": omega " << mode.omega << ", 1/tau " << mode.decay_rate);
    CHECK(std::hypot(mode.omega, mode.decay_rate) == Approx(eq2(eps) * pi / (2.0 * 0.049)).epsilon(5e-3));
  }
  CHECK_THROWS_AS(scene::linear_theory_mode(config, 0.40, 0.0), InvalidParameter);
}

TEST_CASE("the fluidize criterion's tolerances are validated by name", "[scene][sound_wave][input]") {
  scene::SoundWaveConfig config;
  config.weight_tolerance = -0.1;
  CHECK_THROWS_WITH(config.validate(), Catch::Matchers::Contains("weight_tolerance"));
  config.weight_tolerance = 0.05;
  config.steady_tolerance = 2.0;
  CHECK_THROWS_WITH(config.validate(), Catch::Matchers::Contains("steady_tolerance"));
}
