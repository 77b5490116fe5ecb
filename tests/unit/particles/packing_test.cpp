// Packings: no pair closer than r_i + r_j + gap, every sphere inside the box with gap/2 to the
// walls, radii in range, the count honoured, deterministic for a seed, refusals; the lattice's
// layer structure and neighbour distances; the portable random number generator.
#include <fluidbed/particles/packing.hpp>
#include <fluidbed/search/linked_cells.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

using fluidbed::Index;
using fluidbed::InvalidParameter;
using fluidbed::Random;
using fluidbed::real;
using fluidbed::Vec3;
using fluidbed::particles::Lattice;
using fluidbed::particles::lattice_packing;
using fluidbed::particles::lattice_solid_fraction;
using fluidbed::particles::Packing;
using fluidbed::particles::PackingParams;
using fluidbed::particles::random_packing;

namespace {

constexpr real d_mean = 0.15e-3;     // the paper's particles
constexpr real d_half = 0.00625e-3;

PackingParams paper_params(Index count, real height, real gap) {
  PackingParams p;
  p.lower = Vec3(0.0, 0.0, 0.0);
  p.upper = Vec3(5.4e-3, height, 1.25e-3);
  p.count = count;
  p.mean_diameter = d_mean;
  p.diameter_half_width = d_half;
  p.gap = gap;
  p.seed = 7;
  return p;
}

// Smallest surface gap over all pairs (O(N^2), independent of the generators' own checks).
real smallest_gap(const Packing& packing) {
  real smallest = std::numeric_limits<real>::infinity();
  const Index n = packing.radius.size();
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 1; j < n; ++j)
      smallest = std::min(smallest, (packing.position.col(i) - packing.position.col(j)).norm() -
                                        packing.radius(i) - packing.radius(j));
  return smallest;
}

// Every sphere within the box with the wall clearance, every radius in range.
void check_bounds(const Packing& packing, const PackingParams& p) {
  REQUIRE(packing.position.cols() == p.count);
  REQUIRE(packing.radius.size() == p.count);
  bool inside = true, radii = true;
  // Rounding of a centre near a wall: 1e-15 m is far below any physical length here.
  const real tol = 1e-15;
  for (Index i = 0; i < p.count; ++i) {
    const real r = packing.radius(i);
    radii = radii && r >= 0.5 * (p.mean_diameter - p.diameter_half_width) &&
            r <= 0.5 * (p.mean_diameter + p.diameter_half_width);
    for (int a = 0; a < 3; ++a)
      inside = inside && packing.position(a, i) - r >= p.lower(a) + 0.5 * p.gap - tol &&
               packing.position(a, i) + r <= p.upper(a) - 0.5 * p.gap + tol;
  }
  CHECK(inside);
  CHECK(radii);
}

}  // namespace

TEST_CASE("splitmix64 matches the published reference and the generator is portable", "[packing]") {
  // Vigna's splitmix64.c from state 0 gives 0xe220a8397b1dcdaf first.
  std::uint64_t state = 0;
  CHECK(fluidbed::splitmix64(state) == 0xE220A8397B1DCDAFULL);
  Random a(42), b(42), c(43);
  bool same = true, differs = false;
  real sum = 0.0, lo = 1.0, hi = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const std::uint64_t x = a.next();
    same = same && x == b.next();
    differs = differs || x != c.next();
    const real u = a.uniform01();
    b.uniform01();
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  CHECK(same);
  CHECK(differs);
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  // Mean of U(0,1): 1/2 with standard error 1/sqrt(12 n) = 6.5e-4; 5 sigma.
  CHECK(std::abs(sum / n - 0.5) < 5.0 * 6.5e-4);
  for (int k = 0; k < 1000; ++k) CHECK(a.below(7) < 7);
}

