// Adams–Bashforth: coefficients, convergence order (SPEC §6.2), ramp start, permutation, and the
// float ring (past rates stored as float, the sum in double).
#include <fluidbed/integrate/adams_bashforth.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <vector>

using fluidbed::real;
using fluidbed::integrate::AdamsBashforth;
using fluidbed::integrate::AdamsBashforthCoefficients;

namespace {

// Integrates y' = lambda y (as a real 2-vector for complex lambda) to T; returns |error|.
template <int Order, class Stored = real>
double decay_error(std::complex<double> lambda, double dt, bool exact_start) {
  const double T = 2.0;
  const int steps = static_cast<int>(std::lround(T / dt));
  AdamsBashforth<Order, Stored> stepper(2);
  auto exact = [&](double t) { return std::exp(lambda * t); };
  auto rate_of = [&](std::complex<double> y) { return lambda * y; };
  std::complex<double> y = 1.0;
  if (exact_start) {
    // History f_{-1}, f_{-2} from the exact solution at t = -dt, -2dt.
    std::vector<std::vector<real>> past;
    for (int k = 1; k < Order; ++k) {
      const auto f = rate_of(exact(-k * dt));
      past.push_back({f.real(), f.imag()});
    }
    std::vector<const real*> ptrs;
    for (auto& p : past) ptrs.push_back(p.data());
    stepper.seed_history(ptrs, dt);
  }
  for (int n = 0; n < steps; ++n) {
    const auto f = rate_of(y);
    real state[2] = {y.real(), y.imag()};
    const real rate[2] = {f.real(), f.imag()};
    stepper.advance(state, rate, dt);
    y = {state[0], state[1]};
  }
  return std::abs(y - exact(steps * dt));
}

template <int Order, class Stored = real>
double observed_order(std::complex<double> lambda, bool exact_start, double dt = 0.01) {
  const double e1 = decay_error<Order, Stored>(lambda, dt, exact_start);
  const double e2 = decay_error<Order, Stored>(lambda, dt / 2, exact_start);
  return std::log2(e1 / e2);
}

// y' = f(t) (no feedback from y) from 0 to T with AB3; the ring's type is the only difference.
template <class Stored>
double quadrature(double (*f)(double), double dt, int steps) {
  AdamsBashforth<3, Stored> stepper(1);
  real y = 0.0;
  for (int n = 0; n < steps; ++n) {
    const real rate = f(n * dt);
    stepper.advance(&y, &rate, dt);
  }
  return y;
}

}  // namespace

TEST_CASE("AB coefficients are consistent (sum to one)", "[integrate]") {
  auto sum = [](const auto& b) {
    double s = 0;
    for (double x : b) s += x;
    return s;
  };
  CHECK(sum(AdamsBashforthCoefficients<1>::b) == Approx(1.0).epsilon(1e-15));
  CHECK(sum(AdamsBashforthCoefficients<2>::b) == Approx(1.0).epsilon(1e-15));
  CHECK(sum(AdamsBashforthCoefficients<3>::b) == Approx(1.0).epsilon(1e-15));
  CHECK(sum(AdamsBashforthCoefficients<4>::b) == Approx(1.0).epsilon(1e-15));
  // The corrected eq. 13: (23, -16, 5)/12, not the paper's mis-indexed (23/12, -4/3, 5/12) shift.
  CHECK(AdamsBashforthCoefficients<3>::b[1] == Approx(-4.0 / 3.0));
}

TEST_CASE("AB3 converges at order 3 with an exact start and order 2 with the AB1/AB2 ramp", "[integrate]") {
  // SPEC §6.2: exact start -> 3.00, ramp -> 2.0 on y' = -y and y' = i y up to T = 2.
  // Tolerance 0.1 on the observed order: at dt = 0.01/0.005 the asymptotic regime is reached
  // to within a few per cent (the next error term is O(dt) relative).
  for (std::complex<double> lambda : {std::complex<double>(-1.0, 0.0), std::complex<double>(0.0, 1.0)}) {
    CHECK(observed_order<3>(lambda, true) == Approx(3.0).margin(0.1));
    CHECK(observed_order<3>(lambda, false) == Approx(2.0).margin(0.1));
  }
  CHECK(observed_order<2>(-1.0, true) == Approx(2.0).margin(0.1));
  CHECK(observed_order<4>(-1.0, true) == Approx(4.0).margin(0.15));
}

