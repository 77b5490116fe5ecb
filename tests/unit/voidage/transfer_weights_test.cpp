// Voidage schemes (ExactOverlap, Centroid, Divided) and the voidage field: partition of unity,
// conservation of particle volume (bounded, periodic and 2-D grids, spheres partly outside),
// agreement of ExactOverlap with the closed-form overlap, fast paths, eps <= 1, the floor.
#include <fluidbed/voidage/centroid.hpp>
#include <fluidbed/voidage/divided.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>
#include <fluidbed/voidage/threaded_build.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <random>

using namespace fluidbed;
using namespace fluidbed::voidage;
using fluid::Grid;

namespace {

Grid make_grid(std::array<Index, 3> cells, Vec3 spacing, std::array<bool, 3> periodic = {false, false, false}) {
  Grid g;
  g.cells = cells;
  g.spacing = spacing;
  g.origin = Vec3(-0.001, 0.002, 0.0005);
  g.periodic = periodic;
  return g;
}

// N spheres of radius in [rmin, rmax] with centres anywhere in [lo - margin, hi + margin].
void random_spheres(const Grid& g, Index n, double rmin, double rmax, double margin, unsigned seed, Matrix3X& x,
                    ArrayX& r) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1), ur(rmin, rmax);
  x.resize(3, n);
  r.resize(n);
  for (Index p = 0; p < n; ++p) {
    r(p) = ur(rng);
    for (int a = 0; a < 3; ++a) {
      const double lo = g.origin[a] - margin * r(p), hi = g.upper()[a] + margin * r(p);
      x(a, p) = lo + (hi - lo) * u01(rng);
    }
  }
}

// Plain loops: GCC 12 warns (falsely, -Wmaybe-uninitialized) inside Eigen's AVX-512 reductions.
double sum_of(const ArrayX& a) {
  double s = 0.0;
  for (Index i = 0; i < a.size(); ++i) s += a(i);
  return s;
}
double max_of(const ArrayX& a) {
  double m = -std::numeric_limits<double>::infinity();
  for (Index i = 0; i < a.size(); ++i) m = std::max(m, a(i));
  return m;
}
double min_of(const ArrayX& a) { return -max_of(-a); }

void check_partition(const TransferWeights& w, Index particles, Index cells) {
  REQUIRE(w.particle_count() == particles);
  REQUIRE(w.offsets.front() == 0);
  REQUIRE(w.offsets.back() == static_cast<Index>(w.cells.size()));
  for (Index p = 0; p < particles; ++p) {
    double sum = 0.0;
    REQUIRE(w.end(p) > w.begin(p));
    for (Index k = w.begin(p); k < w.end(p); ++k) {
      REQUIRE(w.cell(k) >= 0);
      REQUIRE(w.cell(k) < cells);
      REQUIRE(w.weight(k) > 0.0);
      sum += w.weight(k);
    }
    CHECK(sum == Approx(1.0).epsilon(1e-14));  // a division by the total: a few ulps
  }
}

// Solids volume on the grid against sum_p V_p: from the raw sum, and from eps where no cell
// reached the floor (big spheres in small cells over-pack some cells in these tests).
void check_volume_conserved(const Grid& g, const TransferWeights& w, const ArrayX& r) {
  const ArrayX vp = sphere_volumes(r);
  ArrayX eps;
  const auto report = voidage_field(g, w, vp, eps, VoidageFieldParams{1e-9});
  CHECK(report.solids_volume == Approx(sum_of(vp)).epsilon(1e-13));
  if (report.ok()) CHECK(sum_of((1.0 - eps) * g.cell_volume()) == Approx(sum_of(vp)).epsilon(1e-12));
  CHECK(max_of(eps) <= 1.0);
}

std::map<Index, double> as_map(const TransferWeights& w, Index p) {
  std::map<Index, double> m;
  for (Index k = w.begin(p); k < w.end(p); ++k) m[w.cell(k)] += w.weight(k);
  return m;
}

}  // namespace

