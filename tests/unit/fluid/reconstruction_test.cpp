// Slope limiters: known values, symmetry, and the TVD bounds of Sweby (1984, SIAM J. Numer.
// Anal. 21:995): a limited slope lies between 0 and 2 min(|b|, |f|) with the sign of both, and
// vanishes at an extremum (b f <= 0).
#include <fluidbed/fluid/reconstruction.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace fluidbed::fluid;

TEMPLATE_TEST_CASE("limiters vanish at extrema and stay inside the TVD region", "[fluid][reconstruction]", Minmod,
                   VanLeer) {
  const TestType limiter;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  for (int n = 0; n < 10000; ++n) {
    const double b = value(rng), f = value(rng);
    const double s = limiter(b, f);
    if (b * f <= 0.0) {
      CHECK(s == 0.0);
    } else {
      CHECK(s * b > 0.0);
      CHECK(std::abs(s) <= 2.0 * std::min(std::abs(b), std::abs(f)) * (1 + 1e-15));
      // Symmetric in its arguments and odd: the reconstruction does not prefer a direction.
      CHECK(limiter(f, b) == Approx(s).epsilon(1e-15));
      CHECK(limiter(-b, -f) == Approx(-s).epsilon(1e-15));
    }
  }
}

TEST_CASE("limiter values at known points", "[fluid][reconstruction]") {
  // minmod(1, 3) = 1; van Leer = 2*1*3/(1+3) = 1.5 (harmonic mean); both equal b on a line.
  CHECK(Minmod{}(1.0, 3.0) == 1.0);
  CHECK(VanLeer{}(1.0, 3.0) == Approx(1.5).epsilon(1e-15));
  CHECK(Minmod{}(-2.0, -2.0) == -2.0);
  CHECK(VanLeer{}(-2.0, -2.0) == Approx(-2.0).epsilon(1e-15));
  CHECK(Unlimited{}(1.0, 3.0) == 2.0);
  CHECK(FirstOrder{}.slope(1.0, 3.0) == 0.0);
  CHECK(Muscl<VanLeer>{}.slope(1.0, 3.0) == Approx(1.5).epsilon(1e-15));
}

TEST_CASE("stability limits are ordered as the linear analysis says", "[fluid][reconstruction]") {
  // Limited MUSCL falls back to first order at grid-scale oscillations, so it can never be
  // allowed a larger step than FirstOrder; SSP-RK3 reaches further than AB3 on every scheme.
  CHECK(Muscl<VanLeer>::ab3_cfl_limit <= FirstOrder::ab3_cfl_limit);
  CHECK(Muscl<Minmod>::ab3_cfl_limit <= Muscl<VanLeer>::ab3_cfl_limit);
  CHECK(Muscl<VanLeer>::ssp_rk3_cfl_limit > Muscl<VanLeer>::ab3_cfl_limit);
  CHECK(FirstOrder::ssp_rk3_cfl_limit > FirstOrder::ab3_cfl_limit);
}

TEST_CASE("the branch-free van Leer slope equals the textbook 2 b f / (b + f) to the bit", "[fluid][reconstruction]") {
  // VanLeer is written without a branch so the face loop vectorises; for b, f of one sign its
  // numerator and denominator are exactly 2 b f and |b + f|, so the value must be identical (not
  // merely close) to the guarded formula, over many magnitudes, and 0 at extrema and zeros.
  const auto textbook = [](double b, double f) { return b * f > 0.0 ? 2.0 * b * f / (b + f) : 0.0; };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  int differing = 0;
  for (int n = 0; n < 200000; ++n) {
    const double b = std::ldexp(mantissa(rng), exponent(rng) / 2), f = std::ldexp(mantissa(rng), exponent(rng) / 2);
    differing += VanLeer{}(b, f) != textbook(b, f);
  }
  CHECK(differing == 0);
  CHECK(VanLeer{}(0.0, 0.0) == 0.0);
  CHECK(VanLeer{}(0.0, 2.0) == 0.0);
  CHECK(VanLeer{}(-1.0, 0.0) == 0.0);
  CHECK(std::isnan(VanLeer{}(std::nan(""), 1.0)));  // a NaN is not hidden as a zero slope
}
