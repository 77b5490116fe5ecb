// batch_math::exp and ::log (core/batch_math.hpp) against libm over their domains, in units in
// the last place; and their special values. glibc's exp and log are within 1 ulp of the exact
// value, ours are built to be about as close (series truncated far below an ulp, a few
// roundings), so 2 ulp between the two is what both being right allows (measured: 1 ulp).
#include <fluidbed/core/batch_math.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

using namespace fluidbed;

namespace {
// |a - b| in units of the last place of b.
double ulps(double a, double b) { return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b)); }
}  // namespace

TEST_CASE("batch exp is within 2 ulp of libm over the normal range", "[core][batch_math]") {
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (const double span : {1e-8, 0.35, 1.0, 10.0, 100.0, 708.0}) {
    std::uniform_real_distribution<double> x(-span, span);
    for (int i = 0; i < 200000; ++i) {
      const double v = x(rng);
      worst = std::max(worst, ulps(batch_math::exp(v), std::exp(v)));
    }
  }
  // The ends of the range: near ln(DBL_MAX), where k = 1024 is applied in two steps, and near
  // ln(DBL_MIN).
  for (double v = 709.78; v < 709.7827128933839; v += 1e-7)
    worst = std::max(worst, ulps(batch_math::exp(v), std::exp(v)));
  for (double v = -708.39; v > -708.3964185322641; v -= 1e-7) worst = std::max(worst, ulps(batch_math::exp(v), std::exp(v)));
  INFO("worst " << worst << " ulp");
  CHECK(worst <= 2.0);
  CHECK(batch_math::exp(0.0) == 1.0);
  CHECK(batch_math::exp(-1.0) == Approx(std::exp(-1.0)).epsilon(1e-15));
}

TEST_CASE("batch exp's special values", "[core][batch_math]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(batch_math::exp(710.0) == inf);
  CHECK(batch_math::exp(inf) == inf);
  CHECK(batch_math::exp(-709.0) == 0.0);  // below the normal range: flushed (libm: 1.2e-308)
  CHECK(batch_math::exp(-inf) == 0.0);
  CHECK(std::isnan(batch_math::exp(std::numeric_limits<double>::quiet_NaN())));
}

TEST_CASE("batch log is within 2 ulp of libm over the normal numbers", "[core][batch_math]") {
  std::mt19937_64 rng(12);
  double worst = 0.0;
  // Mantissas around 1 (where log is small and relative error is hardest) and over the whole
  // exponent range.
  std::uniform_real_distribution<double> near1(0.9, 1.1), mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(-1022, 1023);
  for (int i = 0; i < 300000; ++i) {
    const double a = near1(rng), b = std::ldexp(mantissa(rng), exponent(rng));
    worst = std::max({worst, ulps(batch_math::log(a), std::log(a)), ulps(batch_math::log(b), std::log(b))});
  }
  for (double v = 1.0 - 1e-6; v < 1.0 + 1e-6; v += 1.37e-9) worst = std::max(worst, ulps(batch_math::log(v), std::log(v)));
  INFO("worst " << worst << " ulp");
  CHECK(worst <= 2.0);
  CHECK(batch_math::log(1.0) == 0.0);
  CHECK(batch_math::log(std::numeric_limits<double>::min()) == Approx(std::log(std::numeric_limits<double>::min())).epsilon(1e-15));
  CHECK(batch_math::log(std::numeric_limits<double>::max()) == Approx(std::log(std::numeric_limits<double>::max())).epsilon(1e-15));
}

TEST_CASE("batch log's special values", "[core][batch_math]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(batch_math::log(0.0) == -inf);
  CHECK(batch_math::log(inf) == inf);
  CHECK(std::isnan(batch_math::log(-1.0)));
  CHECK(std::isnan(batch_math::log(std::numeric_limits<double>::quiet_NaN())));
}
