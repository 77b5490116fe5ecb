// Chung & Ooi (2011) DEM benchmark Tests 1-4 (SPEC §12.1) with the paper's contact model
// (HertzMindlinTsuji) and the AB3 integrator of the paper, each impact resolved with many
// steps so that the integrator's own error sits far below the tolerances (SPEC §6.4: the AB3
// restitution bias falls as ~36/N^3; at N = 2000 it is 5e-9).
#include <catch2/catch.hpp>

#include <fluidbed/contact/collision.hpp>
#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/core/constants.hpp>

#include <cmath>
#include <cstdio>

using namespace fluidbed;
using namespace fluidbed::contact;

namespace {

using AB3 = integrate::MultistepMotion<3>;

particles::Material material(double young, double poisson, double density) {
  particles::Material m;
  m.young_modulus = young;
  m.poisson_ratio = poisson;
  m.density = density;
  return m;
}

// Half a unit of the last quoted digit (the quote's rounding) plus `slack` relative for the
// discretisation; returns true when `value` matches `quoted`.
bool matches(double value, double quoted, double last_digit, double slack = 2e-6) {
  return std::abs(value - quoted) <= 0.5 * last_digit + slack * std::abs(quoted);
}

struct Impact {
  double radius, speed;          // sphere radius [m], approach speed [m/s] (pair: relative)
  particles::Material material;  // both spheres / the sphere (wall: rigid)
  bool wall;
  double restitution = 1.0, friction = 0.0;
  double steps = 2000;           // steps per elastic contact time
  bool clamp = false;
};

// Observer: the normal force must follow the Hertz curve (4/3) E* sqrt(R*) delta^1.5 exactly
// when the contact is elastic.
struct HertzCurveCheck {
  double modulus = 0.0, worst = 0.0;
  void operator()(const PairGeometry& g, const ContactForce& f) {
    const double hertz = (4.0 / 3.0) * modulus * std::sqrt(g.effective_radius) * std::pow(g.overlap, 1.5);
    worst = std::max(worst, std::abs(-f.force.dot(g.normal) - hertz) / hertz);
  }
};

CollisionResult normal_impact(const Impact& in, HertzCurveCheck* curve = nullptr) {
  HertzMindlinTsuji::Params p;
  p.damping.clamp_tensile = in.clamp;
  const HertzMindlinTsuji model(p);
  particles::PairMaterial pair = in.wall ? particles::mix_with_rigid_wall(in.material) : particles::mix(in.material, in.material);
  pair.restitution = in.restitution;
  pair.friction = in.friction;
  const auto c = model.coefficients(pair);
  const double mass = in.material.density * sphere_volume(in.radius);
  const double r_star = in.wall ? in.radius : 0.5 * in.radius, m_star = in.wall ? mass : 0.5 * mass;
  const double dt = model.contact_time(c, r_star, m_star, in.speed) / in.steps;
  CollisionSetup s;
  s.dt = dt;
  s.with_wall = in.wall;
  s.first.radius = s.second.radius = in.radius;
  s.first.mass = s.second.mass = mass;
  // Contact starts after 5.37 steps of free flight (an arbitrary onset phase).
  const double gap = in.speed * dt * 5.37;
  if (in.wall) {
    s.first.position = Vec3(0.0, 0.0, in.radius + gap);
    s.first.velocity = Vec3(0.0, 0.0, -in.speed);
  } else {
    s.first.position = Vec3(-in.radius - 0.5 * gap, 0.0, 0.0);
    s.second.position = Vec3(in.radius + 0.5 * gap, 0.0, 0.0);
    s.first.velocity = Vec3(0.5 * in.speed, 0.0, 0.0);
    s.second.velocity = Vec3(-0.5 * in.speed, 0.0, 0.0);
  }
  if (curve) {
    curve->modulus = pair.effective_young_modulus;
    return simulate_collision<HertzMindlinTsuji, AB3>(model, c, s, *curve);
  }
  return simulate_collision<HertzMindlinTsuji, AB3>(model, c, s);
}

}  // namespace

