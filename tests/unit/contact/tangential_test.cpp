// Tangential history (rotation into the tangent plane), Mindlin stiffness, dashpots and the
// Coulomb cap with its history reset (SPEC §5.4).
#include <catch2/catch.hpp>

#include <fluidbed/contact/contact_model.hpp>

#include <array>
#include <cmath>
#include <random>

using namespace fluidbed;
using namespace fluidbed::contact;

namespace {
particles::PairMaterial pair() {
  particles::PairMaterial p;
  p.effective_young_modulus = 6.6e7;
  p.effective_shear_modulus = 2.5e7;
  p.restitution = 0.9;
  p.friction = 0.3;
  return p;
}
PairGeometry geometry(const Vec3& normal, const Vec3& tangential_velocity, double approach = 0.0) {
  PairGeometry g;
  g.normal = normal.normalized();
  g.overlap = 2e-7;
  g.effective_radius = 3.75e-5;
  g.effective_mass = 8.8e-10;
  g.contact_velocity = tangential_velocity - tangential_velocity.dot(g.normal) * g.normal + approach * g.normal;
  return g;
}
}  // namespace

TEST_CASE("rotating the history keeps its magnitude and ends in the tangent plane", "[contact][tangential]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 xi(gauss(rng), gauss(rng), gauss(rng));
    const Vec3 n = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Vec3 rotated = rotate_into_tangent_plane(xi, n);
    // Round-off level: one projection and one rescaling of O(1) numbers.
    CHECK(rotated.norm() == Approx(xi.norm()).epsilon(1e-13));
    CHECK(std::abs(rotated.dot(n)) <= 1e-13 * xi.norm());
    // It is the in-plane direction of xi (not some other tangent).
    const Vec3 projected = xi - xi.dot(n) * n;
    CHECK(rotated.normalized().dot(projected.normalized()) == Approx(1.0).epsilon(1e-13));
  }
  // Already tangent: unchanged (to round-off); parallel to n or zero: nothing left to keep.
  CHECK(rotate_into_tangent_plane(Vec3(1, 2, 0), Vec3::UnitZ()).isApprox(Vec3(1, 2, 0), 1e-15));
  CHECK(rotate_into_tangent_plane(Vec3(0, 0, 3), Vec3::UnitZ()).norm() == 0.0);
  CHECK(rotate_into_tangent_plane(Vec3::Zero(), Vec3::UnitZ()).norm() == 0.0);
}

TEST_CASE("Mindlin spring: k_t = 8 G* sqrt(R* delta), xi += v_t dt, history turns with the normal",
          "[contact][tangential]") {
  HertzMindlinTsuji::Params p;
  p.tangential.dashpot = TangentialDashpot::None;  // spring only
  const HertzMindlinTsuji model(p);
  const auto c = model.coefficients(pair());
  const double k_t = 8.0 * 2.5e7 * std::sqrt(3.75e-5 * 2e-7), dt = 1e-8;
  std::array<double, 3> history{};
  const Vec3 v_t(1e-3, 0.0, 0.0);
  PairGeometry g = geometry(Vec3::UnitZ(), v_t);
  ContactForce f;
  for (int step = 1; step <= 5; ++step) {
    f = model.evaluate(g, c, history.data(), dt);
    CHECK(Vec3(history[0], history[1], history[2]).isApprox(step * dt * v_t, 1e-14));
  }
  CHECK(f.tangential.isApprox(-k_t * 5 * dt * v_t, 1e-13));
  CHECK((f.force - f.tangential).normalized().isApprox(-g.normal, 1e-15));  // repulsion along -n
  CHECK(std::abs(f.tangential.dot(g.normal)) == 0.0);
  // The normal turns by 30 degrees about y with no tangential velocity: the spring keeps its
  // stretch, now in the new tangent plane.
  const double turn = pi / 6.0;
  g = geometry(Vec3(std::sin(turn), 0.0, std::cos(turn)), Vec3::Zero());
  const double before = Vec3(history[0], history[1], history[2]).norm();
  f = model.evaluate(g, c, history.data(), dt);
  const Vec3 xi(history[0], history[1], history[2]);
  CHECK(xi.norm() == Approx(before).epsilon(1e-14));
  CHECK(std::abs(xi.dot(g.normal)) <= 1e-14 * before);
  CHECK(f.tangential.isApprox(-k_t * xi, 1e-13));
}

