// Drag laws (drag/*.hpp): SPEC §4 reference table, independent closed forms, Re -> 0 and
// eps -> 1 limits, the Ergun pressure-drop identity (SPEC §11) and argument checks.
#include <fluidbed/drag/drag_law.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::drag;

namespace {

// |value - printed| within half a unit of the printed value's last of `digits` significant digits
// (plus 1e-12 relative for the binary representation of the printed decimal).
bool matches_printed(double value, double printed, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::fabs(printed))) - (digits - 1));
  return std::fabs(value - printed) <= 0.5 * unit + 1e-12 * std::fabs(printed);
}

struct TableRow {
  double eps, re, stokes, ergun, wen_yu, gidaspow, di_felice, beetstra, f_beetstra;
};
// SPEC §4 reference table (beta* = beta d^2/mu; last column F_Beetstra).
const TableRow spec_table[] = {
    {0.4, 0.1, 10.8, 135.3, 126.2, 135.3, 130.0, 163.5, 37.8460},
    {0.4, 1, 10.8, 137.6, 140.8, 137.6, 129.8, 163.6, 37.8654},
    {0.4, 10, 10.8, 161.2, 211.8, 161.2, 145.7, 178.0, 41.1945},
    {0.4, 100, 10.8, 397.5, 557.0, 397.5, 389.1, 387.9, 89.7894},
    {0.6, 0.1, 7.2, 40.12, 28.74, 40.12, 29.35, 51.03, 11.8130},
    {0.6, 1, 7.2, 41.17, 32.06, 41.17, 31.54, 51.16, 11.8432},
    {0.6, 10, 7.2, 51.67, 48.21, 51.67, 41.01, 58.17, 13.4643},
    {0.6, 100, 7.2, 156.7, 126.8, 156.7, 109.5, 132.8, 30.7416},
    {0.9, 0.1, 1.8, 1.686, 2.453, 2.453, 2.484, 3.941, 2.4326},
    {0.9, 1, 1.8, 1.861, 2.737, 2.737, 2.874, 4.047, 2.4982},
    {0.9, 10, 1.8, 3.611, 4.116, 4.116, 4.329, 5.213, 3.2181},
    {0.9, 100, 1.8, 21.11, 10.83, 10.83, 11.56, 13.86, 8.5537},
};

// Independent closed forms, written as SPEC §4 prints them (beta* directly, not through F).
double ergun_ref(double e, double re) { return 150 * (1 - e) * (1 - e) / e + 1.75 * (1 - e) * re / e; }
double wen_yu_ref(double e, double re) {
  const double cd = re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
  return 0.75 * cd * (1 - e) * re * std::pow(e, -2.65);
}
double di_felice_ref(double e, double re) {
  // From the force per particle f = C_D0 (pi d^2/8) rho eps^2 |w| w eps^-chi and
  // beta = f (1 - eps)/(V_p |w|): beta* = 0.75 C_D0 (1-eps) eps^(1-chi) Re.
  const double cd0 = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
  return 0.75 * cd0 * (1 - e) * std::pow(e, 1 - chi) * re;
}
double beetstra_ab_ref(double e, double re) {  // the corrected paper eqs. 7-9 (A/B form)
  const double A = 180 + 18 * std::pow(e, 4) * (1 + 1.5 * std::sqrt(1 - e)) / (1 - e);
  const double B = 0.30975 * (1 / e + 3 * e * (1 - e) + 8.4 * std::pow(re, -0.343)) /
                   (1 + std::pow(10.0, 3 * (1 - e)) * std::pow(re, 2 * e - 2.5));
  return A * (1 - e) * (1 - e) / e + B * (1 - e) * re / e;
}

}  // namespace