TEST_CASE("Chung & Ooi Test 1: elastic impact of two identical spheres", "[contact][chung-ooi]") {
  // {material, F_max [kN], delta_max [um], t_c [us]} quoted to 5 / 5 / 4 digits in SPEC §12.1.
  struct Case {
    const char* name;
    particles::Material m;
    double force_kN, overlap_um, time_us;
  };
  const Case cases[] = {{"glass", material(48e9, 0.20, 2800), 10.697, 274.11, 40.34},
                        {"limestone", material(20e9, 0.25, 2500), 7.108, 368.30, 54.20}};
  for (const Case& k : cases) {
    INFO(k.name);
    HertzCurveCheck curve;
    const Impact in{0.010, 20.0, k.m, false, 1.0, 0.35};
    const CollisionResult r = normal_impact(in, &curve);
    REQUIRE(r.separated);
    std::printf("Test 1 %-9s F_max %.4f kN  delta_max %.3f um  t_c %.3f us  v' %.6f / %.6f m/s\n", k.name,
                r.peak_normal_force / 1e3, r.max_overlap * 1e6, r.contact_time * 1e6, r.first.velocity.x(),
                r.second.velocity.x());
    CHECK(matches(r.peak_normal_force / 1e3, k.force_kN, 1e-3));
    CHECK(matches(r.max_overlap * 1e6, k.overlap_um, 1e-2));
    CHECK(matches(r.contact_time * 1e6, k.time_us, 1e-2));
    // F-delta follows Hertz to round-off (e = 1: no dashpot; normal impact: no friction).
    CHECK(curve.worst < 1e-12);
    // Rebound speeds equal the impact speeds: AB3 bias ~36/N^3 ~ 5e-9 at 2000 steps.
    CHECK(r.first.velocity.x() == Approx(-10.0).epsilon(1e-6));
    CHECK(r.second.velocity.x() == Approx(10.0).epsilon(1e-6));
    CHECK(r.first.angular_velocity.norm() == 0.0);
  }
}

TEST_CASE("Chung & Ooi Test 2: elastic impact of a sphere on a rigid plane", "[contact][chung-ooi]") {
  struct Case {
    const char* name;
    particles::Material m;
    double force_kN, overlap_um, time_us;
  };
  const Case cases[] = {{"Al alloy", material(70e9, 0.30, 2699), 11.370, 49.717, 731.7},
                        {"Mg alloy", material(40e9, 0.35, 1800), 7.233, 52.123, 767.1}};
  for (const Case& k : cases) {
    INFO(k.name);
    const CollisionResult r = normal_impact(Impact{0.10, 0.2, k.m, true});
    REQUIRE(r.separated);
    std::printf("Test 2 %-9s F_max %.4f kN  delta_max %.4f um  t_c %.2f us  e %.8f\n", k.name,
                r.peak_normal_force / 1e3, r.max_overlap * 1e6, r.contact_time * 1e6, r.restitution);
    CHECK(matches(r.peak_normal_force / 1e3, k.force_kN, 1e-3));
    CHECK(matches(r.max_overlap * 1e6, k.overlap_um, 1e-3));
    CHECK(matches(r.contact_time * 1e6, k.time_us, 0.1));
    CHECK(r.restitution == Approx(1.0).epsilon(1e-6));
  }
}