TEMPLATE_TEST_CASE("every scheme: partition of unity and conserved particle volume", "[voidage]", ExactOverlap,
                   Centroid, Divided) {
  const TestType scheme{};
  INFO(TestType::name);
  Matrix3X x;
  ArrayX r;
  TransferWeights w;
  SECTION("bounded 3-D grid, spheres up to 1.2 cell widths, some partly outside") {
    const Grid g = make_grid({5, 4, 3}, Vec3(1e-3, 1.2e-3, 0.9e-3));
    // Centres up to 0.55 R beyond a wall (even at a corner, sqrt(3) 0.55 < 1: still overlapping).
    random_spheres(g, 400, 0.1e-3, 1.1e-3, 0.55, 11, x, r);
    scheme.build(g, x, r, w);
    check_partition(w, 400, g.cell_count());
    check_volume_conserved(g, w, r);
  }
  SECTION("periodic in x and z, spheres across the periodic faces") {
    const Grid g = make_grid({6, 3, 4}, Vec3(1e-3, 1e-3, 1e-3), {true, false, true});
    random_spheres(g, 300, 0.1e-3, 0.9e-3, 0.55, 12, x, r);
    scheme.build(g, x, r, w);
    check_partition(w, 300, g.cell_count());
    check_volume_conserved(g, w, r);
  }
  SECTION("the paper's 2-D grid: 0.45 x 0.6 x 1.25 mm cells, one across the depth") {
    const Grid g = make_grid({12, 10, 1}, Vec3(0.45e-3, 0.6e-3, 1.25e-3));
    random_spheres(g, 500, 75e-6, 75e-6, 0.5, 13, x, r);
    scheme.build(g, x, r, w);
    check_partition(w, 500, g.cell_count());
    check_volume_conserved(g, w, r);
  }
  SECTION("bad input") {
    const Grid g = make_grid({3, 3, 3}, Vec3(1e-3, 1e-3, 1e-3));
    x = Matrix3X::Zero(3, 1);
    r = ArrayX::Constant(1, 1e-4);
    x.col(0) = g.origin + Vec3(-0.5e-3, 1e-3, 1e-3);  // wholly outside the x = lo wall
    CHECK_THROWS_AS(scheme.build(g, x, r, w), RunAborted);
    x(0, 0) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(scheme.build(g, x, r, w), RunAborted);
    x.col(0) = g.origin + Vec3(1e-3, 1e-3, 1e-3);
    r(0) = 0.0;
    CHECK_THROWS_AS(scheme.build(g, x, r, w), InvalidParameter);
    r = ArrayX::Constant(2, 1e-4);
    CHECK_THROWS_AS(scheme.build(g, x, r, w), InvalidParameter);  // size mismatch
  }
}

TEMPLATE_TEST_CASE("every scheme: threads give the one-thread weights bit for bit", "[voidage]", ExactOverlap, Centroid,
                   Divided) {
  // The threaded build runs Scheme::build_range on contiguous particle ranges and joins them in
  // particle order; a particle's weights depend on it alone, so only exact equality is right.
  const TestType scheme{};
  INFO(TestType::name);
  const Grid g = make_grid({12, 10, 1}, Vec3(0.45e-3, 0.6e-3, 1.25e-3), {true, false, false});
  Matrix3X x;
  ArrayX r;
  const Index n = 2 * ThreadedWeightBuilder::parallel_threshold + 17;  // ranges of unequal length
  random_spheres(g, n, 70e-6, 80e-6, 0.5, 21, x, r);
  TransferWeights serial, threaded;
  scheme.build(g, x, r, serial);
  ThreadedWeightBuilder builder;
  for (int threads : {2, 3, 7}) {
    INFO("threads " << threads);
    builder.build(scheme, g, x, r, threaded, threads);
    CHECK(threaded.offsets == serial.offsets);
    CHECK(threaded.cells == serial.cells);
    CHECK(threaded.weights == serial.weights);
  }
  // A particle wholly outside the grid in the last range: the error reaches the caller.
  x(1, n - 1) = g.origin[1] - 1e-3;
  CHECK_THROWS_AS(builder.build(scheme, g, x, r, threaded, 3), RunAborted);
}