TEST_CASE("superficial Reynolds number (SPEC §4 conventions)", "[drag]") {
  // Paper particle at U = 0.0085 m/s superficial, eps 0.4: interstitial slip U/eps, Re = 0.0800.
  const double re = superficial_reynolds(1.13, 150e-6, 0.4, 0.0085 / 0.4, 1.8e-5);
  CHECK(re == Approx(1.13 * 150e-6 * 0.0085 / 1.8e-5).epsilon(1e-15));
  CHECK(matches_printed(re, 0.08004, 4));
  // SPEC §4: beta = 1.308e5 kg m^-3 s^-1 for Beetstra at eps 0.4, Re 0.08.
  CHECK(matches_printed(beta(Beetstra{}, 0.4, 0.08, 1.8e-5, 150e-6), 1.308e5, 4));
}

TEST_CASE("SPEC §4 reference table, every law to its printed 4 digits", "[drag]") {
  for (const auto& r : spec_table) {
    INFO("eps = " << r.eps << ", Re = " << r.re);
    CHECK(matches_printed(Stokes{}.dimensionless_beta(r.eps, r.re), r.stokes, 4));
    CHECK(matches_printed(Ergun{}.dimensionless_beta(r.eps, r.re), r.ergun, 4));
    CHECK(matches_printed(WenYu{}.dimensionless_beta(r.eps, r.re), r.wen_yu, 4));
    CHECK(matches_printed(Gidaspow{}.dimensionless_beta(r.eps, r.re), r.gidaspow, 4));
    CHECK(matches_printed(DiFelice{}.dimensionless_beta(r.eps, r.re), r.di_felice, 4));
    CHECK(matches_printed(Beetstra{}.dimensionless_beta(r.eps, r.re), r.beetstra, 4));
    // F column: 1e-5 relative, but it is printed with 4 decimals, so for F < 5 the rounding of
    // the print (half a unit, 5e-5) is the tighter honest bound.
    const double f_tol = std::max(1e-5 * r.f_beetstra, 0.5e-4);
    CHECK(std::fabs(Beetstra{}.normalized_drag(r.eps, r.re) - r.f_beetstra) <= f_tol);
    CHECK(std::fabs(normalized_drag_from_beta(Beetstra{}.dimensionless_beta(r.eps, r.re), r.eps) - r.f_beetstra) <=
          f_tol);
  }
}

TEST_CASE("laws agree with independent closed forms to 1e-10 (SPEC §4)", "[drag]") {
  // Different algebraic routes (F form in the library, beta* / A-B / force form here): only
  // rounding separates them, so 1e-10 relative is the SPEC's suggested tolerance.
  for (double e : {0.3, 0.36, 0.4, 0.45, 0.6, 0.79, 0.9, 0.99}) {
    for (double re : {1e-6, 1e-3, 0.08, 0.5, 1.0, 3.0, 20.0, 500.0, 999.0, 2000.0}) {
      INFO("eps = " << e << ", Re = " << re);
      CHECK(Stokes{}.dimensionless_beta(e, re) == Approx(18 * (1 - e)).epsilon(1e-12));
      CHECK(Ergun{}.dimensionless_beta(e, re) == Approx(ergun_ref(e, re)).epsilon(1e-10));
      CHECK(WenYu{}.dimensionless_beta(e, re) == Approx(wen_yu_ref(e, re)).epsilon(1e-10));
      CHECK(DiFelice{}.dimensionless_beta(e, re) == Approx(di_felice_ref(e, re)).epsilon(1e-10));
      CHECK(Beetstra{}.dimensionless_beta(e, re) == Approx(beetstra_ab_ref(e, re)).epsilon(1e-10));
      const double g = e < 0.8 ? ergun_ref(e, re) : wen_yu_ref(e, re);
      CHECK(Gidaspow{}.dimensionless_beta(e, re) == Approx(g).epsilon(1e-10));
      const double w = 0.5 + std::atan(262.5 * ((1 - e) - 0.2)) / M_PI;
      CHECK(GidaspowSmooth{}.dimensionless_beta(e, re) ==
            Approx(w * ergun_ref(e, re) + (1 - w) * wen_yu_ref(e, re)).epsilon(1e-10));
    }
  }
}

