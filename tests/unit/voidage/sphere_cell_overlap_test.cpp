// Exact sphere ∩ box volume (voidage/sphere_cell_overlap.hpp): SPEC §7 reference volumes,
// face/edge/vertex/inside/box-inside-sphere cases, random boxes against an independent
// numerical quadrature, and partition of unity over blocks of cells.
#include <fluidbed/voidage/sphere_cell_overlap.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace fluidbed;
using fluidbed::voidage::sphere_box_overlap;

namespace {

double sphere_volume_of(double R) { return 4.0 / 3.0 * M_PI * R * R * R; }

// Tanh-sinh quadrature of f on [a, b]: double-exponential nodes, exact for the algebraic
// endpoint singularities (sqrt) that the integrands below have at their breakpoints.
template <class F>
double tanh_sinh(F&& f, double a, double b) {
  if (!(b > a)) return 0.0;
  const double half = 0.5 * (b - a);
  const double h = 1.0 / 20.0;
  double sum = 0.0;
  for (int k = -70; k <= 70; ++k) {  // u in [-3.5, 3.5]: the weights beyond are below 1e-30
    const double u = k * h;
    const double q = 0.5 * M_PI * std::sinh(u);
    const double cq = std::cosh(q);
    const double w = 0.5 * M_PI * std::cosh(u) / (cq * cq);
    // 1 - |t| computed without cancellation: 1 - tanh|q| = 2/(exp(2|q|) + 1).
    const double one_minus = 2.0 / (std::exp(2.0 * std::fabs(q)) + 1.0);
    if (one_minus < 1e-300 || w < 1e-300) continue;
    const double x = q >= 0 ? b - half * one_minus : a + half * one_minus;
    if (!(x > a && x < b)) continue;
    sum += w * f(x);
  }
  return half * h * sum;
}

// Integrates f over [a, b] split at the given breakpoints.
template <class F>
double piecewise(F&& f, double a, double b, std::vector<double> points) {
  points.push_back(a);
  points.push_back(b);
  std::sort(points.begin(), points.end());
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double lo = std::max(a, points[i]), hi = std::min(b, points[i + 1]);
    if (hi > lo) sum += tanh_sinh(f, lo, hi);
  }
  return sum;
}

// Independent reference: V = int A(z) dz, A(z) = int over x of the length of [y0, y1] ∩ [-s, s],
// s = sqrt(r(z)^2 - x^2), r(z)^2 = R^2 - z^2; sphere at the origin. Both integrals are split at
// the topology changes (where a circle meets a box edge or corner).
double quadrature_overlap(double R, const Vec3& lo, const Vec3& hi) {
  auto area = [&](double z) {
    const double r2 = R * R - z * z;
    if (r2 <= 0) return 0.0;
    const double r = std::sqrt(r2);
    auto length = [&](double x) {
      const double s = std::sqrt(std::max(0.0, r2 - x * x));
      return std::max(0.0, std::min(hi[1], s) - std::max(lo[1], -s));
    };
    std::vector<double> xb;
    for (double y : {lo[1], hi[1]})
      if (std::fabs(y) < r) {
        xb.push_back(std::sqrt(r2 - y * y));
        xb.push_back(-std::sqrt(r2 - y * y));
      }
    return piecewise(length, std::max(lo[0], -r), std::min(hi[0], r), xb);
  };
  std::vector<double> zb;
  for (double x : {lo[0], hi[0]})
    for (double y : {lo[1], hi[1]}) {
      for (double q : {x * x, y * y, x * x + y * y})
        if (q < R * R) {
          zb.push_back(std::sqrt(R * R - q));
          zb.push_back(-std::sqrt(R * R - q));
        }
    }
  zb.push_back(0.0);
  return piecewise(area, std::max(lo[2], -R), std::min(hi[2], R), zb);
}

}  // namespace

