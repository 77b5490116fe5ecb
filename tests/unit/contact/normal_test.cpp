// Hertz and Hooke normal forces and the closed-form elastic impact against SPEC §5.1 / §5.5.
#include <catch2/catch.hpp>

#include <fluidbed/contact/normal_hertz.hpp>
#include <fluidbed/contact/normal_hooke.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/particles/material.hpp>

#include "spec_tolerance.hpp"

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::contact;
using fluidbed::test::matches_quoted;

TEST_CASE("Hertz contact-time factor is 2 Int_0^1 (1 - x^2.5)^-1/2 dx", "[contact][hertz]") {
  // Independent evaluation through the Beta function: (4/5) Gamma(2/5) Gamma(1/2) / Gamma(9/10).
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  CHECK(hertz_contact_time_factor == Approx(0.8 * beta).epsilon(1e-14));
  CHECK(matches_quoted(hertz_contact_time_factor, 2.94328, 1e-5));  // SPEC §5.1
  // 3.21807 (m*/k)^(2/5) v^(-1/5) form of SPEC §5.1: factor (5/4)^(2/5) * 2.94328.
  CHECK(matches_quoted(hertz_contact_time_factor * std::pow(1.25, 0.4), 3.21807, 1e-5));
}

TEST_CASE("SPEC §5.5: the paper's particles, pair and wall", "[contact][hertz][spec]") {
  const particles::Material m = particles::paper_material();
  const double radius = 75e-6;
  const double mass = m.density * sphere_volume(radius);
  const particles::PairMaterial pp = particles::mix(m, m), pw = particles::mix_with_rigid_wall(m);
  const double r_pp = particles::effective_radius(radius, radius), m_pp = particles::effective_mass(mass, mass);

  // Quoted to 4 significant digits: E* 6.593e7 / 1.319e8 Pa, R* 37.5 / 75 um, m* 8.836e-10 / 1.767e-9 kg, k 5.383e5.
  CHECK(matches_quoted(pp.effective_young_modulus, 6.593e7, 1e4));
  CHECK(matches_quoted(pw.effective_young_modulus, 1.319e8, 1e5));
  CHECK(matches_quoted(r_pp, 37.5e-6, 0.1e-6));
  CHECK(matches_quoted(m_pp, 8.836e-10, 1e-13));
  CHECK(matches_quoted(mass, 1.767e-9, 1e-12));
  CHECK(matches_quoted(hertz_stiffness(pp.effective_young_modulus, r_pp), 5.383e5, 1e2));

  // {speed, pp delta_max [nm], pp F_max [uN], pp t_c [us], wall t_c [us]}, SPEC §5.5 table.
  struct Row {
    double speed, overlap_nm, overlap_unit, force_uN, force_unit, tc_pp_us, tc_wall_us;
  };
  const Row rows[] = {{0.01, 33.5, 0.1, 3.30, 0.01, 9.855, 8.579},
                      {0.10, 211, 1, 52.3, 0.1, 6.218, 5.413},
                      {0.1716, 325, 1, 99.9, 0.1, 5.582, 4.859},
                      {0.50, 766, 1, 361, 1, 4.507, 3.923}};
  for (const Row& row : rows) {
    INFO("impact speed " << row.speed);
    const double e_pp = pp.effective_young_modulus;
    CHECK(matches_quoted(hertz_max_overlap(e_pp, r_pp, m_pp, row.speed) * 1e9, row.overlap_nm, row.overlap_unit));
    CHECK(matches_quoted(hertz_peak_force(e_pp, r_pp, m_pp, row.speed) * 1e6, row.force_uN, row.force_unit));
    CHECK(matches_quoted(hertz_contact_time(e_pp, r_pp, m_pp, row.speed) * 1e6, row.tc_pp_us, 1e-3));
    CHECK(matches_quoted(hertz_contact_time(pw.effective_young_modulus, radius, mass, row.speed) * 1e6,
                         row.tc_wall_us, 1e-3));
  }
}

TEST_CASE("NormalHertz evaluates (4/3) E* sqrt(R*) delta^1.5 and the contact radius", "[contact][hertz]") {
  const NormalHertz hertz;
  particles::PairMaterial pair;
  pair.effective_young_modulus = 6.5e7;
  const auto c = hertz.coefficients(pair);
  PairGeometry g;
  g.effective_radius = 37.5e-6;
  for (double overlap : {1e-9, 3e-7, 2e-6}) {
    g.overlap = overlap;
    const NormalResponse r = hertz.evaluate(g, c);
    // Closed form evaluated with pow: the two differ by round-off only.
    CHECK(r.force == Approx((4.0 / 3.0) * 6.5e7 * std::sqrt(37.5e-6) * std::pow(overlap, 1.5)).epsilon(1e-13));
    CHECK(r.contact_radius == Approx(std::sqrt(37.5e-6 * overlap)).epsilon(1e-15));
    CHECK(r.secant_stiffness == Approx(r.force / overlap).epsilon(1e-14));
  }
  pair.effective_young_modulus = 0.0;
  CHECK_THROWS_AS(hertz.coefficients(pair), InvalidParameter);
}

TEST_CASE("NormalHooke: F = k delta, contact time pi sqrt(m*/k)", "[contact][hooke]") {
  NormalHooke::Params p;
  p.stiffness = 250.0;
  const NormalHooke hooke(p);
  const auto c = hooke.coefficients(particles::PairMaterial{});
  PairGeometry g;
  g.overlap = 2e-6;
  CHECK(hooke.evaluate(g, c).force == Approx(250.0 * 2e-6).epsilon(1e-15));
  CHECK(hooke.contact_time(c, 1.0, 2e-9, 0.3) == Approx(pi * std::sqrt(2e-9 / 250.0)).epsilon(1e-15));
  CHECK(linear_max_overlap(250.0, 2e-9, 0.1) == Approx(0.1 / std::sqrt(250.0 / 2e-9)).epsilon(1e-15));
  // A stiffness must be given: default, zero, negative and NaN are rejected, never clamped.
  CHECK_THROWS_AS(NormalHooke().coefficients(particles::PairMaterial{}), InvalidParameter);
  p.stiffness = -1.0;
  CHECK_THROWS_AS(NormalHooke(p), InvalidParameter);
  p.stiffness = std::nan("");
  CHECK_THROWS_AS(NormalHooke(p), InvalidParameter);
}

TEST_CASE("LSD contact time against SPEC §5.3 (units of 1/omega0)", "[contact][hooke][spec]") {
  // e, t_c omega0 quoted to 6 decimals.
  const double table[][2] = {{0.5, 3.217151}, {0.8, 3.149507}, {0.9, 3.143359}, {0.986, 3.141624}};
  for (const auto& row : table) {
    const double k = 1e3, m = 1e-3;  // omega0 = 1000 rad/s
    CHECK(matches_quoted(linear_contact_time(k, m, row[0]) * 1000.0, row[1], 1e-6));
  }
}