TEST_CASE("tangential dashpots: Tsuji alpha sqrt(m* k_t), LIGGGHTS sqrt(2/3) of it", "[contact][tangential]") {
  const double k_t = 8.0 * 2.5e7 * std::sqrt(3.75e-5 * 2e-7), m = 8.8e-10, alpha = tsuji_alpha(0.9);
  const Vec3 v_t(0.0, 2e-4, 0.0);  // small enough to stay below the Coulomb limit
  for (auto form : {TangentialDashpot::Tsuji, TangentialDashpot::Liggghts}) {
    HertzMindlinTsuji::Params p;
    p.tangential.dashpot = form;
    const HertzMindlinTsuji model(p);
    std::array<double, 3> history{};
    const double dt = 1e-9;
    const ContactForce f = model.evaluate(geometry(Vec3::UnitZ(), v_t), model.coefficients(pair()), history.data(), dt);
    const double eta = (form == TangentialDashpot::Tsuji ? 1.0 : std::sqrt(2.0 / 3.0)) * alpha * std::sqrt(m * k_t);
    CHECK(f.tangential.isApprox(-k_t * dt * v_t - eta * v_t, 1e-13));
  }
}

TEST_CASE("Coulomb cap |F_t| <= mu |F_n| with the total F_n, and the history reset", "[contact][tangential]") {
  const HertzMindlinTsuji model;  // Tsuji tangential dashpot
  const auto c = model.coefficients(pair());
  std::array<double, 3> history{};
  const double dt = 1e-8;
  const Vec3 v_t(0.05, -0.02, 0.0);
  const PairGeometry g = geometry(Vec3::UnitZ(), v_t, 0.01);
  ContactForce f;
  bool slipped = false;
  for (int step = 0; step < 400; ++step) {
    f = model.evaluate(g, c, history.data(), dt);
    const double normal_force = -f.force.dot(g.normal);  // elastic + dashpot
    CHECK(f.tangential.norm() <= 0.3 * std::abs(normal_force) * (1.0 + 1e-14));
    if (f.tangential.norm() >= 0.3 * normal_force * (1.0 - 1e-14)) {
      slipped = true;
      // Sliding: F_t opposes v_t ...
      CHECK(f.tangential.normalized().isApprox(-v_t.normalized(), 1e-12));
      // ... and the reset history reproduces the capped force through -k_t xi - eta_t v_t.
      const double k_t = 8.0 * 2.5e7 * std::sqrt(3.75e-5 * 2e-7);
      const double eta = tsuji_alpha(0.9) * std::sqrt(8.8e-10 * k_t);
      const Vec3 xi(history[0], history[1], history[2]);
      CHECK((-k_t * xi - eta * v_t).isApprox(f.tangential, 1e-12));
    }
  }
  CHECK(slipped);
  // mu = 0: no tangential force at all.
  particles::PairMaterial frictionless = pair();
  frictionless.friction = 0.0;
  history = {};
  CHECK(model.evaluate(g, model.coefficients(frictionless), history.data(), dt).tangential.norm() == 0.0);
}

TEST_CASE("linear tangential spring: k_t = r k, eta_t = 2 zeta sqrt(m* k_t)", "[contact][tangential]") {
  LinearSpringDashpotFriction::Params p;
  p.normal.stiffness = 400.0;
  const LinearSpringDashpotFriction model(p);
  const auto c = model.coefficients(pair());
  std::array<double, 3> history{};
  const Vec3 v_t(1e-4, 0.0, 0.0);
  const double dt = 1e-7, k_t = 400.0 * 2.0 / 7.0, m = 8.8e-10;
  const double eta = 2.0 * damping_ratio_from_restitution(0.9) * std::sqrt(m * k_t);
  const ContactForce f = model.evaluate(geometry(Vec3::UnitZ(), v_t), c, history.data(), dt);
  CHECK(f.tangential.isApprox(-k_t * dt * v_t - eta * v_t, 1e-13));
  p.tangential.stiffness_ratio = 0.0;
  CHECK_THROWS_AS(LinearSpringDashpotFriction(p), InvalidParameter);
}
