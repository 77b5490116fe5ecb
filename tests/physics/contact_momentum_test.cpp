// Momentum balance of an oblique, spinning, frictional collision of two unequal spheres with
// HertzMindlinTsuji: linear momentum is conserved to round-off by every integrator (the pair
// force is antisymmetric and each integrator is linear in it); angular momentum about a fixed
// point is conserved to round-off by velocity Verlet when the lever arms add up to the centre
// distance (R_i - delta/2), and with the engine's arms R_i it changes by exactly
// dt * sum delta n x F_t (the arms overshoot the centre distance by delta).
#include <catch2/catch.hpp>

#include <fluidbed/contact/collision.hpp>
#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/core/constants.hpp>

#include <cmath>
#include <cstdio>
#include <type_traits>

using namespace fluidbed;
using namespace fluidbed::contact;

namespace {

struct Balance {
  Vec3 momentum, angular_momentum;
  double momentum_scale, angular_scale;  // sums of magnitudes, for round-off tolerances
};

Balance balance(const SphereState& a, const SphereState& b) {
  Balance out;
  out.momentum = a.mass * a.velocity + b.mass * b.velocity;
  out.momentum_scale = a.mass * a.velocity.norm() + b.mass * b.velocity.norm();
  out.angular_momentum.setZero();
  out.angular_scale = 0.0;
  for (const SphereState* s : {&a, &b}) {
    const double inertia = 0.4 * s->mass * s->radius * s->radius;
    out.angular_momentum += s->mass * s->position.cross(s->velocity) + inertia * s->angular_velocity;
    out.angular_scale += s->mass * s->position.norm() * s->velocity.norm() + inertia * s->angular_velocity.norm();
  }
  return out;
}

CollisionSetup oblique_pair(LeverArm arm, double dt) {
  const particles::Material m = particles::paper_material();
  CollisionSetup s;
  s.dt = dt;
  s.lever_arm = arm;
  s.first.radius = 75e-6;
  s.second.radius = 50e-6;
  s.first.mass = m.density * sphere_volume(s.first.radius);
  s.second.mass = m.density * sphere_volume(s.second.radius);
  // Centres offset sideways by 0.6 (R1 + R2): a glancing impact that slides, then sticks.
  s.first.position = Vec3(-52e-6, 20e-6, 10e-6);
  s.second.position = Vec3(52e-6, 20e-6 + 0.6 * 125e-6, 15e-6);  // gap 3.3 um
  s.first.velocity = Vec3(0.30, 0.05, 0.02);
  s.second.velocity = Vec3(-0.20, 0.0, -0.01);
  s.first.angular_velocity = Vec3(100.0, -300.0, 2000.0);
  s.second.angular_velocity = Vec3(0.0, 500.0, -800.0);
  return s;
}

struct TorqueSum {
  Vec3 sum = Vec3::Zero();
  double tangential_peak = 0.0;
  void operator()(const PairGeometry& g, const ContactForce& f) {
    sum += g.overlap * g.normal.cross(f.tangential);
    tangential_peak = std::max(tangential_peak, f.tangential.norm());
  }
};

template <class Motion>
void run(LeverArm arm, const char* label) {
  const HertzMindlinTsuji model;
  particles::PairMaterial pair = particles::mix(particles::paper_material(), particles::paper_material());
  pair.friction = 0.3;
  pair.restitution = 0.7;
  const auto c = model.coefficients(pair);
  const double dt = 2e-9;  // ~2000 steps per contact
  const CollisionSetup s = oblique_pair(arm, dt);
  TorqueSum torque;
  const CollisionResult r = simulate_collision<HertzMindlinTsuji, Motion>(model, c, s, torque);
  REQUIRE(r.separated);
  REQUIRE(torque.tangential_peak > 0.0);
  const Balance before = balance(s.first, s.second), after = balance(r.first, r.second);
  const double dp = (after.momentum - before.momentum).norm() / before.momentum_scale;
  const Vec3 expected_dl = arm == LeverArm::Radius ? Vec3(dt * torque.sum) : Vec3::Zero();
  const double dl = (after.angular_momentum - before.angular_momentum - expected_dl).norm() / before.angular_scale;
  const double lever_effect = (dt * torque.sum).norm() / before.angular_scale;
  std::printf("%-15s %-16s steps %lld in contact %lld: |dP|/P %.1e  |dL - expected|/L %.1e  (delta n x F_t term %.1e)\n",
              Motion::name, label, (long long)r.steps, (long long)r.contact_steps, dp, dl, lever_effect);
  INFO(Motion::name << " " << label);
  // Round-off: a few thousand steps of O(1e-16) relative errors each.
  CHECK(dp < 1e-12);
  if constexpr (std::is_same_v<Motion, integrate::VelocityVerletMotion>) {
    CHECK(dl < 1e-12);
    if (arm == LeverArm::Radius) CHECK(lever_effect > 1e-9);  // the term is real, not round-off
  } else if constexpr (std::is_same_v<Motion, integrate::MultistepMotion<3>>) {
    // AB3 is exact in free flight but not symplectic: in contact x x v drifts at its
    // truncation error, O(dt^3) per step (measured ~1e-12 here); allow 1e-9.
    CHECK(dl < 1e-9);
  } else {
    // Euler: (x + h v) x (v + h a) leaves the first-order term h^2 v x a per step (measured
    // 1.5e-6 here); allow 1e-5.
    CHECK(dl < 1e-5);
  }
}

}  // namespace

TEST_CASE("oblique frictional pair collision conserves momentum", "[contact][momentum]") {
  run<integrate::VelocityVerletMotion>(LeverArm::OverlapMidpoint, "arms R - delta/2");
  run<integrate::VelocityVerletMotion>(LeverArm::Radius, "arms R");
  run<integrate::MultistepMotion<3>>(LeverArm::OverlapMidpoint, "arms R - delta/2");
  run<integrate::MultistepMotion<3>>(LeverArm::Radius, "arms R");
  run<integrate::ExplicitEulerMotion>(LeverArm::OverlapMidpoint, "arms R - delta/2");
}
