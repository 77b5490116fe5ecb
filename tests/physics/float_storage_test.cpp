// Storage in float where the arithmetic stays double, through DemEngine:
// - the tangential history (scene::WithHistoryReal<Recipe, float>): the contact law runs in
//   double on a copy, and only the stored spring elongation is rounded once per step;
// - AB3's rings of past rates (integrate::AB3FloatRingMotion): the AB sum runs in double, and
//   each past rate (v, F/m, T/I) is rounded once, when it is stored.
// Oblique impacts on the floor wall (wall loop) and between two particles (both pair kernels),
// in the sticking, microslip and gross-sliding regimes, must give the double results within the
// bound that rounding allows.
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <type_traits>

using namespace fluidbed;

namespace {

using FloatHistory = scene::WithHistoryReal<scene::PaperDemRecipe, float>;
using DoubleHistory = scene::PaperDemRecipeDoubleHistory;
using FloatRing = scene::WithMotion<scene::PaperDemRecipe, integrate::AB3FloatRingMotion>;
using DoubleRing = scene::PaperDemRecipeDoubleRing;

struct Rebound {
  double tangential_restitution;  // v_t' / v_t of the (first) particle
  double spin;                    // its omega_z after the impact [rad/s]
  double normal_restitution;      // -v_n' / v_n
};

particles::MaterialTable paper_table() {
  particles::MaterialTable t;
  t.add(particles::paper_material());
  return t;
}

// A paper particle (r = 75 um) hits the floor (wall: true) or a resting twin at `angle_deg`
// from the normal at 0.1 m/s, no gravity; dt 5.4e-8 s is 100 steps per wall contact
// (t_c(wall, 0.1 m/s) = 5.41 us, SPEC §5.5) and more per pair contact.
template <class Recipe>
Rebound oblique(double angle_deg, bool wall, scene::PairKernel kernel = scene::PairKernel::automatic) {
  const real r = 75e-6, speed = 0.1, theta = angle_deg * pi / 180.0;
  particles::ParticleStore p;
  p.resize(wall ? 1 : 2);
  const Vec3 start(0.5e-3, wall ? r + 2e-7 : 0.5e-3, 0.5e-3);
  p.set_sphere(0, start, r, 2500.0);
  // Along -y onto the floor, or onto the twin below, sliding along +x.
  p.velocity.col(0) = Vec3(speed * std::sin(theta), -speed * std::cos(theta), 0.0);
  if (!wall) p.set_sphere(1, start - Vec3(0.0, 2 * r + 2e-7, 0.0), r, 2500.0);
  typename scene::DemEngine<Recipe>::Params params;
  params.dt = 5.4e-8;
  params.gravity.setZero();
  params.pair_kernel = kernel;
  search::Domain box;
  box.lower = Vec3::Zero();
  box.upper = Vec3::Constant(1e-3);
  scene::DemEngine<Recipe> engine(p, paper_table(), box, params);
  for (int n = 0; n < 600; ++n) engine.step();
  REQUIRE(engine.contact_count() == 0);  // the impact is over
  const auto& q = engine.particles();
  const Index first = q.id[0] == 0 ? 0 : 1;
  // The velocity relative to the twin's (the pair shares the impulse) or to the wall at rest;
  // the spin is the particle's own (the twin spins the same way).
  Vec3 v = q.velocity.col(first);
  if (!wall) v -= q.velocity.col(1 - first);
  const Vec3 w = q.angular_velocity.col(first);
  const double vt = speed * std::sin(theta), vn = speed * std::cos(theta);
  return Rebound{v.x() / vt, w.z(), v.y() / vn};
}

}  // namespace

TEST_CASE("float history: oblique impacts match the double-history results", "[physics][dem][friction]") {
  // Bound: each step the stored elongation xi is rounded to float, a relative error of at most
  // 2^-24 = 6e-8 of |xi|. While the contact sticks the errors add up, at worst linearly, over
  // the ~100-150 steps of a contact: <= 1e-5 of the tangential impulse; while it slides the
  // Coulomb cap resets |xi| each step and nothing accumulates. The tangential impulse changes
  // v_t by (1 - e_t) v_t and omega by 5/2 of it over r, so 2e-5 of 1 - e_t and 2e-5 of |omega|
  // (plus an absolute floor of 1e-12 of omega's scale, v_t / r) hold. A float that leaked into
  // the law itself (e.g. the overlap or the normal force) or a stale history is far outside.
  // The normal rebound does not read the history: it must match to round-off of the geometry.
  for (const bool wall : {true, false})
    for (const double angle : {3.0, 10.0, 20.0, 30.0, 60.0}) {
      const Rebound d = oblique<DoubleHistory>(angle, wall);
      const Rebound f = oblique<FloatHistory>(angle, wall);
      const double scale = 0.1 * std::sin(angle * pi / 180.0) / 75e-6;
      std::printf("float history, %s, %2.0f deg: e_t %.9f vs %.9f, omega %.6f vs %.6f rad/s\n", wall ? "wall" : "pair",
                  angle, f.tangential_restitution, d.tangential_restitution, f.spin, d.spin);
      INFO((wall ? "wall" : "pair") << " impact at " << angle << " deg");
      REQUIRE(std::abs(d.spin) > 1e-3 * scale);  // friction acted
      CHECK(std::abs(f.tangential_restitution - d.tangential_restitution) <=
            2e-5 * std::abs(1.0 - d.tangential_restitution) + 1e-12);
      CHECK(std::abs(f.spin - d.spin) <= 2e-5 * std::abs(d.spin) + 1e-12 * scale);
      CHECK(std::abs(f.normal_restitution - d.normal_restitution) <= 1e-9);
    }
}