TEST_CASE("SPEC §7 reference volumes to 1e-12 relative", "[voidage]") {
  struct Case {
    Vec3 centre;
    double R;
    Vec3 lo, hi;
    double V, fraction;
  };
  const double um = 1e-6;
  const Case cases[] = {
      {Vec3(0, 0, 0), 1, Vec3(0, 0, 0), Vec3(2, 2, 2), 0.523598775598299, 0.125},
      {Vec3(0, 0, 0), 1, Vec3(0.2, 0.3, -0.5), Vec3(2, 2, 0.4), 0.283221604967359, 0.067614177631},
      {Vec3(0, 0, 0), 1, Vec3(-0.6, -0.6, -0.6), Vec3(0.6, 0.6, 0.6), 1.72756876507766, 0.412426662740},
      {Vec3(0, 0, 0), 1, Vec3(0.3, -0.3, 0.2), Vec3(0.8, 0.5, 0.7), 0.191118623022004, 0.045626210356},
      {Vec3(0.9, 0.9, 0.9), 1, Vec3(0, 0, 0), Vec3(1, 1, 1), 0.746486410161533, 0.178210503192},
      {Vec3(0, 0, 0), 1, Vec3(0.5, -2, -0.25), Vec3(2, 2, 0.25), 0.296241946646963, 0.070722555240},
      {Vec3(30, 40, 20) * um, 75 * um, Vec3(0, 0, 0), Vec3(450, 600, 1250) * um, 7.98983168210834e-13, 0.452131984597},
      {Vec3(450, 600, 625) * um, 75 * um, Vec3(0, 0, 0), Vec3(450, 600, 1250) * um, 4.41786466911065e-13, 0.25},
  };
  int i = 0;
  for (const auto& c : cases) {
    INFO("case " << ++i);
    const double v = sphere_box_overlap(c.centre, c.R, c.lo, c.hi);
    // SPEC gives V to 15 digits from a 30-digit quadrature: 1e-12 relative leaves ~1000x margin.
    CHECK(v == Approx(c.V).epsilon(1e-12));
    CHECK(v / sphere_volume_of(c.R) == Approx(c.fraction).epsilon(1e-10));  // fractions printed to 12 digits
  }
}

TEST_CASE("face, edge, vertex, inside and box-inside-sphere cases", "[voidage]") {
  const double R = 0.7;
  const double V = sphere_volume_of(R);
  const Vec3 c(0.1, -0.2, 0.3);
  const Vec3 big(10, 10, 10);
  auto overlap = [&](const Vec3& lo, const Vec3& hi) { return sphere_box_overlap(c, R, lo, hi); };
  CHECK(overlap(c - big, c + big) == Approx(V).epsilon(1e-14));                            // inside
  CHECK(overlap(c - big, c + Vec3(0, 10, 10)) == Approx(V / 2).epsilon(1e-14));             // centre on a face
  CHECK(overlap(c - big, c + Vec3(0, 0, 10)) == Approx(V / 4).epsilon(1e-14));              // on an edge
  CHECK(overlap(c, c + big) == Approx(V / 8).epsilon(1e-14));                               // on a vertex
  CHECK(overlap(c + Vec3(R, -10, -10), c + big) == 0.0);                                    // touching
  CHECK(overlap(c + Vec3(2, 2, 2), c + Vec3(3, 3, 3)) == 0.0);                              // disjoint
  CHECK(overlap(c + Vec3(0.6, 0.6, 0.0), c + big) == 0.0);  // box corner region beyond the sphere
  // Box inside the sphere (farthest corner at distance sqrt(3)*0.3 = 0.52 < R).
  CHECK(overlap(c - Vec3(0.3, 0.3, 0.3), c + Vec3(0.3, 0.2, 0.1)) == Approx(0.6 * 0.5 * 0.4).epsilon(1e-13));
  // Spherical cap of height h cut by one face: pi h^2 (3R - h)/3.
  for (double h : {1e-3, 0.1, 0.35, 0.7, 1.0, 1.4}) {
    const double cap = M_PI * h * h * (3 * R - h) / 3;
    CHECK(overlap(c + Vec3(R - h, -10, -10), c + big) == Approx(cap).epsilon(1e-12).margin(1e-15 * V));
  }
  // Slab |x| < t through the centre: pi t (R^2 - t^2/3) * 2.
  const double t = 0.25;
  CHECK(overlap(c + Vec3(-t, -10, -10), c + Vec3(t, 10, 10)) == Approx(2 * M_PI * t * (R * R - t * t / 3)).epsilon(1e-13));
  // Quarter cap: cap beyond x = a, restricted to y > 0 (a plane through the centre): cap/2.
  const double a = 0.3, hc = R - a;
  CHECK(overlap(c + Vec3(a, 0, -10), c + big) == Approx(M_PI * hc * hc * (3 * R - hc) / 6).epsilon(1e-13));
  CHECK_THROWS_AS(sphere_box_overlap(c, 0.0, c - big, c + big), InvalidParameter);
  CHECK_THROWS_AS(sphere_box_overlap(c, R, c + big, c - big), InvalidParameter);
}

