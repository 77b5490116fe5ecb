// Sphere–plane geometry and the box walls.
#include <catch2/catch.hpp>

#include <fluidbed/contact/wall.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::contact;

TEST_CASE("wall_contact: overlap R - (x - p).n, normal towards the wall, contact-point velocity",
          "[contact][wall]") {
  PlaneWall floor;
  floor.point = Vec3(0.0, 0.0, 0.1);
  floor.normal = Vec3::UnitZ();
  PairGeometry g;
  const Vec3 v(0.3, 0.0, -1.0), omega(0.0, 20.0, 0.0);
  REQUIRE(wall_contact(floor, Vec3(1.0, 2.0, 0.1 + 0.009), v, omega, 0.01, 2e-3, g));
  CHECK(g.overlap == Approx(0.001).epsilon(1e-12));
  CHECK(g.normal == Vec3(0.0, 0.0, -1.0));
  CHECK(g.effective_radius == 0.01);
  CHECK(g.effective_mass == 2e-3);
  // Bottom point of the sphere: v + omega x (R n) = (0.3, 0, -1) + (0, 20, 0) x (0, 0, -0.01) = (0.3 - 0.2, 0, -1).
  CHECK(g.contact_velocity.isApprox(Vec3(0.1, 0.0, -1.0), 1e-14));
  CHECK(g.contact_velocity.dot(g.normal) == Approx(1.0));  // approaching the wall
  // Just touching or clear of the wall: no contact.
  PlaneWall ground;  // through the origin, so that the touching distance is exact in binary
  CHECK_FALSE(wall_contact(ground, Vec3(0.0, 0.0, 0.25), v, omega, 0.25, 2e-3, g));
  CHECK(wall_contact(ground, Vec3(0.0, 0.0, 0.25), v, omega, std::nextafter(0.25, 1.0), 2e-3, g));
  CHECK_FALSE(wall_contact(floor, Vec3(0.0, 0.0, 0.5), v, omega, 0.01, 2e-3, g));
}

TEST_CASE("box_walls: six inward walls of an axis-aligned box", "[contact][wall]") {
  const Vec3 lower(0.0, -1.0, 2.0), upper(1.0, 1.0, 5.0);
  const auto walls = box_walls(lower, upper);
  const Vec3 inside(0.5, 0.2, 3.0);
  for (int w = 0; w < 6; ++w) {
    const int axis = w / 2;
    CHECK(walls[w].normal == (w % 2 == 0 ? 1.0 : -1.0) * Vec3::Unit(axis));
    CHECK(wall_distance(walls[w], inside) > 0.0);  // every normal points into the box
  }
  CHECK(wall_distance(walls[0], inside) == Approx(0.5));
  CHECK(wall_distance(walls[3], inside) == Approx(0.8));
  CHECK(wall_distance(walls[5], inside) == Approx(2.0));
  CHECK_THROWS_AS(box_walls(upper, lower), InvalidParameter);
  CHECK_THROWS_AS(box_walls(Vec3(0, 0, 0), Vec3(1, 0, 1)), InvalidParameter);
}