TEMPLATE_TEST_CASE("every scheme: a grid beyond the weights' 32-bit cell indices is refused", "[voidage]", ExactOverlap,
                   Centroid, Divided) {
  // 2^11 x 2^11 x 2^10 = 2^32 cells, twice what a signed 32-bit index can count. Refused, by
  // name, before any weight is written (nothing of the size of the grid is allocated).
  const TestType scheme{};
  INFO(TestType::name);
  const Grid g = make_grid({2048, 2048, 1024}, Vec3(1e-3, 1e-3, 1e-3));
  // Enough particles for the threaded builder to take its parallel path.
  const Index n = ThreadedWeightBuilder::parallel_threshold;
  const Matrix3X x = (g.origin + Vec3(0.5e-3, 0.5e-3, 0.5e-3)).replicate(1, n);
  const ArrayX r = ArrayX::Constant(n, 0.1e-3);
  TransferWeights w;
  CHECK_THROWS_WITH(scheme.build(g, x, r, w), Catch::Contains("grid cell count"));
  ThreadedWeightBuilder builder;
  CHECK_THROWS_WITH(builder.build(scheme, g, x, r, w, 2), Catch::Contains("grid cell count"));
  // The largest count that fits is accepted by the entry check, one more is not.
  CHECK_NOTHROW(check_weight_count(static_cast<std::size_t>(max_weight_index)));
  CHECK_THROWS_WITH(check_weight_count(static_cast<std::size_t>(max_weight_index) + 1), Catch::Contains("32-bit offsets"));
}

TEST_CASE("ExactOverlap weights are the closed-form overlaps", "[voidage]") {
  const Grid g = make_grid({4, 4, 4}, Vec3(1e-3, 0.8e-3, 1.1e-3));
  // A sphere across a vertex, one across an edge only, one across a face only, one inside.
  Matrix3X x(3, 4);
  x.col(0) = g.origin + Vec3(2e-3, 1.6e-3, 2.2e-3) + Vec3(0.1e-3, -0.05e-3, 0.02e-3);
  x.col(1) = g.origin + Vec3(1e-3, 0.8e-3, 0.55e-3) + Vec3(0.2e-3, 0.1e-3, 0.0);
  x.col(2) = g.origin + Vec3(3e-3, 2.0e-3, 1.65e-3) + Vec3(0.15e-3, 0.0, 0.0);
  x.col(3) = g.origin + Vec3(0.5e-3, 0.4e-3, 0.55e-3);
  const ArrayX r = ArrayX::Constant(4, 0.3e-3);
  TransferWeights w;
  ExactOverlap{}.build(g, x, r, w);
  const Index expected_cells[4] = {8, 4, 2, 1};
  for (Index p = 0; p < 4; ++p) {
    INFO("particle " << p);
    CHECK(w.end(p) - w.begin(p) == expected_cells[p]);
    const double vp = sphere_volume(r(p));
    for (Index k = w.begin(p); k < w.end(p); ++k) {
      const auto ijk = g.triple(w.cell(k));
      const Vec3 lo = g.cell_lower(ijk[0], ijk[1], ijk[2]);
      CHECK(w.weight(k) == Approx(sphere_box_overlap(x.col(p), r(p), lo, lo + g.spacing) / vp).epsilon(1e-12));
    }
  }
}