TEST_CASE("Re = 0 is finite and equals the Re -> 0 limit", "[drag]") {
  for (double e : {0.3, 0.4, 0.6, 0.9, 1.0}) {
    INFO("eps = " << e);
    const double phi = 1 - e;
    // Exact Stokes-flow values of each law (the limits of SPEC §4's formulas):
    CHECK(Stokes{}.normalized_drag(e, 0.0) == Approx(1 / e).epsilon(1e-15));
    CHECK(Ergun{}.normalized_drag(e, 0.0) == Approx(150 * phi / (18 * e * e)).margin(1e-15));
    CHECK(WenYu{}.normalized_drag(e, 0.0) == Approx(std::pow(e, -3.65)).epsilon(1e-15));
    CHECK(DiFelice{}.normalized_drag(e, 0.0) == Approx(0.96 * std::pow(e, -3.7)).epsilon(1e-15));
    CHECK(Beetstra{}.normalized_drag(e, 0.0) ==
          Approx(10 * phi / (e * e) + e * e * (1 + 1.5 * std::sqrt(phi))).epsilon(1e-15));
    // Continuity: F(1e-14) - F(0) is O(Re^0.657) for Beetstra/Wen-Yu, O(sqrt Re) for Di Felice.
    auto continuous = [&](auto law) {
      const double f0 = law.normalized_drag(e, 0.0), f1 = law.normalized_drag(e, 1e-14);
      return std::isfinite(f0) && std::fabs(f1 - f0) <= 1e-6 * std::fabs(f0) + 1e-12;
    };
    CHECK(continuous(Stokes{}));
    CHECK(continuous(Ergun{}));
    CHECK(continuous(WenYu{}));
    CHECK(continuous(Gidaspow{}));
    CHECK(continuous(GidaspowSmooth{}));
    CHECK(continuous(DiFelice{}));
    CHECK(continuous(Beetstra{}));
  }
}

TEST_CASE("isolated sphere limit F(eps -> 1, Re -> 0): which laws reach 1", "[drag]") {
  // F - 1 = O(sqrt(1 - eps)) for Beetstra (the 1.5 sqrt(phi) term), O(Re^0.657) for Wen-Yu.
  const double e = 1 - 1e-12, re = 1e-12;
  // Laws that contain the isolated Stokes sphere: F -> 1.
  CHECK(Stokes{}.normalized_drag(1.0, 0.0) == 1.0);
  CHECK(WenYu{}.normalized_drag(1.0, 0.0) == 1.0);
  CHECK(Gidaspow{}.normalized_drag(1.0, 0.0) == 1.0);
  CHECK(Beetstra{}.normalized_drag(1.0, 0.0) == Approx(1.0).epsilon(1e-15));
  CHECK(Stokes{}.normalized_drag(e, re) == Approx(1.0).epsilon(1e-8));
  CHECK(WenYu{}.normalized_drag(e, re) == Approx(1.0).epsilon(1e-6));
  CHECK(Beetstra{}.normalized_drag(e, re) == Approx(1.0).epsilon(2e-6));
  // Those that do not: Di Felice's Dallavalle C_D0 gives 4.8^2/24 = 0.96; the smooth Gidaspow
  // blend keeps the atan tail w(0) = 1/2 - atan(52.5)/pi of Ergun (whose F -> 0); Ergun -> 0.
  CHECK(DiFelice{}.normalized_drag(1.0, 0.0) == Approx(0.96).epsilon(1e-15));
  CHECK(DiFelice{}.normalized_drag(e, re) == Approx(0.96).epsilon(1e-6));
  const double w0 = 0.5 - std::atan(52.5) / M_PI;
  CHECK(GidaspowSmooth{}.normalized_drag(1.0, 0.0) == Approx(1 - w0).epsilon(1e-14));
  CHECK(GidaspowSmooth{}.normalized_drag(1.0, 0.0) == Approx(0.993938).epsilon(1e-6));
  CHECK(Ergun{}.normalized_drag(1.0, 0.0) == 0.0);
}