TEST_CASE("random packing: no overlaps, inside the box, deterministic", "[packing]") {
  // 1100 spheres of d + gap = 0.16 mm in 2 x 4 x 1.25 mm: solid fraction (with gap) 0.236.
  PackingParams p = paper_params(1100, 4e-3, 0.01e-3);
  p.upper(0) = 2e-3;
  const Packing packing = random_packing(p);
  check_bounds(packing, p);
  // The gap holds up to rounding of the squared distances (relative 1e-12 of a diameter).
  CHECK(smallest_gap(packing) >= p.gap - 1e-12 * d_mean);
  const Packing again = random_packing(p);
  CHECK(again.position == packing.position);
  CHECK((again.radius == packing.radius).all());
  p.seed = 8;
  CHECK(random_packing(p).position != packing.position);
}

TEST_CASE("random packing refuses dense requests with a clear message", "[packing]") {
  // 0.35 > 0.30 with the gap counted.
  PackingParams p = paper_params(0, 4e-3, 0.0);
  const real per_sphere = fluidbed::pi / 6.0 * (d_mean * d_mean * d_mean + d_mean * d_half * d_half);
  p.count = static_cast<Index>(0.35 * (p.upper - p.lower).prod() / per_sphere);
  CHECK_THROWS_AS(random_packing(p), InvalidParameter);
  CHECK_THROWS_WITH(random_packing(p), Catch::Contains("packing count") && Catch::Contains("0.35") &&
                                           Catch::Contains("lattice_packing"));
  // A request under the limit that still cannot be placed in the allowed tries says how far it got.
  p.count = static_cast<Index>(0.29 * (p.upper - p.lower).prod() / per_sphere);
  p.max_attempts = 1;
  CHECK_THROWS_WITH(random_packing(p), Catch::Contains("placed only"));
}

TEST_CASE("simple cubic lattice fills whole layers from the bottom", "[packing]") {
  // Monodisperse d with gap g: spacing s = d + 2 g. A box 5.05 s x 10.02 s x 4.05 s holds 5 x 4
  // sites per layer; 67 spheres fill three layers and 7 sites of the fourth.
  const real d = 0.15e-3, g = 0.01e-3, s = d + 2 * g;
  PackingParams p;
  p.lower = Vec3(1e-3, -2e-3, 0.0);
  p.upper = p.lower + Vec3(5.05 * s, 10.02 * s, 4.05 * s);
  p.count = 67;
  p.mean_diameter = d;
  p.gap = g;
  p.lattice = Lattice::simple_cubic;
  const Packing packing = lattice_packing(p);
  check_bounds(packing, p);
  std::vector<int> per_layer(10, 0);
  for (Index i = 0; i < p.count; ++i) {
    const real layer = (packing.position(1, i) - p.lower(1) - 0.5 * s) / s;
    // Jitter is at most (s - g - d)/(2 sqrt 3) = 0.017 s per axis.
    REQUIRE(std::abs(layer - std::round(layer)) < 0.02);
    ++per_layer[static_cast<std::size_t>(std::lround(layer))];
  }
  CHECK(per_layer == std::vector<int>{20, 20, 20, 7, 0, 0, 0, 0, 0, 0});
  CHECK(smallest_gap(packing) >= g - 1e-12 * d);
  p.count = 10 * 20 + 1;
  CHECK_THROWS_WITH(lattice_packing(p), Catch::Contains("200 lattice sites"));
}

TEST_CASE("hexagonal lattice without jitter is close packed at the spacing", "[packing]") {
  // lattice_spacing = d + gap leaves no free space, so the sites are exact: every pair is at
  // least s apart and an interior sphere has the 12 neighbours of hexagonal close packing.
  const real d = 0.15e-3, g = 0.02e-3, s = d + g;
  PackingParams p;
  p.lower = Vec3::Zero();
  p.upper = Vec3(12.0 * s, 12.0 * s, 12.0 * s);
  p.count = 1400;
  p.mean_diameter = d;
  p.gap = g;
  p.lattice_spacing = s;
  const Packing packing = lattice_packing(p);
  check_bounds(packing, p);
  const real top = packing.position.row(1).maxCoeff();
  int interior = 0, twelve = 0;
  real closest = std::numeric_limits<real>::infinity();
  for (Index i = 0; i < p.count; ++i) {
    const Vec3 x = packing.position.col(i);
    int near = 0;
    for (Index j = 0; j < p.count; ++j) {
      if (j == i) continue;
      const real r = (packing.position.col(j) - x).norm();
      closest = std::min(closest, r);
      near += r < s * (1.0 + 1e-9);
    }
    const bool inner = (x.array() - p.lower.array()).minCoeff() > 1.5 * s &&
                       (p.upper.array() - x.array()).minCoeff() > 1.5 * s && x(1) < top - 1.5 * s;
    if (inner) {
      ++interior;
      twelve += near == 12;
    }
  }
  CHECK(closest >= s * (1.0 - 1e-12));
  REQUIRE(interior > 50);
  CHECK(twelve == interior);
  // Bulk fraction of close packing at s = d: pi / (3 sqrt 2).
  p.lattice_spacing = d;
  p.gap = 0.0;
  CHECK(lattice_solid_fraction(p) == Approx(fluidbed::pi / (3.0 * std::sqrt(2.0))).epsilon(1e-14));
}

