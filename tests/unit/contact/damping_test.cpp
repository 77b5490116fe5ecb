// Normal dashpots: their form (SPEC §5.2, §5.3), sign, and the tensile clamp in the composer.
#include <catch2/catch.hpp>

#include <fluidbed/contact/contact_model.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::contact;

namespace {
particles::PairMaterial pair_with(double e) {
  particles::PairMaterial p;
  p.effective_young_modulus = 7e7;
  p.effective_shear_modulus = 2.6e7;
  p.restitution = e;
  p.friction = 0.1;
  return p;
}
PairGeometry geometry(double overlap, double approach) {
  PairGeometry g;
  g.normal = Vec3(0.0, 0.6, 0.8);
  g.overlap = overlap;
  g.effective_radius = 4e-5;
  g.effective_mass = 9e-10;
  g.contact_velocity = approach * g.normal;
  return g;
}
}  // namespace

TEST_CASE("Tsuji dashpot: alpha sqrt(m* k) delta^(1/4) d(delta)/dt, opposing the motion", "[contact][damping]") {
  const HertzFrictionless model;
  const auto c = model.coefficients(pair_with(0.5));
  const double k = (4.0 / 3.0) * 7e7 * std::sqrt(4e-5), overlap = 3e-7, m = 9e-10;
  const double alpha = tsuji_alpha(0.5);
  for (double approach : {0.2, -0.2, 0.0}) {
    const ContactForce f = model.evaluate(geometry(overlap, approach), c, nullptr, 1e-8);
    const double expected = k * std::pow(overlap, 1.5) + alpha * std::sqrt(m * k) * std::pow(overlap, 0.25) * approach;
    // F on i is -F_n n; the pow-based closed form differs from the sqrt-based kernel by round-off.
    CHECK(-f.force.dot(geometry(overlap, approach).normal) == Approx(expected).epsilon(1e-13));
    CHECK(f.tangential.norm() == 0.0);
  }
  // Approaching adds repulsion, separating removes it: the dashpot dissipates either way.
  const auto fn = [&](double v) { return -model.evaluate(geometry(overlap, v), c, nullptr, 1e-8).force.z(); };
  CHECK(fn(0.2) > fn(0.0));
  CHECK(fn(-0.2) < fn(0.0));
}

TEST_CASE("Linear dashpot: 2 zeta sqrt(m* k) d(delta)/dt", "[contact][damping]") {
  LinearSpringDashpot::Params p;
  p.normal.stiffness = 300.0;
  const LinearSpringDashpot model(p);
  const auto c = model.coefficients(pair_with(0.8));
  const double zeta = damping_ratio_from_restitution(0.8);
  const PairGeometry g = geometry(1e-6, 0.3);
  const double expected = 300.0 * 1e-6 + 2.0 * zeta * std::sqrt(9e-10 * 300.0) * 0.3;
  CHECK((-model.evaluate(g, c, nullptr, 1e-8).force).isApprox(expected * g.normal, 1e-14));
}

TEST_CASE("clamp_tensile removes the attractive force near separation, and only that", "[contact][damping]") {
  HertzFrictionless::Params p;
  const HertzFrictionless exact(p);
  p.damping.clamp_tensile = true;
  const HertzFrictionless clamped(p);
  const auto c = exact.coefficients(pair_with(0.2));
  // Small overlap, fast separation: the dashpot outweighs the spring (tensile phase).
  const PairGeometry tensile = geometry(1e-9, -1.0);
  const Vec3 pull = exact.evaluate(tensile, c, nullptr, 1e-8).force;
  CHECK(pull.dot(tensile.normal) > 0.0);  // force on i points towards j: attraction
  CHECK(clamped.evaluate(tensile, c, nullptr, 1e-8).force.norm() == 0.0);
  // In compression both agree bit for bit.
  const PairGeometry pushing = geometry(3e-7, 0.1);
  CHECK(clamped.evaluate(pushing, c, nullptr, 1e-8).force == exact.evaluate(pushing, c, nullptr, 1e-8).force);
}