TEST_CASE("Ergun law reproduces the classical Ergun pressure drop (SPEC §4, §11)", "[drag]") {
  // -dp/dx = beta (u - v)/eps with u - v = U/eps; SPEC §11 values printed to 6 digits.
  struct Case {
    double d, eps, U, dp_per_length;
  } cases[] = {{150e-6, 0.40, 0.005, 3378.09}, {1.2e-3, 0.40, 0.2, 2727.34}, {1e-3, 0.38, 0.1, 2114.89}};
  const double rho = 1.13, mu = 1.8e-5;
  for (const auto& c : cases) {
    const double slip = c.U / c.eps;
    const double re = superficial_reynolds(rho, c.d, c.eps, slip, mu);
    const double dp = beta(Ergun{}, c.eps, re, mu, c.d) * slip / c.eps;
    const double classical = 150 * std::pow(1 - c.eps, 2) * mu * c.U / (std::pow(c.eps, 3) * c.d * c.d) +
                             1.75 * (1 - c.eps) * rho * c.U * c.U / (std::pow(c.eps, 3) * c.d);
    CHECK(dp == Approx(classical).epsilon(1e-13));
    CHECK(matches_printed(dp, c.dp_per_length, 6));
  }
  CHECK(matches_printed(3378.09 * 0.049, 165.53, 5));  // SPEC: 165.53 Pa over 0.049 m
}

TEST_CASE("Gidaspow switch and smooth blend", "[drag]") {
  const double re = 0.1;
  CHECK(Gidaspow{}.dimensionless_beta(0.8 - 1e-12, re) == Approx(Ergun{}.dimensionless_beta(0.8 - 1e-12, re)));
  CHECK(Gidaspow{}.dimensionless_beta(0.8, re) == WenYu{}.dimensionless_beta(0.8, re));
  // The switch is discontinuous (SPEC §4): at Re = 0.1 Ergun is 15 % above Wen-Yu at eps = 0.8.
  CHECK(Ergun{}.dimensionless_beta(0.8, re) / WenYu{}.dimensionless_beta(0.8, re) > 1.1);
  const GidaspowSmooth smooth;
  CHECK(smooth.ergun_weight(0.8) == Approx(0.5).margin(1e-13));  // (1 - 0.8) - 0.2 = -5.6e-17
  // The atan tail: w(eps 0.4) = 1/2 + atan(105)/pi = 0.99697, so 0.3 % Wen-Yu remains.
  CHECK(smooth.ergun_weight(0.4) == Approx(0.5 + std::atan(105.0) / M_PI).epsilon(1e-14));
  CHECK(smooth.ergun_weight(0.4) > 0.996);
  CHECK(smooth.ergun_weight(0.99) < 0.0065);
  // The blend is continuous across 0.8.
  CHECK(smooth.dimensionless_beta(0.8 - 1e-9, re) == Approx(smooth.dimensionless_beta(0.8 + 1e-9, re)).epsilon(1e-6));
  Gidaspow::Params moved;
  moved.switch_voidage = 0.7;
  CHECK(Gidaspow(moved).dimensionless_beta(0.75, re) == WenYu{}.dimensionless_beta(0.75, re));
}

TEST_CASE("Beetstra's two Re branches join at Re = 1", "[drag]") {
  for (double e : {0.35, 0.5, 0.9, 1.0})
    CHECK(Beetstra{}.normalized_drag(e, 1.0 - 1e-13) == Approx(Beetstra{}.normalized_drag(e, 1.0 + 1e-13)).epsilon(1e-11));
}

TEST_CASE("parameter checks", "[drag]") {
  Ergun::Params e;
  e.viscous_constant = 0;
  CHECK_THROWS_AS(Ergun(e), InvalidParameter);
  Gidaspow::Params g;
  g.switch_voidage = 1.5;
  CHECK_THROWS_AS(Gidaspow(g), InvalidParameter);
  GidaspowSmooth::Params s;
  s.blend_slope = -1;
  CHECK_THROWS_AS(GidaspowSmooth(s), InvalidParameter);
  WenYu::Params w;
  w.newton_cd = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(WenYu(w), InvalidParameter);
  CHECK_THROWS_AS(normalized_drag_from_beta(1.0, 1.0), InvalidParameter);
}