TEST_CASE("ExactOverlap: periodic images, walls and fast paths", "[voidage]") {
  SECTION("a sphere across a periodic face equals the same sphere shifted by one period") {
    const Grid g = make_grid({5, 5, 5}, Vec3(1e-3, 1e-3, 1e-3), {true, true, true});
    Matrix3X x(3, 2);
    x.col(0) = g.origin + Vec3(0.1e-3, 4.9e-3, 2.5e-3);  // straddles x = lo and y = hi
    x.col(1) = x.col(0) + Vec3(5e-3, -5e-3, 0);           // the same sphere, one period away
    const ArrayX r = ArrayX::Constant(2, 0.35e-3);
    TransferWeights w;
    ExactOverlap{}.build(g, x, r, w);
    const auto a = as_map(w, 0), b = as_map(w, 1);
    REQUIRE(a.size() == 4);
    REQUIRE(a.size() == b.size());
    for (const auto& [cell, weight] : a) CHECK(b.at(cell) == Approx(weight).epsilon(1e-9));
  }
  SECTION("a sphere partly outside a wall keeps its volume, renormalised over in-grid cells") {
    const Grid g = make_grid({3, 3, 3}, Vec3(1e-3, 1e-3, 1e-3));
    Matrix3X x(3, 1);
    const double R = 0.3e-3;
    x.col(0) = g.origin + Vec3(-0.1e-3, 1.5e-3, 1.85e-3);  // 0.1 mm beyond x = lo, crosses z = 2 mm
    TransferWeights w;
    ExactOverlap{}.build(g, x, ArrayX::Constant(1, R), w);
    double in_grid = 0.0;
    std::map<Index, double> overlap;
    for (Index k = 0; k < 3; ++k) {
      const Vec3 lo = g.cell_lower(0, 1, k);
      overlap[g.linear(0, 1, k)] = sphere_box_overlap(x.col(0), R, lo, lo + g.spacing);
      in_grid += overlap[g.linear(0, 1, k)];
    }
    CHECK(in_grid < 0.9 * sphere_volume(R));
    const auto m = as_map(w, 0);
    REQUIRE(m.size() == 2);
    for (const auto& [cell, weight] : m) CHECK(weight == Approx(overlap.at(cell) / in_grid).epsilon(1e-12));
  }
  SECTION("fast paths change nothing") {
    const Grid g = make_grid({12, 10, 1}, Vec3(0.45e-3, 0.6e-3, 1.25e-3));
    Matrix3X x;
    ArrayX r;
    random_spheres(g, 400, 75e-6, 75e-6, 0.0, 21, x, r);
    for (Index p = 0; p < x.cols(); ++p)  // keep the spheres inside the depth
      x(2, p) = g.origin[2] + 0.1e-3 + std::fmod(std::fabs(x(2, p)) * 1e4, 1.0) * 1.05e-3;
    TransferWeights fast, slow;
    ExactOverlap{}.build(g, x, r, fast);
    ExactOverlap::Params off;
    off.inside_one_cell_shortcut = false;
    off.cut_single_cell_axes = true;
    off.small_sphere_path = false;  // the general path with the shared-face wedge table
    ExactOverlap(off).build(g, x, r, slow);
    Index single = 0;
    for (Index p = 0; p < x.cols(); ++p) {
      const auto a = as_map(fast, p), b = as_map(slow, p);
      REQUIRE(a.size() == b.size());
      for (const auto& [cell, weight] : a) CHECK(b.at(cell) == Approx(weight).margin(1e-14));  // of V_p
      single += (a.size() == 1);
    }
    // About half of the spheres sit in one cell: (0.30/0.45) * (0.45/0.6) = 0.5.
    CHECK(single > 150);
    CHECK(single < 250);
  }
  SECTION("the small-sphere path equals the general path in 3-D, with walls and wrap") {
    const Grid g = make_grid({4, 5, 3}, Vec3(1e-3, 0.8e-3, 1.2e-3), {false, true, false});
    Matrix3X x;
    ArrayX r;
    random_spheres(g, 500, 0.1e-3, 0.39e-3, 0.5, 22, x, r);  // 2R < 0.8 mm: at most one face per axis
    TransferWeights small, general;
    ExactOverlap{}.build(g, x, r, small);
    ExactOverlap::Params p;
    p.small_sphere_path = false;
    ExactOverlap(p).build(g, x, r, general);
    Index corners = 0;
    for (Index q = 0; q < x.cols(); ++q) {
      const auto a = as_map(small, q), b = as_map(general, q);
      REQUIRE(a.size() == b.size());
      for (const auto& [cell, weight] : a) CHECK(b.at(cell) == Approx(weight).margin(1e-14));  // of V_p
      corners += (a.size() == 8);
    }
    CHECK(corners > 10);  // spheres across a vertex are in the sample
  }
  SECTION("a 2-D grid cuts by x and y faces only") {
    const Grid g = make_grid({3, 3, 1}, Vec3(1e-3, 1e-3, 0.2e-3));  // thinner than the sphere
    Matrix3X x(3, 1);
    x.col(0) = g.origin + Vec3(1.1e-3, 1.5e-3, 0.1e-3);
    const double R = 0.3e-3;
    TransferWeights w;
    ExactOverlap{}.build(g, x, ArrayX::Constant(1, R), w);
    const double inf = std::numeric_limits<double>::infinity();
    const auto m = as_map(w, 0);
    REQUIRE(m.size() == 2);
    for (const auto& [cell, weight] : m) {
      const auto ijk = g.triple(cell);
      Vec3 lo = g.cell_lower(ijk[0], ijk[1], 0), hi = lo + g.spacing;
      lo[2] = -inf;
      hi[2] = inf;
      CHECK(weight == Approx(sphere_box_overlap(x.col(0), R, lo, hi) / sphere_volume(R)).epsilon(1e-12));
    }
  }
  SECTION("a sphere wider than a periodic axis is rejected") {
    const Grid g = make_grid({2, 3, 3}, Vec3(1e-3, 1e-3, 1e-3), {true, false, false});
    Matrix3X x(3, 1);
    x.col(0) = g.origin + Vec3(1e-3, 1.5e-3, 1.5e-3);
    TransferWeights w;
    CHECK_THROWS_AS(ExactOverlap{}.build(g, x, ArrayX::Constant(1, 1.2e-3), w), InvalidParameter);
  }
}

