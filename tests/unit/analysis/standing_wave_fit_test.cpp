// Standing-wave fit (analysis/standing_wave_fit.hpp) on synthetic probe data of eqs. 16-17 with known
// parameters, Gaussian noise, per-height offsets and drifts. The tolerances are in units of the fit's
// own sigma: for independent Gaussian noise and a model that is close to linear near the optimum,
// (estimate - truth)/sigma is ~ N(0, 1), so a 4-sigma bound fails with probability ~6e-5 per check,
// and the coverage test checks that the sigmas themselves are right.
#include <fluidbed/analysis/standing_wave_fit.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::analysis;

namespace {

// Portable N(0,1) deviates: mt19937_64's output is fixed by the standard (std::normal_distribution is not).
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    if (has_spare_) return has_spare_ = false, spare_;
    double u1 = 0.0;
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform(), r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * pi * u2), has_spare_ = true;
    return r * std::cos(2.0 * pi * u2);
  }

 private:
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

struct Wave {
  double amplitude, phase, tau, omega, h;
};

// Samples t_i = t_begin + i dt (nt), heights y_j = (j + 0.5) dy (nh); value = wave + noise + offset + drift.
ProbeSeries synthesize(const Wave& w, SpatialShape shape, int nt, double dt, int nh, double dy, double noise,
                       std::uint64_t seed, double offset = 0.0, double drift = 0.0, double t_begin = 0.0) {
  Gaussian g(seed);
  ProbeSeries s;
  for (int i = 0; i < nt; ++i) s.time.push_back(t_begin + i * dt);
  for (int j = 0; j < nh; ++j) s.height.push_back((j + 0.5) * dy);
  s.value.resize(nt, nh);
  const double c = pi / (2.0 * w.h);
  for (int j = 0; j < nh; ++j) {
    const double y = s.height[std::size_t(j)], S = shape == SpatialShape::cosine ? std::cos(c * y) : std::sin(c * y);
    for (int i = 0; i < nt; ++i) {
      const double t = s.time[std::size_t(i)];
      s.value(i, j) = w.amplitude * std::exp(-t / w.tau) * S * std::cos(w.omega * t + w.phase) + noise * g() +
                      offset * (1.0 - y / w.h) + drift * t * (1.0 + j % 3);
    }
  }
  return s;
}

double z_score(const Estimate& e, double truth) { return (e.value - truth) / e.sigma; }

void check_recovery(const FieldFit& f, const Wave& w, double bound) {
  INFO("amplitude " << f.amplitude.value << " +- " << f.amplitude.sigma << " (true " << w.amplitude << ")");
  INFO("phase " << f.phase.value << " +- " << f.phase.sigma << " (true " << w.phase << ")");
  INFO("tau " << f.damping_time.value << " +- " << f.damping_time.sigma << " (true " << w.tau << ")");
  INFO("omega " << f.omega.value << " +- " << f.omega.sigma << " (true " << w.omega << ")");
  INFO("h " << f.height.value << " +- " << f.height.sigma << " (true " << w.h << ")");
  CHECK(f.converged);
  CHECK(std::abs(z_score(f.amplitude, w.amplitude)) < bound);
  CHECK(std::abs(z_score(f.phase, w.phase)) < bound);
  CHECK(std::abs(z_score(f.decay_rate, 1.0 / w.tau)) < bound);
  CHECK(std::abs(z_score(f.omega, w.omega)) < bound);
  if (!f.height_fixed) CHECK(std::abs(z_score(f.height, w.h)) < bound);
}

}  // namespace

TEST_CASE("noise-free data are fitted exactly", "[analysis][standing_wave_fit]") {
  const Wave w{1025.0, 0.4, 0.0397, 167.1, 0.196};
  const ProbeSeries p = synthesize(w, SpatialShape::cosine, 300, 6e-4, 40, 0.0045, 0.0, 1, 2000.0, 30.0);
  const FieldFit f = fit_pressure(p);
  CHECK(f.converged);
  // Exact data: only rounding remains; 1e-7 relative is far above it and far below any fit bias.
  CHECK(std::abs(f.amplitude.value / w.amplitude - 1.0) < 1e-7);
  CHECK(std::abs(f.phase.value - w.phase) < 1e-7);
  CHECK(std::abs(f.damping_time.value / w.tau - 1.0) < 1e-7);
  CHECK(std::abs(f.omega.value / w.omega - 1.0) < 1e-7);
  CHECK(std::abs(f.height.value / w.h - 1.0) < 1e-7);
  CHECK(f.residual_rms < 1e-6 * w.amplitude);
}

