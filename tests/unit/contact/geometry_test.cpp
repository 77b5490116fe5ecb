// Pair geometry: normal, overlap, effective radius and mass, contact velocity (SPEC §5.4).
#include <catch2/catch.hpp>

#include <fluidbed/contact/geometry.hpp>

using namespace fluidbed;
using namespace fluidbed::contact;

TEST_CASE("pair_contact follows the conventions of geometry.hpp", "[contact][geometry]") {
  SphereState i, j;
  i.position = Vec3(0.0, 0.0, 0.0);
  i.radius = 2.0;
  i.mass = 3.0;
  i.velocity = Vec3(1.0, 0.0, 0.0);
  i.angular_velocity = Vec3(0.0, 0.0, 1.0);
  j.position = Vec3(3.0, 0.0, 0.0);
  j.radius = 1.5;
  j.mass = 6.0;
  j.velocity = Vec3(-1.0, 0.5, 0.0);
  j.angular_velocity = Vec3(0.0, 0.0, 2.0);
  PairGeometry g;
  REQUIRE(pair_contact(i, j, g));
  CHECK(g.normal == Vec3::UnitX());
  CHECK(g.overlap == Approx(0.5));
  CHECK(g.effective_radius == Approx(2.0 * 1.5 / 3.5));
  CHECK(g.effective_mass == Approx(2.0));
  // v_i - v_j + (R_i w_i + R_j w_j) x n = (2, -0.5, 0) + (0, 0, 2 + 3) x (1, 0, 0) = (2, 4.5, 0).
  CHECK(g.contact_velocity.isApprox(Vec3(2.0, 4.5, 0.0), 1e-15));
  CHECK(approach_speed(g) == Approx(2.0));
  CHECK(tangential_velocity(g).isApprox(Vec3(0.0, 4.5, 0.0), 1e-15));
  j.position.x() = 3.5;  // touching exactly: no contact
  CHECK_FALSE(pair_contact(i, j, g));
  j.position = i.position;
  CHECK_THROWS_AS(pair_contact(i, j, g), RunAborted);
}
