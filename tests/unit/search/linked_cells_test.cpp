// LinkedCells specifics and properties shared with VerletList: update() always rebuilds, the
// list is identical for any thread count and equal as a set for both stencils, and bad input
// is refused. (Equality with brute force: verlet_list_test.cpp.)
#include <fluidbed/search/linked_cells.hpp>
#include <fluidbed/search/verlet_list.hpp>

#include "pair_check.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>

using fluidbed::ArrayX;
using fluidbed::Index;
using fluidbed::InvalidParameter;
using fluidbed::Matrix3X;
using fluidbed::real;
using fluidbed::Vec3;
using fluidbed::search::Domain;
using fluidbed::search::LinkedCells;
using fluidbed::search::Stencil;
using fluidbed::search::VerletList;
using pair_check::mean_diameter;

namespace {
Domain cube(real side, bool periodic = false) {
  Domain d;
  d.lower = Vec3::Zero();
  d.upper = Vec3::Constant(side);
  d.periodic = {periodic, periodic, periodic};
  return d;
}
}  // namespace

TEST_CASE("LinkedCells rebuilds on every update", "[search]") {
  const Domain domain = cube(2e-3);
  const auto set = pair_check::random_set(500, domain, 1);
  LinkedCells cells;
  CHECK(cells.update(set.position, set.radius, domain));
  CHECK(cells.update(set.position, set.radius, domain));
  CHECK(cells.build_count() == 2);
  CHECK(cells.needs_rebuild(set.position, set.radius, domain));
  CHECK(cells.memory_bytes() > 0);
}

TEST_CASE("the list does not depend on the number of threads", "[search]") {
  for (bool periodic : {false, true}) {
    for (Stencil stencil : {Stencil::half, Stencil::full}) {
      const Index n = 40000;
      const Domain domain = [&] {
        Domain d = cube(1.0, periodic);
        d.upper = pair_check::box_for(n, 6.0, 0.1 * mean_diameter, Vec3(2.0, 3.0, 1.0));
        return d;
      }();
      const auto set = pair_check::random_set(n, domain, 2);
      VerletList::Params params;
      params.skin = 0.1 * mean_diameter;
      params.stencil = stencil;
      params.parallel_threshold = 0;
      params.max_threads = 1;
      VerletList serial(params);
      serial.build(set.position, set.radius, domain);
      for (int threads : {2, 3, 7}) {
        params.max_threads = threads;
        VerletList parallel(params);
        parallel.build(set.position, set.radius, domain);
        CHECK(parallel.offsets() == serial.offsets());
        CHECK(parallel.neighbors() == serial.neighbors());
      }
      // Rebuilding into the same (reused) buffers gives the same list again.
      std::vector<std::int32_t> first = serial.neighbors();
      serial.build(set.position, set.radius, domain);
      CHECK(serial.neighbors() == first);
    }
  }
}

TEST_CASE("half and full stencils list the same pairs", "[search]") {
  const Domain domain = cube(2.5e-3, true);
  const auto set = pair_check::random_set(4000, domain, 3);
  LinkedCells half({0.0, Stencil::half});
  LinkedCells full({0.0, Stencil::full});
  half.build(set.position, set.radius, domain);
  full.build(set.position, set.radius, domain);
  const auto a = pair_check::pairs_of(half, 4000);
  REQUIRE(a.size() > 1000);
  CHECK(a == pair_check::pairs_of(full, 4000));
  // full keeps j > i for every entry.
  bool ordered = true;
  for (Index i = 0; i < 4000; ++i)
    for (Index k = full.offsets()[static_cast<std::size_t>(i)]; k < full.offsets()[static_cast<std::size_t>(i + 1)]; ++k)
      ordered = ordered && full.neighbors()[static_cast<std::size_t>(k)] > i;
  CHECK(ordered);
}

TEST_CASE("empty and single-particle sets give empty lists", "[search]") {
  const Domain domain = cube(1e-3);
  LinkedCells cells;
  cells.build(Matrix3X(3, 0), ArrayX(0), domain);
  CHECK(cells.pair_count() == 0);
  CHECK(cells.offsets().size() == 1);
  Matrix3X one(3, 1);
  one << 0.5e-3, 0.5e-3, 0.5e-3;
  ArrayX r(1);
  r << 0.075e-3;
  cells.build(one, r, domain);
  CHECK(cells.pair_count() == 0);
  CHECK(cells.offsets().size() == 2);
}

TEST_CASE("two touching particles and a gap just too wide", "[search]") {
  // Analytic: centres 0.15 mm apart with radii 0.075 mm + 0.075 mm + 1 nm overlap are listed;
  // with the same radii and 2 nm more distance they are not (skin 0).
  const Domain domain = cube(1e-3);
  Matrix3X x(3, 3);
  x.col(0) = Vec3(0.2e-3, 0.5e-3, 0.5e-3);
  x.col(1) = Vec3(0.2e-3 + 0.15e-3 - 1e-9, 0.5e-3, 0.5e-3);
  x.col(2) = Vec3(0.2e-3 + 0.30e-3 + 1e-9, 0.5e-3, 0.5e-3);
  ArrayX r = ArrayX::Constant(3, 0.075e-3);
  LinkedCells cells;
  cells.build(x, r, domain);
  REQUIRE(cells.pair_count() == 1);
  CHECK(pair_check::pairs_of(cells, 3) == pair_check::PairVector{{0, 1}});
  // With a 3 nm skin the second pair is a candidate too.
  LinkedCells with_skin({3e-9});
  with_skin.build(x, r, domain);
  CHECK(with_skin.pair_count() == 2);
}

TEST_CASE("bad input to a broad phase is refused", "[search]") {
  const Domain domain = cube(1e-3);
  const auto set = pair_check::random_set(10, domain, 4);
  LinkedCells cells;
  SECTION("radius count") {
    CHECK_THROWS_AS(cells.build(set.position, set.radius.head(9), domain), InvalidParameter);
  }
  SECTION("non-positive radius") {
    ArrayX r = set.radius;
    r(3) = 0.0;
    CHECK_THROWS_AS(cells.build(set.position, r, domain), InvalidParameter);
  }
  SECTION("non-finite position") {
    Matrix3X x = set.position;
    x(1, 4) = std::numeric_limits<real>::quiet_NaN();
    CHECK_THROWS_WITH(cells.build(x, set.radius, domain), Catch::Contains("position(1, 4)"));
  }
  SECTION("inverted domain") {
    Domain bad = domain;
    bad.upper(2) = bad.lower(2);
    CHECK_THROWS_AS(cells.build(set.position, set.radius, bad), InvalidParameter);
  }
  SECTION("periodic axis thinner than two diameters") {
    Domain thin = domain;
    thin.periodic[2] = true;
    thin.upper(2) = 3.9 * *std::max_element(set.radius.data(), set.radius.data() + set.radius.size());
    CHECK_THROWS_AS(cells.build(set.position, set.radius, thin), InvalidParameter);
  }
  SECTION("negative skin") { CHECK_THROWS_AS(VerletList({-1e-6}), InvalidParameter); }
}