TEST_CASE("paper-like cases are recovered from noisy data with offsets and drift", "[analysis][standing_wave_fit]") {
  SECTION("case 4: h 0.196 m, omega 167.1 rad/s, tau 0.0397 s, every 4th cell row, 5 % noise") {
    const Wave w{1025.0, 0.3, 0.0397, 167.1, 0.196};
    // 80 rows 2.4 mm apart (0.6 mm cells x 4) up to 0.193 m; 0.2 s at 0.5 ms. Hydrostatic-like offset
    // (2 kPa at the bottom) and a slow drift: removed exactly by the per-height linear trend.
    const ProbeSeries p = synthesize(w, SpatialShape::cosine, 400, 5e-4, 80, 0.0024, 50.0, 11, 2000.0, 40.0);
    const FieldFit f = fit_pressure(p);
    check_recovery(f, w, 4.0);
    CHECK(f.degrees_of_freedom == 400 * 80 - 5 - 2 * 80);
    CHECK(std::abs(f.residual_rms / 50.0 - 1.0) < 0.03);  // sd of s/sigma ~ 1/sqrt(2 dof) = 0.004
    CHECK(std::abs(f.lag1_autocorrelation) < 0.03);       // white noise: ~ 1/sqrt(N) = 0.006
    // The amplitude is determined to ~1 %, omega to ~0.1 %: the sigmas are meaningful, not huge.
    CHECK(f.amplitude.sigma < 0.02 * w.amplitude);
    CHECK(f.omega.sigma < 2e-3 * w.omega);
  }
  SECTION("case 1: heavily damped (omega tau = 2.2), h 0.049 m") {
    const Wave w{3893.0, -1.2, 0.0035, 640.5, 0.049};
    const ProbeSeries p = synthesize(w, SpatialShape::cosine, 300, 1e-4, 20, 0.0024, 100.0, 12, 500.0, -200.0);
    check_recovery(fit_pressure(p), w, 4.0);
  }
  SECTION("particle velocity (sine profile), window starting after the drop") {
    const Wave w{0.0804, 2.5, 0.0397, 167.1, 0.196};
    StandingWaveFitOptions o;
    o.time_origin = 0.0;  // the drop; the record starts at 5 ms
    const ProbeSeries u = synthesize(w, SpatialShape::sine, 400, 5e-4, 60, 0.003, 0.004, 13, 0.0, 0.01, 0.005);
    check_recovery(fit_particle_velocity(u, o), w, 4.0);
  }
}

TEST_CASE("the sigmas cover the truth at the nominal rate", "[analysis][standing_wave_fit]") {
  // 40 independent data sets x 5 parameters = 200 z-scores. For N(0,1): P(|z| < 1) = 0.683 (binomial sd
  // 0.033 for 200 -- wider for the correlated parameters of one fit, so +-0.12) and E[z^2] = 1 (sd ~0.1).
  const Wave w{1962.0, 0.8, 0.0129, 339.6, 0.098};
  int inside = 0, total = 0;
  double sum_z2 = 0.0;
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    const ProbeSeries p = synthesize(w, SpatialShape::cosine, 150, 2e-4, 12, 0.0078, 150.0, seed, 800.0, 10.0);
    const FieldFit f = fit_pressure(p);
    REQUIRE(f.converged);
    for (double z : {z_score(f.amplitude, w.amplitude), z_score(f.phase, w.phase), z_score(f.decay_rate, 1.0 / w.tau),
                     z_score(f.omega, w.omega), z_score(f.height, w.h)}) {
      inside += std::abs(z) < 1.0;
      sum_z2 += z * z;
      ++total;
    }
  }
  const double fraction = double(inside) / total, mean_z2 = sum_z2 / total;
  INFO("fraction within 1 sigma " << fraction << ", mean z^2 " << mean_z2);
  CHECK(fraction > 0.56);
  CHECK(fraction < 0.80);
  CHECK(mean_z2 > 0.65);
  CHECK(mean_z2 < 1.45);
}

