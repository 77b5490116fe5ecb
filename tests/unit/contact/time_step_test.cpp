// Rayleigh time and the dt helpers (SPEC §5.5).
#include <catch2/catch.hpp>

#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/contact/time_step.hpp>

#include "spec_tolerance.hpp"

using namespace fluidbed;
using namespace fluidbed::contact;

TEST_CASE("Rayleigh time of the paper's particles is 1.185e-6 s, dt 3.25e-7 s is 0.27 T_R", "[contact][dt][spec]") {
  const double t_r = rayleigh_time(particles::paper_material(), 75e-6);
  CHECK(fluidbed::test::matches_quoted(t_r, 1.185e-6, 1e-9));
  CHECK(fluidbed::test::matches_quoted(3.25e-7 / t_r, 0.27, 0.01));
  CHECK_THROWS_AS(rayleigh_time(particles::paper_material(), 0.0), InvalidParameter);
}

TEST_CASE("steps per contact at the paper's dt: 14-30 over 0.01-0.5 m/s impacts", "[contact][dt][spec]") {
  const particles::Material m = particles::paper_material();
  const double mass = m.density * sphere_volume(75e-6);
  const HertzMindlinTsuji model;
  const auto c = model.coefficients(particles::mix(m, m));
  // SPEC §5.5: "That is 14-30 steps per contact"; t_c 4.507 us at 0.5 m/s and 9.855 us at 0.01 m/s.
  CHECK(steps_per_contact(model.contact_time(c, 37.5e-6, 0.5 * mass, 0.5), 3.25e-7) == Approx(13.87).epsilon(1e-3));
  CHECK(steps_per_contact(model.contact_time(c, 37.5e-6, 0.5 * mass, 0.01), 3.25e-7) == Approx(30.32).epsilon(1e-3));
  CHECK(time_step_for(4.5e-6, 50.0) == Approx(9e-8));
}
