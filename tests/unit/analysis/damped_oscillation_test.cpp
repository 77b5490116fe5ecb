// Periodogram peak and damped-cosine fit (analysis/damped_oscillation.hpp).
#include <fluidbed/analysis/damped_oscillation.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::analysis;

TEST_CASE("periodogram peak of a sampled cosine", "[analysis][damped_oscillation]") {
  // Irregular sampling (jittered times) over 40 cycles. The peak of a finite record is shifted by the
  // negative-frequency image by ~ 1/(omega T)^2 relative: < 1e-5 here, so 1e-4 is safe.
  const int n = 800;
  Eigen::VectorXd t(n), x(n);
  for (int i = 0; i < n; ++i) {
    t(i) = 1e-3 * (i + 0.3 * std::sin(1.7 * i));
    x(i) = 2.0 * std::cos(314.0 * t(i) + 0.4);
  }
  CHECK(std::abs(dominant_angular_frequency(t, x) / 314.0 - 1.0) < 1e-4);
  // Two tones: the stronger at 314 rad/s, a weaker at 1200 rad/s; a range around the weaker selects it.
  for (int i = 0; i < n; ++i) x(i) += 0.5 * std::sin(1200.0 * t(i));
  CHECK(std::abs(dominant_angular_frequency(t, x) / 314.0 - 1.0) < 1e-3);
  CHECK(std::abs(dominant_angular_frequency(t, x, 800.0, 2000.0) / 1200.0 - 1.0) < 1e-3);
  CHECK_THROWS_AS(dominant_angular_frequency(t, x, 500.0, 400.0), InvalidParameter);
}

TEST_CASE("long records are binned for the scan but refined on all samples", "[analysis][damped_oscillation]") {
  const int n = 12000;  // above the 4096-sample scan limit
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 0.3), x(n);
  for (int i = 0; i < n; ++i) x(i) = std::exp(-t(i) / 0.04) * std::cos(167.1 * t(i));
  // The damped peak is broad and shifted from 167.1 by the image term; the reference is the maximum of the
  // direct (unbinned) periodogram on a fine grid: the scan on binned data must land on that peak.
  double best_w = 0.0, best_p = -1.0;
  for (double w = 150.0; w <= 185.0; w += 0.02) {
    const double power = periodogram(t, x, w);
    if (power > best_p) best_p = power, best_w = w;
  }
  CHECK(std::abs(dominant_angular_frequency(t, x) - best_w) < 0.02);
  CHECK(std::abs(best_w / 167.1 - 1.0) < 0.03);
}

TEST_CASE("damped cosine fit recovers exact parameters", "[analysis][damped_oscillation]") {
  const int n = 400;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.01, 0.2), x(n);
  const double A = 3.0, phi = -2.0, gamma = 25.0, omega = 167.1, t0 = 0.005;
  for (int i = 0; i < n; ++i) x(i) = A * std::exp(-gamma * (t(i) - t0)) * std::cos(omega * (t(i) - t0) + phi);
  // Start 3 % off in omega (inside the periodogram's resolution 2 pi/T = 33 rad/s).
  const DampedCosine f = fit_damped_cosine(t, x, t0, 1.03 * omega);
  CHECK(f.converged);
  CHECK(std::abs(f.amplitude() / A - 1.0) < 1e-8);
  CHECK(std::abs(f.phase() - phi) < 1e-8);
  CHECK(std::abs(f.decay_rate / gamma - 1.0) < 1e-8);
  CHECK(std::abs(f.omega / omega - 1.0) < 1e-10);
  CHECK(std::abs(f(0.1) - A * std::exp(-gamma * (0.1 - t0)) * std::cos(omega * (0.1 - t0) + phi)) < 1e-8);
}
