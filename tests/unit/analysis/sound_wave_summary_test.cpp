// Physical estimates from a joint standing-wave fit (analysis/sound_wave_summary.hpp): values against the
// closed forms, and the propagated sigmas checked by their coverage over independent synthetic data sets.
#include <fluidbed/analysis/sound_wave_summary.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace fluidbed;
using namespace fluidbed::analysis;

namespace {

double gaussian(std::mt19937_64& g) {  // portable Box-Muller (one deviate per call)
  const double u1 = (double(g() >> 11) + 0.5) * 0x1.0p-53, u2 = double(g() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * pi * u2);
}

// Plane standing wave in a bed of height h (SPEC §10.1): Up0 = P0/(rho_m u_s), phi_u = phi_p - pi/2.
struct Truth {
  double h = 0.098, us = 20.0, tau = 0.0129, P0 = 1962.0, rho_m = 600.0, phi = 0.4;
  double omega() const { return pi * us / (2.0 * h); }
  double Up0() const { return P0 / (rho_m * us); }
};

void synthesize(const Truth& w, std::uint64_t seed, ProbeSeries& p, ProbeSeries& u) {
  std::mt19937_64 g(seed);
  p = {}, u = {};
  for (int i = 0; i < 160; ++i) p.time.push_back(2.5e-4 * i);
  for (int j = 0; j < 14; ++j) p.height.push_back(0.0035 + 0.007 * j);
  u.time = p.time, u.height = p.height;
  p.value.resize(160, 14), u.value.resize(160, 14);
  const double c = pi / (2.0 * w.h);
  for (int i = 0; i < 160; ++i)
    for (int j = 0; j < 14; ++j) {
      const double t = p.time[std::size_t(i)], y = p.height[std::size_t(j)], env = std::exp(-t / w.tau);
      p.value(i, j) = 1000.0 + w.P0 * env * std::cos(c * y) * std::cos(w.omega() * t + w.phi) + 100.0 * gaussian(g);
      u.value(i, j) = w.Up0() * env * std::sin(c * y) * std::cos(w.omega() * t + w.phi - pi / 2) + 0.01 * gaussian(g);
    }
}

BedProperties bed() {
  BedProperties b;
  b.voidage = 0.4;
  b.gas = {1.13, 298.15, 1000.0, 287.0};
  return b;
}

}  // namespace

TEST_CASE("summary values follow the closed forms", "[analysis][sound_wave_summary]") {
  const Truth w;
  ProbeSeries p, u;
  synthesize(w, 7, p, u);
  const StandingWaveFit fit = fit_standing_wave(p, u);
  const SoundWaveEstimates e = estimate_sound_wave(fit, bed());
  const double h = fit.joint_pressure.height.value, om = fit.joint_pressure.omega.value;
  CHECK(e.speed_from_omega.value == Approx(2.0 * om * h / pi).epsilon(1e-14));
  CHECK(e.speed_theory_eq2 == Approx(20.064504).epsilon(1e-6));  // SPEC §1 (eps 0.40)
  CHECK(e.damping_time_eq3 == Approx(2.0 * 9.81 / (om * om * 0.0085)).epsilon(1e-14));
  CHECK(e.viscosity_corrected.value == Approx(2.0 * e.viscosity_printed.value).epsilon(1e-14));
  CHECK(e.viscosity_printed.value ==
        Approx(particle_viscosity_printed(1000.0, fit.joint_pressure.damping_time.value, h)).epsilon(1e-12));
  // The synthetic wave has u_s = 20 m/s and P0/Up0 = rho_m u_s with rho_m = (1-eps) rho_p = 600:
  // both speeds are recovered within 4 sigma.
  CHECK(std::abs(e.speed_from_omega.value - w.us) < 4.0 * e.speed_from_omega.sigma);
  CHECK(std::abs(e.speed_from_eq22.value - w.us) < 4.0 * e.speed_from_eq22.sigma);
  const io::Json j = to_json(e);
  CHECK(j["speed_of_sound_m_s"]["from_omega"].as_number() == e.speed_from_omega.value);
  CHECK(j["particle_viscosity_Pa_s"].contains("eq23_printed"));
  CHECK(j["particle_viscosity_Pa_s"].contains("corrected"));
  BedProperties bad = bed();
  bad.voidage = 1.0;
  CHECK_THROWS_AS(estimate_sound_wave(fit, bad), InvalidParameter);
}

TEST_CASE("propagated sigmas of the derived quantities cover the truth", "[analysis][sound_wave_summary]") {
  // 30 data sets x 3 derived quantities. For N(0,1) z-scores E[z^2] = 1 (sd of the mean of 90 ~ 0.15;
  // bounds at ~3.5 sd) and P(|z| < 2) = 0.954 (at least 0.85 of 90 fails with probability < 1e-3).
  const Truth w;
  const double mu_true = particle_viscosity_printed(1000.0, w.tau, w.h);
  double sum_z2 = 0.0;
  int within2 = 0, n = 0;
  for (std::uint64_t seed = 1000; seed < 1030; ++seed) {
    ProbeSeries p, u;
    synthesize(w, seed, p, u);
    const SoundWaveEstimates e = estimate_sound_wave(fit_standing_wave(p, u), bed());
    for (double z : {(e.speed_from_omega.value - w.us) / e.speed_from_omega.sigma,
                     (e.speed_from_eq22.value - w.us) / e.speed_from_eq22.sigma,
                     (e.viscosity_printed.value - mu_true) / e.viscosity_printed.sigma}) {
      sum_z2 += z * z;
      within2 += std::abs(z) < 2.0;
      ++n;
    }
  }
  INFO("mean z^2 " << sum_z2 / n << ", within 2 sigma " << within2 << "/" << n);
  CHECK(sum_z2 / n > 0.5);
  CHECK(sum_z2 / n < 1.55);
  CHECK(within2 >= int(0.85 * n));
}