TEST_CASE("ExactOverlap: the planar batch gives the scalar path's weights bit for bit", "[voidage]") {
  // The batch (exact_overlap_planar.hpp) does build_small's arithmetic in the same order with
  // the skipped terms as exact zeros, so only exact equality is right. Spheres up to 0.3 mm
  // across in cells of 0.45 x 0.6 mm cross at most one face per axis; up to 0.5 mm they may
  // span three cells (handed to the scalar path); centres up to 0.6 R outside the walls.
  ExactOverlap::Params scalar_params;
  scalar_params.planar_batch = false;
  struct Case {
    const char* name;
    std::array<Index, 3> cells;
    std::array<bool, 3> periodic;
    double rmax;
  };
  const Case cases[] = {{"bounded 12 x 10", {12, 10, 1}, {false, false, false}, 150e-6},
                        {"x periodic", {12, 10, 1}, {true, false, false}, 150e-6},
                        {"one cell wide, periodic (the quick column)", {1, 10, 1}, {true, false, false}, 150e-6},
                        {"one cell wide, bounded", {1, 10, 1}, {false, false, true}, 150e-6},
                        {"wide spheres among small ones", {12, 10, 1}, {true, false, false}, 250e-6}};
  for (const Case& c : cases) {
    INFO(c.name);
    const Grid g = make_grid(c.cells, Vec3(0.45e-3, 0.6e-3, 1.25e-3), c.periodic);
    Matrix3X x;
    ArrayX r;
    random_spheres(g, 3001, 40e-6, c.rmax, 0.6, 31, x, r);  // 3001: runs of 128 and a partial one
    for (Index p = 0; p < 50 && c.cells[0] >= 3; ++p)  // centres on faces
      x(0, p) = g.origin[0] + 0.45e-3 * real(p % 3);
    TransferWeights batch, scalar;
    ExactOverlap{}.build(g, x, r, batch);
    ExactOverlap(scalar_params).build(g, x, r, scalar);
    CHECK(batch.offsets == scalar.offsets);
    CHECK(batch.cells == scalar.cells);
    CHECK(batch.weights == scalar.weights);
    check_partition(batch, x.cols(), g.cell_count());
  }
  SECTION("a bad particle in a run raises the scalar path's error") {
    const Grid g = make_grid({12, 10, 1}, Vec3(0.45e-3, 0.6e-3, 1.25e-3));
    Matrix3X x;
    ArrayX r;
    random_spheres(g, 300, 70e-6, 80e-6, 0.0, 32, x, r);
    TransferWeights w;
    x(2, 200) = g.origin[2] - 1e-3;  // off the bounded depth
    CHECK_THROWS_AS(ExactOverlap{}.build(g, x, r, w), RunAborted);
    x(2, 200) = g.origin[2] + 0.5e-3;
    x(1, 140) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(ExactOverlap{}.build(g, x, r, w), Catch::Contains("particle 140"));
  }
}