TEST_CASE("float history: both pair kernels give the same oblique pair impact", "[physics][dem][friction]") {
  // Same sums in the same order; the blocked kernel's vectorised law may contract multiply-adds
  // differently (1e-16 relative per operation), far below the float rounding of the history.
  for (const double angle : {10.0, 30.0}) {
    const Rebound a = oblique<FloatHistory>(angle, false, scene::PairKernel::single_pass);
    const Rebound b = oblique<FloatHistory>(angle, false, scene::PairKernel::blocked);
    INFO("angle " << angle);
    CHECK(b.tangential_restitution == Approx(a.tangential_restitution).epsilon(1e-9));
    CHECK(b.spin == Approx(a.spin).epsilon(1e-9));
  }
}

TEST_CASE("float AB3 rings: impacts match the double-ring results", "[physics][dem][friction]") {
  STATIC_REQUIRE(std::is_same_v<scene::DemEngine<FloatRing>::Motion::History::stored_type, float>);
  STATIC_REQUIRE(std::is_same_v<scene::DemEngine<DoubleRing>::Motion::History::stored_type, double>);
  // Bound: AB3 adds dt (-16 f_{n-1} + 5 f_{n-2}) / 12 of past rates, each rounded once to float
  // (relative 2^-24), so a velocity gains at most (21/12) 2^-24 sum_k dt |a_k| = 1.0e-7 of the
  // integral of |a| over the impact. Normal: that integral is (1 + e) v_n, so |de_n| <= 2.1e-7.
  // Tangential: |F_t| <= mu F_n bounds it by mu (1 + e) v_n, i.e. |de_t| <= 1.0e-7 mu (1 + e) /
  // tan(angle) (4e-7 at 3 deg), and the spin by 2.5 / r of the same impulse: |d omega| <= 1.0e-7 x
  // 2.5 mu (1 + e) v_n / r (the torque's lever arm is <= r, I = 0.4 m r^2). The position ring
  // rounds v the same way: before the contact that only shifts its onset, during the contact it
  // perturbs the overlap by <= 1.0e-7 of the distance travelled in it, a similar relative change
  // of the force. The checks allow 3x the velocity channel's bound for it. A float that leaked into
  // the sum itself (all of f_n rounded) or a stale ring slot is orders of magnitude outside.
  constexpr double mu = 0.1, e = 0.986, r = 75e-6, channel = (21.0 / 12.0) * 5.9604644775390625e-8;
  for (const bool wall : {true, false})
    for (const double angle : {0.0, 3.0, 10.0, 30.0, 60.0}) {
      const Rebound d = oblique<DoubleRing>(angle, wall);
      const Rebound f = oblique<FloatRing>(angle, wall);
      const double theta = angle * pi / 180.0, vn = 0.1 * std::cos(theta);
      std::printf("float ring, %s, %2.0f deg: e_n %.10f vs %.10f, e_t %.10f vs %.10f, omega %.7f vs %.7f rad/s\n",
                  wall ? "wall" : "pair", angle, f.normal_restitution, d.normal_restitution,
                  f.tangential_restitution, d.tangential_restitution, f.spin, d.spin);
      INFO((wall ? "wall" : "pair") << " impact at " << angle << " deg");
      CHECK(d.normal_restitution > 0.9);  // the impact happened (friction and the pair's spin lower e_n)
      CHECK(std::abs(f.normal_restitution - d.normal_restitution) <= 3 * channel * (1 + e));
      if (angle == 0.0) continue;  // head-on: no tangential motion
      CHECK(std::abs(f.tangential_restitution - d.tangential_restitution) <= 3 * channel * mu * (1 + e) / std::tan(theta));
      CHECK(std::abs(f.spin - d.spin) <= 3 * channel * 2.5 * mu * (1 + e) * vn / r);
    }
}