TEST_CASE("AB3 is unstable just beyond 6/11 on the negative real axis", "[integrate]") {
  // SPEC §6.1: stable for |z| <= 6/11. 2 % inside stays bounded, 2 % outside grows.
  auto grows = [](double z) {
    AdamsBashforth<3> s(1);
    real y = 1.0;
    for (int n = 0; n < 20000; ++n) {
      const real f = -z * y;  // lambda = -z, dt = 1
      s.advance(&y, &f, 1.0);
    }
    return std::abs(y) > 1.0;
  };
  CHECK_FALSE(grows(0.98 * 6.0 / 11.0));
  CHECK(grows(1.02 * 6.0 / 11.0));
}

TEST_CASE("AB history follows a permutation of the entities", "[integrate]") {
  // Two entities with different rates, integrated as (a, b) and as (b, a) after a swap.
  AdamsBashforth<3> s(2), t(2);
  real y[2] = {1.0, 2.0}, z[2] = {1.0, 2.0};
  for (int n = 0; n < 3; ++n) {
    const real f[2] = {-y[0], -3.0 * y[1]};
    s.advance(y, f, 0.1);
    const real g[2] = {-z[0], -3.0 * z[1]};
    t.advance(z, g, 0.1);
  }
  t.permute({1, 0}, 1);
  std::swap(z[0], z[1]);
  for (int n = 0; n < 3; ++n) {
    const real f[2] = {-y[0], -3.0 * y[1]};
    s.advance(y, f, 0.1);
    const real g[2] = {-3.0 * z[0], -z[1]};
    t.advance(z, g, 0.1);
  }
  CHECK(y[0] == z[1]);
  CHECK(y[1] == z[0]);
}

TEST_CASE("AB refuses a changed dt and a non-positive dt", "[integrate]") {
  AdamsBashforth<3> s(1);
  real y = 1.0, f = 0.0;
  CHECK_THROWS_AS(s.advance(&y, &f, 0.0), fluidbed::InvalidParameter);
  s.advance(&y, &f, 0.1);
  CHECK_THROWS_WITH(s.advance(&y, &f, 0.2), Catch::Contains("dt"));
  s.reset();
  CHECK_NOTHROW(s.advance(&y, &f, 0.2));
}

TEST_CASE("AB3 with a float ring: each past rate is rounded once, within its bound", "[integrate]") {
  STATIC_REQUIRE(sizeof(AdamsBashforth<3, float>::stored_type) == 4);
  const double dt = 1e-3;
  const int steps = 10000;  // to T = 10
  // Rates that float holds exactly (multiples of 1/8): the float ring gives the double ring's bits.
  auto exact_in_float = [](double t) { return std::floor(8.0 * std::sin(t)) / 8.0; };
  CHECK(quadrature<float>(+exact_in_float, dt, steps) == quadrature<double>(+exact_in_float, dt, steps));
  // cos(t): every stored rate is rounded by at most 2^-24 |f|, and AB3 weighs the past rates by
  // (16 + 5) / 12, so |y_float - y_double| <= steps dt (21/12) 2^-24 max|f| = 1.04e-6. The errors
  // have random signs, so the actual difference is far below the bound, but not zero.
  auto cosine = [](double t) { return std::cos(t); };
  const double difference = std::abs(quadrature<float>(+cosine, dt, steps) - quadrature<double>(+cosine, dt, steps));
  CHECK(difference <= steps * dt * (21.0 / 12.0) * std::ldexp(1.0, -24));
  CHECK(difference > 0.0);  // the ring really is float
}

TEST_CASE("AB3 with a float ring keeps order 3 while truncation dominates", "[integrate]") {
  // At dt = 0.04 / 0.02 AB3's truncation error at T = 2 (~1e-5 / 1e-6) is at least 10x the float
  // ring's rounding (~2 (21/12) 2^-24 ~ 2e-7), so the observed order moves by < 0.1 (the same
  // margin as above). Below dt ~ 0.005 the rounding floor takes over: a float ring buys memory,
  // not accuracy beyond ~1e-7 relative (docs/performance.md "Session 8").
  CHECK(observed_order<3, float>(-1.0, true, 0.04) == Approx(3.0).margin(0.1));
  CHECK(observed_order<3, float>(-1.0, true, 0.04) == Approx(observed_order<3, double>(-1.0, true, 0.04)).margin(0.02));
}