TEST_CASE("Chung & Ooi Test 3: normal impact on a plane, e_out = e_in", "[contact][chung-ooi][restitution]") {
  const particles::Material al_oxide = material(380e9, 0.23, 4000), cast_iron = material(100e9, 0.25, 7000);
  // Elastic reference values of SPEC §12.1 (4 digits).
  const CollisionResult a = normal_impact(Impact{0.0025, 3.9, al_oxide, true});
  const CollisionResult b = normal_impact(Impact{0.0025, 3.9, cast_iron, true});
  CHECK(matches(a.peak_normal_force, 615.4, 0.1));
  CHECK(matches(a.max_overlap * 1e6, 8.089, 1e-3));
  CHECK(matches(a.contact_time * 1e6, 6.10, 1e-2));
  CHECK(matches(b.peak_normal_force, 506.8, 0.1));
  CHECK(matches(b.max_overlap * 1e6, 17.19, 1e-2));
  CHECK(matches(b.contact_time * 1e6, 12.97, 1e-2));

  // Unclamped dashpot: the exact alpha(e) of SPEC §5.2 gives e_out = e_in for every e.
  // Tolerance 2e-5: at 2000 steps the AB3 bias is < 1e-8, but the kinks of the delta^(1/4)
  // dashpot at onset and separation leave a phase-dependent error that falls with N
  // (measured: 1.0e-5 at worst for N = 2000, 4e-7 at N = 8000), so the law itself is exact.
  double worst = 0.0;
  for (const auto& m : {al_oxide, cast_iron})
    for (double e = 0.1; e <= 1.0 + 1e-12; e += 0.1) {
      const CollisionResult r = normal_impact(Impact{0.0025, 3.9, m, true, e});
      INFO("e_in " << e);
      REQUIRE(r.separated);
      CHECK(std::abs(r.restitution - e) < 2e-5);
      worst = std::max(worst, std::abs(r.restitution - e));
    }
  std::printf("Test 3 unclamped: largest |e_out - e_in| over e_in = 0.1..1 = %.2e\n", worst);
  // Clamped F_n >= 0: e comes out higher, as in SPEC §5.2's "clamped" column (6 decimals).
  const double clamped[][2] = {{0.99, 0.990020}, {0.986, 0.986040}, {0.98, 0.980081}, {0.9, 0.902026},
                               {0.8, 0.808099},  {0.5, 0.550283},   {0.2, 0.324863}};
  for (const auto& row : clamped) {
    Impact in{0.0025, 3.9, al_oxide, true, row[0]};
    in.clamp = true;
    const CollisionResult r = normal_impact(in);
    INFO("clamped, e_in " << row[0]);
    std::printf("Test 3 clamped e_in %.3f -> e_out %.6f (SPEC %.6f)\n", row[0], r.restitution, row[1]);
    CHECK(std::abs(r.restitution - row[1]) < 2e-5 + 0.5e-6);
  }
}

namespace {
struct Oblique {
  double tangential_restitution, spin, rebound_deg;  // e_t = v_t'/v_t, |omega'| [rad/s], contact-patch angle
};
// Sphere R = 2.5 mm at 3.9 m/s onto a plane at incidence `angle_deg` from the normal,
// e_n = 0.98, mu = 0.092 (Chung & Ooi Test 4).
Oblique oblique_impact(const particles::Material& m, double angle_deg, double steps = 2000) {
  const HertzMindlinTsuji model;
  particles::PairMaterial pair = particles::mix_with_rigid_wall(m);
  pair.restitution = 0.98;
  pair.friction = 0.092;
  const auto c = model.coefficients(pair);
  const double radius = 0.0025, speed = 3.9, theta = angle_deg * pi / 180.0;
  const double mass = m.density * sphere_volume(radius);
  const double vn = speed * std::cos(theta), vt = speed * std::sin(theta);
  const double dt = model.contact_time(c, radius, mass, vn) / steps;
  CollisionSetup s;
  s.with_wall = true;
  s.dt = dt;
  s.first.radius = radius;
  s.first.mass = mass;
  s.first.position = Vec3(0.0, 0.0, radius + vn * dt * 5.37);
  s.first.velocity = Vec3(vt, 0.0, -vn);
  const CollisionResult r = simulate_collision<HertzMindlinTsuji, AB3>(model, c, s);
  REQUIRE(r.separated);
  // Friction at the bottom point pushes -x, so the spin is about +y; the contact point moves
  // with v_x - R omega_y.
  const double spin = r.first.angular_velocity.y();
  const double patch = r.first.velocity.x() - radius * spin;
  return Oblique{r.first.velocity.x() / vt, spin, std::atan2(patch, r.first.velocity.z()) * 180.0 / pi};
}
}  // namespace