TEST_CASE("Centroid puts the volume in the centre's cell", "[voidage]") {
  const Grid g = make_grid({4, 4, 4}, Vec3(1e-3, 1e-3, 1e-3), {false, true, false});
  Matrix3X x(3, 3);
  x.col(0) = g.origin + Vec3(2.2e-3, 0.9e-3, 3.99e-3);
  x.col(1) = g.origin + Vec3(-0.05e-3, 4.3e-3, 1.5e-3);  // just beyond x = lo; y wraps to cell 0
  x.col(2) = g.origin + Vec3(3.5e-3, -0.2e-3, 4.1e-3);   // y wraps to cell 3; just beyond z = hi
  TransferWeights w;
  Centroid{}.build(g, x, ArrayX::Constant(3, 0.2e-3), w);
  CHECK(w.cell(0) == g.linear(2, 0, 3));
  CHECK(w.cell(1) == g.linear(0, 0, 1));
  CHECK(w.cell(2) == g.linear(3, 3, 3));
  for (Index k = 0; k < 3; ++k) CHECK(w.weight(k) == 1.0);
}

TEST_CASE("Divided: the sub-point set and its convergence to the exact overlap", "[voidage]") {
  const Divided scheme;
  const Matrix3X& q = scheme.unit_offsets();
  REQUIRE(q.cols() == 30);
  Vec3 centroid = Vec3::Zero();
  for (Index k = 0; k < q.cols(); ++k) centroid += q.col(k);
  CHECK(centroid.norm() < 1e-14);  // antipodal pairs: centroid at the centre
  for (Index k = 0; k < q.cols(); ++k) CHECK(q.col(k).norm() < 1.0);
  // Equal-volume shells: the radii are the shell medians (k + 1/2)/K of r^3.
  CHECK(q.col(0).norm() == Approx(std::cbrt(0.5 / 3)).epsilon(1e-14));
  Divided::Params bad;
  bad.points_per_shell = 7;
  CHECK_THROWS_AS(Divided(bad), InvalidParameter);
  // More points -> closer to ExactOverlap (first-moment error falls roughly like 1/points).
  const Grid g = make_grid({4, 4, 4}, Vec3(1e-3, 1e-3, 1e-3));
  Matrix3X x;
  ArrayX r;
  random_spheres(g, 200, 0.2e-3, 0.45e-3, 0.0, 31, x, r);
  TransferWeights exact;
  ExactOverlap{}.build(g, x, r, exact);
  auto max_error = [&](const Divided& d) {
    TransferWeights w;
    d.build(g, x, r, w);
    double worst = 0.0;
    for (Index p = 0; p < x.cols(); ++p) {
      auto a = as_map(exact, p), b = as_map(w, p);
      for (const auto& [cell, weight] : a) worst = std::max(worst, std::fabs(weight - (b.count(cell) ? b[cell] : 0.0)));
      for (const auto& [cell, weight] : b) worst = std::max(worst, std::fabs(weight - (a.count(cell) ? a[cell] : 0.0)));
    }
    return worst;
  };
  Divided::Params fine;
  fine.radial_shells = 8;
  fine.points_per_shell = 200;
  const double coarse_error = max_error(scheme), fine_error = max_error(Divided(fine));
  CHECK(coarse_error < 0.2);
  CHECK(fine_error < 0.03);
  CHECK(fine_error < coarse_error / 3);
}