TEST_CASE("the paper's 430,360 particles on a jittered lattice without overlaps", "[packing]") {
  // Spacing for a bulk solid fraction of 0.55 with the paper's polydispersity.
  PackingParams p = paper_params(430360, 0.25, 0.0);
  const real mean_cube = d_mean * (d_mean * d_mean + d_half * d_half);
  p.lattice_spacing = std::cbrt(std::sqrt(2.0) * fluidbed::pi / 6.0 * mean_cube / 0.55);
  p.gap = 0.2 * (p.lattice_spacing - p.max_diameter());  // the rest is free space for jitter
  REQUIRE(lattice_solid_fraction(p) == Approx(0.55));
  const Packing packing = lattice_packing(p);
  check_bounds(packing, p);
  // No pair within r_i + r_j + gap: a linked-cell search with a skin just below the gap finds none.
  fluidbed::search::Domain box;
  box.lower = p.lower;
  box.upper = p.upper;
  fluidbed::search::LinkedCells cells({p.gap * (1.0 - 1e-9)});
  cells.build(packing.position, packing.radius, box);
  CHECK(cells.pair_count() == 0);
  // Not a crystal: the vertical offsets from the layer planes have the variance of the uniform
  // jitter, E[w_i^2]/3 with w_i = (s - gap - d_i)/(2 sqrt 3). Over 430k spheres the sampling
  // error of that variance is 0.14 %; 2 % allows for it with a wide margin.
  const real s = p.spacing();
  const real step = s * std::sqrt(2.0 / 3.0);
  real offset_squared = 0.0, expected = 0.0;
  for (Index i = 0; i < p.count; ++i) {
    const real layer = std::round((packing.position(1, i) - p.lower(1) - 0.5 * s) / step);
    const real offset = packing.position(1, i) - (p.lower(1) + 0.5 * s + layer * step);
    offset_squared += offset * offset;
    const real w = (s - p.gap - 2.0 * packing.radius(i)) / (2.0 * std::sqrt(3.0));
    expected += w * w / 3.0;
  }
  CHECK(offset_squared / expected == Approx(1.0).epsilon(0.02));
  CHECK(lattice_packing(p).position == packing.position);
}

TEST_CASE("packing parameters are validated", "[packing]") {
  PackingParams p = paper_params(10, 1e-3, 0.0);
  p.validate();
  SECTION("half width") {
    p.diameter_half_width = d_mean;
    CHECK_THROWS_AS(p.validate(), InvalidParameter);
  }
  SECTION("gap") {
    p.gap = -1e-6;
    CHECK_THROWS_AS(p.validate(), InvalidParameter);
  }
  SECTION("box thinner than a sphere") {
    p.upper(2) = 0.1e-3;
    CHECK_THROWS_WITH(p.validate(), Catch::Contains("along z"));
  }
  SECTION("lattice spacing below d_max + gap") {
    p.lattice_spacing = d_mean;
    CHECK_THROWS_AS(lattice_packing(p), InvalidParameter);
  }
  SECTION("negative count") {
    p.count = -1;
    CHECK_THROWS_AS(random_packing(p), InvalidParameter);
  }
}