TEST_CASE("Chung & Ooi Test 4: oblique impact, gross-sliding regime against rigid-body theory",
          "[contact][chung-ooi][friction]") {
  const particles::Material al_oxide = material(380e9, 0.23, 4000), al_alloy = material(70e9, 0.33, 2700);
  // SPEC §12.1 Test 4 table: theta, e_t, |omega'|, rebound; then Chung & Ooi digitised e_t, omega, rebound.
  const double table[][7] = {{40, 0.7829, 544.2, 11.62, 0.781, 545, 11.57}, {50, 0.8471, 456.7, 29.49, 0.845, 457, 29.35},
                             {60, 0.8948, 355.2, 48.16, 0.893, 357.5, 47.79}, {70, 0.9337, 243.0, 65.09, 0.932, 246, 64.58},
                             {80, 0.9679, 123.4, 78.98, 0.966, 126, 78.70},  {85, 0.9841, 61.9, 84.81, 0.983, 63, 84.52}};
  for (const auto& m : {al_oxide, al_alloy})
    for (const auto& row : table) {
      const Oblique o = oblique_impact(m, row[0]);
      std::printf("Test 4 E %.0f GPa theta %2.0f: e_t %.4f (theory %.4f)  omega' %.1f (%.1f)  rebound %.2f (%.2f)\n",
                  m.young_modulus / 1e9, row[0], o.tangential_restitution, row[1], o.spin, row[2], o.rebound_deg, row[3]);
      INFO("E " << m.young_modulus << " theta " << row[0]);
      // Sliding throughout, so the tangential impulse is mu times the normal one: theory is exact
      // up to the quote's rounding and the tensile dashpot phase, whose |F_n| adds ~1e-4 of
      // the friction impulse at e_n = 0.98 (SPEC §5.2: clamped e 0.980081). Allow 5e-4 relative.
      CHECK(matches(o.tangential_restitution, row[1], 1e-4, 5e-4));
      CHECK(matches(o.spin, row[2], 0.1, 5e-4));
      CHECK(std::abs(o.rebound_deg - row[3]) < 0.005 + 0.05);  // 0.05 deg ~ 5e-4 of the patch speed
      // Chung & Ooi's digitised DEM values carry 1-2 % of each plot axis (SPEC §12.1): e_t on a
      // 0-1 axis (0.02), omega on a ~0-620 rad/s axis (12 rad/s), rebound on a ~95 deg axis (1 deg).
      CHECK(std::abs(o.tangential_restitution - row[4]) < 0.02);
      CHECK(std::abs(o.spin - row[5]) < 12.0);
      CHECK(std::abs(o.rebound_deg - row[6]) < 1.0);
    }
}

TEST_CASE("Chung & Ooi Test 4: sticking / microslip regime (model-dependent, printed)", "[contact][chung-ooi][friction]") {
  const particles::Material al_oxide = material(380e9, 0.23, 4000), al_alloy = material(70e9, 0.33, 2700);
  // theta, e_t Al oxide / Al alloy, omega Al oxide / Al alloy, rebound (Chung & Ooi digitised).
  const double table[][6] = {{5, 0.948, 0.899, 19, 35, 3.8}, {10, 0.687, 0.671, 213, 224, -1.6},
                             {20, 0.616, 0.609, 511, 519, -7.5}, {30, 0.684, 0.683, 617, 618, -3.5}};
  for (const auto& row : table) {
    const Oblique a = oblique_impact(al_oxide, row[0]), b = oblique_impact(al_alloy, row[0]);
    std::printf("Test 4 stick theta %2.0f: e_t %.3f / %.3f (C&O %.3f / %.3f)  omega %.0f / %.0f (C&O %.0f / %.0f)  "
                "rebound %.1f / %.1f (C&O %.1f)\n",
                row[0], a.tangential_restitution, b.tangential_restitution, row[1], row[2], a.spin, b.spin, row[3],
                row[4], a.rebound_deg, b.rebound_deg, row[5]);
    // This regime depends on the tangential stiffness and dashpot model (SPEC §12.1), so the
    // tolerances are looser than the digitisation: they hold for our Mindlin stiffness with the
    // Tsuji tangential dashpot and would flag a wrong k_t (2 G* moves e_t at 5 deg from 0.946 to
    // 0.817); the dashpot form hardly matters here (None / LIGGGHTS change e_t by < 0.007).
    // e_t within 0.03, omega within 25 rad/s (4 % of its axis), rebound within 2 deg.
    const Oblique* ours[2] = {&a, &b};
    for (int k = 0; k < 2; ++k) {
      INFO("theta " << row[0] << (k == 0 ? " Al oxide" : " Al alloy"));
      CHECK(std::abs(ours[k]->tangential_restitution - row[1 + k]) < 0.03);
      CHECK(std::abs(ours[k]->spin - row[3 + k]) < 25.0);
      CHECK(std::abs(ours[k]->rebound_deg - row[5]) < 2.0);
    }
  }
}