TEMPLATE_LIST_TEST_CASE("drag law contract", "[drag]", AllDragLaws) {
  const TestType law{};
  INFO(TestType::name);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // Domain eps in (0, 1], Re >= 0: everything else throws, nothing is clamped.
  CHECK_THROWS_AS(law.dimensionless_beta(0.0, 1.0), InvalidParameter);
  CHECK_THROWS_AS(law.dimensionless_beta(-0.1, 1.0), InvalidParameter);
  CHECK_THROWS_AS(law.dimensionless_beta(1.0 + 1e-12, 1.0), InvalidParameter);
  CHECK_THROWS_AS(law.dimensionless_beta(nan, 1.0), InvalidParameter);
  CHECK_THROWS_AS(law.normalized_drag(0.5, -1e-3), InvalidParameter);
  CHECK_THROWS_AS(law.normalized_drag(0.5, nan), InvalidParameter);
  CHECK_THROWS_AS(law.normalized_drag(0.5, inf), InvalidParameter);
  for (double e : {0.05, 0.2, 0.36, 0.4, 0.45, 0.6, 0.8, 0.95, 1.0})
    for (double re : {0.0, 1e-300, 1e-12, 1e-3, 0.08, 1.0, 10.0, 999.999, 1000.0, 1e5, 1e8}) {
      INFO("eps = " << e << ", Re = " << re);
      const double f = law.normalized_drag(e, re);
      const double b = law.dimensionless_beta(e, re);
      CHECK(std::isfinite(f));
      CHECK(f >= 0.0);
      CHECK(b == Approx(18 * e * (1 - e) * f).epsilon(1e-14).margin(1e-300));
      CHECK(beta(law, e, re, 1.8e-5, 150e-6) == Approx(b * 1.8e-5 / (150e-6 * 150e-6)).epsilon(1e-14).margin(1e-300));
      CHECK(particle_drag_coefficient(law, e, re, 1.8e-5, 150e-6) ==
            Approx(3 * M_PI * 1.8e-5 * 150e-6 * e * f).epsilon(1e-14).margin(1e-300));
    }
  // Positive drag wherever there are solids (the Stokes-limit forms are all > 0 for eps < 1).
  CHECK(law.dimensionless_beta(0.4, 0.0) > 0.0);
}

// The vectorised batch (core/batch_math.hpp's exp and log, both forms of the inertial term as one
// with selects) against the scalar law, which uses libm. exp and log are each within 1 ulp of
// libm; a power Re^a = exp(a log Re) turns log's absolute error (~1 ulp of |log Re| <= 16) into
// a relative one times a <= 2.5, so the two laws may differ by some 1e-15 relative: 1e-14 allows it.
TEST_CASE("Beetstra's batch evaluation agrees with the scalar law", "[drag]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> eps_draw(0.25, 1.0), log10_re(-12.0, 4.0), near1(0.99, 1.01);
  const Index n = 100003;  // not a multiple of the vector width
  std::vector<double> eps(n), re(n), out(n);
  for (Index i = 0; i < n; ++i) {
    eps[i] = i % 97 == 0 ? 1.0 : eps_draw(rng);
    re[i] = i % 89 == 0 ? 0.0 : (i % 7 == 0 ? near1(rng) : std::pow(10.0, log10_re(rng)));
  }
  re[5] = 1.0;  // the branch point itself
  const Beetstra law;
  law.normalized_drag_batch(eps.data(), re.data(), out.data(), n);
  double worst = 0.0;
  for (Index i = 0; i < n; ++i) {
    const double scalar = law.normalized_drag(eps[i], re[i]);
    worst = std::max(worst, std::abs(out[i] - scalar) / scalar);
    if (re[i] == 0.0) REQUIRE(out[i] == scalar);  // the viscous term alone, the same operations
  }
  INFO("worst relative difference " << worst);
  CHECK(worst < 1e-14);
  // Invalid arguments throw as the scalar law does.
  eps[40] = 1.2;
  CHECK_THROWS_WITH(law.normalized_drag_batch(eps.data(), re.data(), out.data(), n), Catch::Contains("voidage"));
  eps[40] = 0.5;
  re[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(law.normalized_drag_batch(eps.data(), re.data(), out.data(), n), Catch::Contains("Reynolds"));
}