TEST_CASE("random boxes against an independent numerical quadrature", "[voidage]") {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(-1.2, 0.9), size(0.05, 1.6);
  const double R = 1.0;
  double worst = 0.0;
  int nonzero = 0;
  for (int n = 0; n < 60; ++n) {
    Vec3 lo(u(rng), u(rng), u(rng));
    const Vec3 hi = lo + Vec3(size(rng), size(rng), size(rng));
    const double exact = sphere_box_overlap(Vec3::Zero(), R, lo, hi);
    const double reference = quadrature_overlap(R, lo, hi);
    worst = std::max(worst, std::fabs(exact - reference));
    if (reference > 1e-3) ++nonzero;
    INFO("box " << lo.transpose() << " -- " << hi.transpose());
    // SPEC §7 found 3.3e-16 V_sphere; the quadrature here is good to ~1e-14, hence 1e-12 V.
    CHECK(std::fabs(exact - reference) <= 1e-12 * sphere_volume_of(R));
  }
  CHECK(nonzero >= 30);  // the sample really exercises partial overlaps
  WARN("max |closed form - quadrature| over 60 random boxes = " << worst / sphere_volume_of(R) << " V_sphere");
}

TEST_CASE("partition of unity over a block of cells", "[voidage]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  struct Setup {
    double R;
    Vec3 h;
  } setups[] = {{75e-6, Vec3(450e-6, 600e-6, 1250e-6)},  // the paper's grid (SPEC §7)
                {0.5, Vec3(0.3, 0.3, 0.3)}};             // a sphere wider than three cells
  for (const auto& s : setups) {
    for (int n = 0; n < 20; ++n) {
      // Centre within [1.5 h, 2.5 h] per axis; the block [(2 - half) h, (2 + half) h] holds the sphere.
      const Vec3 centre = s.h.cwiseProduct(Vec3(1.5 + u01(rng), 1.5 + u01(rng), 1.5 + u01(rng)));
      double total = 0.0;
      const int half = s.R > s.h.minCoeff() ? 4 : 2;
      for (int i = -half; i < half; ++i)
        for (int j = -half; j < half; ++j)
          for (int k = -half; k < half; ++k) {
            const Vec3 lo = s.h.cwiseProduct(Vec3(i, j, k) + Vec3(2, 2, 2));
            total += sphere_box_overlap(centre, s.R, lo, lo + s.h);
          }
      // SPEC §7: "exactly 1.0" of V_sphere; to 1e-12 (many signed terms summed).
      CHECK(total / sphere_volume_of(s.R) == Approx(1.0).epsilon(1e-12));
    }
  }
}

TEST_CASE("the two-cut wedge equals the general formula at c = 0, in every argument order", "[voidage]") {
  using fluidbed::voidage::detail::general_octant_wedge;
  using fluidbed::voidage::detail::two_cut_wedge;
  using fluidbed::voidage::detail::unit_octant_wedge;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int evaluated = 0;
  for (int s = 0; s < 2000; ++s) {
    // Cuts down to 1e-6 and up to the ball's edge (a^2 + b^2 -> 1), where the quotients of
    // the asin/acos arguments are most sensitive.
    const double a = s % 4 == 0 ? 1e-6 * u(rng) : u(rng), b = s % 5 == 0 ? 1e-6 * u(rng) : u(rng);
    if (!(a > 0.0 && b > 0.0 && a * a + b * b < 1.0)) continue;
    ++evaluated;
    const double general = general_octant_wedge(a, b, 0.0);
    // Both are sums of O(1) terms (at most pi) cancelling down to W <= pi/6: a few ulps of pi.
    CHECK(two_cut_wedge(a, b) == Approx(general).margin(1e-14));
    CHECK(unit_octant_wedge(a, b, 0.0) == two_cut_wedge(a, b));
    CHECK(unit_octant_wedge(a, 0.0, b) == two_cut_wedge(a, b));
    CHECK(unit_octant_wedge(0.0, a, b) == two_cut_wedge(a, b));
    CHECK(two_cut_wedge(b, a) == Approx(two_cut_wedge(a, b)).margin(1e-14));  // W is symmetric
  }
  CHECK(evaluated > 1000);
  // The edge through the centre: a quarter of the ball's octant pair, W(0+, 0+) -> pi/6.
  CHECK(two_cut_wedge(1e-12, 1e-12) == Approx(M_PI / 6).epsilon(1e-10));
}