TEST_CASE("the fit converges from wrong-ish starts", "[analysis][standing_wave_fit]") {
  const Wave w{1371.0, -0.5, 0.0211, 222.4, 0.147};
  const ProbeSeries p = synthesize(w, SpatialShape::cosine, 300, 4e-4, 30, 0.0048, 60.0, 21, 1500.0, 0.0);
  const FieldFit automatic = fit_pressure(p);
  check_recovery(automatic, w, 4.0);
  auto same_minimum = [&](const FieldFit& f) {
    CHECK(f.converged);
    // Same least-squares minimum as the automatic start: parameters agree far inside their sigmas.
    CHECK(std::abs(f.omega.value - automatic.omega.value) < 1e-3 * automatic.omega.sigma);
    CHECK(std::abs(f.decay_rate.value - automatic.decay_rate.value) < 1e-3 * automatic.decay_rate.sigma);
    CHECK(std::abs(f.height.value - automatic.height.value) < 1e-3 * automatic.height.sigma);
    CHECK(std::abs(f.amplitude.value - automatic.amplitude.value) < 1e-3 * automatic.amplitude.sigma);
  };
  SECTION("LM alone from omega +5 %, tau x2, h x0.8 (no refinement)") {
    StandingWaveFitOptions o;
    o.refine_guess = false;
    o.omega_guess = 1.05 * w.omega;
    o.damping_time_guess = 2.0 * w.tau;
    o.height_guess = 0.8 * w.h;
    same_minimum(fit_pressure(p, o));
  }
  SECTION("guesses refined: omega 25 % high, h 40 % low") {
    StandingWaveFitOptions o;
    o.omega_guess = 1.25 * w.omega;
    o.height_guess = 0.6 * w.h;
    same_minimum(fit_pressure(p, o));
  }
}

TEST_CASE("joint fit of pressure and particle velocity", "[analysis][standing_wave_fit]") {
  // A plane standing wave: Up0 = P0/(rho_m u_s), phi_u = phi_p - pi/2 (SPEC §10.1), shared tau, omega, h.
  const double rho_m = 600.0, h = 0.196, omega = 167.1, us = 2.0 * omega * h / pi;
  const Wave wp{1025.0, 0.2, 0.0397, omega, h}, wu{1025.0 / (rho_m * us), 0.2 - pi / 2, 0.0397, omega, h};
  const ProbeSeries p = synthesize(wp, SpatialShape::cosine, 300, 6e-4, 60, 0.0032, 60.0, 31, 1800.0, 20.0);
  const ProbeSeries u = synthesize(wu, SpatialShape::sine, 300, 6e-4, 55, 0.0032, 0.006, 32, 0.0, 0.02);
  const StandingWaveFit fit = fit_standing_wave(p, u);
  check_recovery(fit.pressure, wp, 4.0);
  check_recovery(fit.velocity, wu, 4.0);
  check_recovery(fit.joint_pressure, wp, 4.0);
  check_recovery(fit.joint_velocity, wu, 4.0);
  CHECK(fit.joint_converged);
  // Both separate fits describe the same wave: their differences are ordinary (|z| < 4).
  CHECK(std::abs(fit.decay_rate_z) < 4.0);
  CHECK(std::abs(fit.omega_z) < 4.0);
  CHECK(std::abs(fit.height_z) < 4.0);
  // Shared parameters are determined at least as well as by the better separate fit (pooled information).
  CHECK(fit.joint_pressure.omega.sigma <= 1.0001 * std::min(fit.pressure.omega.sigma, fit.velocity.omega.sigma));
  CHECK(fit.joint_pressure.height.sigma <= 1.0001 * std::min(fit.pressure.height.sigma, fit.velocity.height.sigma));
  // Weighted by the separate noise levels, the joint chi^2/dof is ~1 (sd ~ 1/sqrt(dof) = 0.006).
  CHECK(std::abs(fit.reduced_chi_square - 1.0) < 0.05);
  CHECK(std::abs(fit.phase_difference.value - pi / 2) < 4.0 * fit.phase_difference.sigma);
  // Eq. 22 from the fitted amplitudes: u_s = P0/(rho_m Up0).
  const double us_fit = fit.joint_pressure.amplitude.value / (rho_m * fit.joint_velocity.amplitude.value);
  CHECK(std::abs(us_fit / us - 1.0) < 0.02);
  // The reported joint covariance is symmetric positive definite with the per-field variances on its diagonal.
  const Eigen::MatrixXd& C = fit.joint_covariance;
  CHECK((C - C.transpose()).norm() < 1e-12 * C.norm());
  CHECK(Eigen::LLT<Eigen::MatrixXd>(C).info() == Eigen::Success);
  CHECK(std::abs(std::sqrt(C(5, 5)) / fit.joint_pressure.omega.sigma - 1.0) < 1e-9);
}

