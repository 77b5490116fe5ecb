// brute_force_pairs on hand-built configurations with known answers, and Domain's minimum
// image and wrap.
#include <fluidbed/search/brute_force.hpp>

#include <catch2/catch.hpp>

using fluidbed::ArrayX;
using fluidbed::Index;
using fluidbed::InvalidParameter;
using fluidbed::Matrix3X;
using fluidbed::Vec3;
using fluidbed::search::Domain;

TEST_CASE("brute force lists overlapping and near pairs, i < j", "[search]") {
  Domain domain;
  domain.lower = Vec3::Zero();
  domain.upper = Vec3(10.0, 10.0, 10.0);
  Matrix3X x(3, 4);
  x.col(0) = Vec3(1.0, 1.0, 1.0);
  x.col(1) = Vec3(2.9, 1.0, 1.0);  // 1.9 from 0 (radii 1 + 1: overlapping)
  x.col(2) = Vec3(1.0, 3.05, 1.0);  // 2.05 from 0: a candidate only with skin > 0.05
  x.col(3) = Vec3(9.5, 1.0, 1.0);  // 8.5 from 0 without wrap, 1.5 across a periodic x face
  ArrayX r = ArrayX::Constant(4, 1.0);
  r(3) = 0.4;
  using Pairs = std::vector<std::pair<Index, Index>>;
  CHECK(fluidbed::search::brute_force_pairs(x, r, domain, 0.0) == Pairs{{0, 1}});
  CHECK(fluidbed::search::brute_force_pairs(x, r, domain, 0.1) == Pairs{{0, 1}, {0, 2}});
  domain.periodic[0] = true;
  // Across the x face 3 is 1.5 from 0 (radii sum 1.4: a candidate with skin > 0.1) and
  // |9.5 - 2.9 - 10| = 3.4 from 1.
  CHECK(fluidbed::search::brute_force_pairs(x, r, domain, 0.0) == Pairs{{0, 1}});
  CHECK(fluidbed::search::brute_force_pairs(x, r, domain, 0.11) == Pairs{{0, 1}, {0, 2}, {0, 3}});
  CHECK_THROWS_AS(fluidbed::search::brute_force_pairs(x, r, domain, -1.0), InvalidParameter);
}

TEST_CASE("minimum image and wrap on periodic axes only", "[search]") {
  Domain domain;
  domain.lower = Vec3(-1.0, 0.0, 2.0);
  domain.upper = Vec3(1.0, 4.0, 3.0);
  domain.periodic = {true, false, true};
  const Vec3 image = domain.minimum_image(Vec3(1.5, 3.5, -0.75));
  CHECK(image(0) == Approx(-0.5));
  CHECK(image(1) == 3.5);  // bounded axis untouched
  CHECK(image(2) == Approx(0.25));
  CHECK(domain.minimum_image(Vec3(5.2, 0.0, 0.0))(0) == Approx(-0.8));
  Matrix3X x(3, 3);
  x.col(0) = Vec3(1.25, 5.0, 3.5);
  x.col(1) = Vec3(-3.5, -1.0, 1.0);
  x.col(2) = Vec3(1.0, 2.0, 2.0);  // exactly on the upper x face: goes to the lower one
  domain.wrap(x);
  CHECK(x(0, 0) == Approx(-0.75));
  CHECK(x(1, 0) == 5.0);
  CHECK(x(2, 0) == Approx(2.5));
  CHECK(x(0, 1) == Approx(0.5));
  CHECK(x(2, 1) == Approx(2.0));
  CHECK(x(0, 2) == -1.0);
  CHECK(domain.length() == Vec3(2.0, 4.0, 1.0));
  domain.upper(1) = -1.0;
  CHECK_THROWS_AS(domain.validate(), InvalidParameter);
}