TEST_CASE("voidage field: eps <= 1 by construction, exact values, the floor", "[voidage]") {
  const Grid g = make_grid({3, 3, 3}, Vec3(1e-3, 1e-3, 1e-3));
  SECTION("empty cells are exactly 1, a sphere inside a cell gives 1 - V_p/V_cell") {
    Matrix3X x(3, 1);
    x.col(0) = g.cell_centre(1, 2, 0);
    const ArrayX r = ArrayX::Constant(1, 0.3e-3);
    TransferWeights w;
    ExactOverlap{}.build(g, x, r, w);
    ArrayX eps;
    const auto report = voidage_field(g, w, sphere_volumes(r), eps);
    CHECK(report.ok());
    CHECK(report.min_cell == g.linear(1, 2, 0));
    CHECK(eps(g.linear(1, 2, 0)) == Approx(1.0 - sphere_volume(0.3e-3) / 1e-9).epsilon(1e-15));
    Index ones = 0;
    for (Index c = 0; c < eps.size(); ++c) ones += (eps(c) == 1.0);
    CHECK(ones == 26);
  }
  SECTION("no cell ever exceeds 1, whatever the packing") {
    Matrix3X x;
    ArrayX r;
    random_spheres(g, 2000, 0.05e-3, 0.2e-3, 0.55, 41, x, r);
    TransferWeights w;
    ExactOverlap{}.build(g, x, r, w);
    ArrayX eps;
    voidage_field(g, w, sphere_volumes(r), eps, VoidageFieldParams{1e-12});
    CHECK(max_of(eps) <= 1.0);
  }
  SECTION("over-packed cells are counted, raised to the floor and reported") {
    // 40 spheres of R = 0.3 mm in one 1 mm^3 cell: solids 4.5 V_cell, raw eps = -3.5.
    Matrix3X x(3, 40);
    for (Index p = 0; p < 40; ++p) x.col(p) = g.cell_centre(1, 1, 1) + Vec3(1e-5 * (p % 5), 1e-5 * (p / 5), 0);
    const ArrayX r = ArrayX::Constant(40, 0.3e-3);
    TransferWeights w;
    ExactOverlap{}.build(g, x, r, w);
    ArrayX eps;
    const auto report = voidage_field(g, w, sphere_volumes(r), eps);
    CHECK_FALSE(report.ok());
    CHECK(report.cells_below_floor == 1);
    CHECK(report.min_cell == g.linear(1, 1, 1));
    CHECK(report.min_voidage == Approx(1.0 - 40 * sphere_volume(0.3e-3) / 1e-9).epsilon(1e-12));
    CHECK(report.floor == 0.25);
    CHECK(eps(g.linear(1, 1, 1)) == report.floor);
    CHECK(min_of(eps) == report.floor);
    CHECK_THROWS_AS(report.require_none_below_floor(17), RunAborted);
    CHECK_THROWS_AS(voidage_field(g, w, sphere_volumes(r), eps, VoidageFieldParams{0.0}), InvalidParameter);
    CHECK_THROWS_AS(voidage_field(g, w, sphere_volumes(r).head(3), eps), InvalidParameter);
  }
}

TEST_CASE("sampling at particles", "[voidage]") {
  TransferWeights w;
  w.clear();
  w.push(0, 0.25);
  w.push(2, 0.75);
  w.close_particle();
  ArrayX field(3);
  field << 1.0, 5.0, 3.0;
  CHECK(sample(w, 0, field) == Approx(2.5));
  Matrix3X vec = Matrix3X::Zero(3, 3);
  vec.col(2) = Vec3(4, 0, -4);
  CHECK((sample(w, 0, vec) - Vec3(3, 0, -3)).norm() < 1e-15);
  // Voidage sampled as 1 - sum w (1 - eps): exactly 1 for eps = 1 cells even when sum w != 1.
  TransferWeights odd;
  odd.clear();
  odd.push(0, 0.1 + 0.2);
  odd.push(1, 0.7);
  odd.close_particle();
  CHECK(sample_voidage(odd, 0, ArrayX::Ones(2)) == 1.0);
}