TEST_CASE("a supplied bed height is held fixed", "[analysis][standing_wave_fit]") {
  const Wave w{3893.0, 0.7, 0.0055, 640.5, 0.049};
  const ProbeSeries p = synthesize(w, SpatialShape::cosine, 200, 1e-4, 2, 0.02, 80.0, 41, 300.0, 0.0);
  StandingWaveFitOptions o;
  o.fixed_height = 0.049;  // two heights only: h cannot be fitted, but can be supplied
  const FieldFit f = fit_pressure(p, o);
  check_recovery(f, w, 4.0);
  CHECK(f.height_fixed);
  CHECK(f.height.value == Approx(0.049).epsilon(1e-15));
  CHECK(f.height.sigma == 0.0);
  CHECK_THROWS_AS(fit_pressure(p), InvalidParameter);  // 2 heights and no fixed h
}

TEST_CASE("amplitude profile follows P0 cos(c y)", "[analysis][standing_wave_fit]") {
  const Wave w{1962.0, 0.1, 0.0129, 339.6, 0.098};
  const ProbeSeries p = synthesize(w, SpatialShape::cosine, 300, 2e-4, 40, 0.0024, 40.0, 51, 900.0, 5.0);
  const FieldFit f = fit_pressure(p);
  const auto profile = amplitude_profile(p, f);
  REQUIRE(profile.size() == 40);
  int within = 0;
  for (const auto& point : profile) {
    const double expected = w.amplitude * std::cos(pi / (2.0 * w.h) * point.height);
    within += std::abs(point.amplitude - expected) < 2.0 * point.sigma;
  }
  // Each point is N(expected, sigma) to first order (the fitted shape adds ~1/sqrt(40) correlated error):
  // P(|z| < 2) = 0.954, so at least 33 of 40 (binomial tail < 1e-3).
  CHECK(within >= 33);
}

TEST_CASE("unusable probe data are rejected with a message", "[analysis][standing_wave_fit]") {
  const Wave w{1000.0, 0.0, 0.02, 300.0, 0.1};
  ProbeSeries p = synthesize(w, SpatialShape::cosine, 50, 1e-3, 5, 0.01, 1.0, 61);
  ProbeSeries bad = p;
  bad.value(3, 2) = std::nan("");
  CHECK_THROWS_AS(fit_pressure(bad), InvalidParameter);
  bad = p;
  bad.time[10] = bad.time[9];
  CHECK_THROWS_AS(fit_pressure(bad), InvalidParameter);
  bad = p;
  bad.value.conservativeResize(49, 5);
  CHECK_THROWS_AS(fit_pressure(bad), InvalidParameter);
  bad = p.window(0.0, 0.005);  // 6 samples
  CHECK_THROWS_AS(fit_pressure(bad), InvalidParameter);
  StandingWaveFitOptions o;
  o.bottom = 0.02;  // probes below the bottom
  CHECK_THROWS_AS(fit_pressure(p, o), InvalidParameter);
  o = {};
  o.fixed_height = -0.1;
  CHECK_THROWS_AS(fit_pressure(p, o), InvalidParameter);
  ProbeSeries flat = p;
  flat.value.setConstant(5.0);  // nothing left after detrending
  CHECK_THROWS_AS(fit_pressure(flat), InvalidParameter);
}
