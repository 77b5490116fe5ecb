// An isolated binary collision (two spheres, or a sphere and a plane wall; no gravity, no
// gas) integrated with any Motion integrator of fluidbed/integrate/motion.hpp and any
// ContactModel: the rig behind the restitution / Chung & Ooi tests, the restitution
// resolution benchmark and the two_particle_collision example. It measures what a DEM
// time step does to one contact: the numerical restitution, contact time, peak force and
// overlap, and the post-collision translational and angular velocities.
// Rotation is integrated with the same Motion on (rotation vector, omega), I = (2/5) m R^2.
// Torques use the lever arm R_i (the engine's convention, geometry.hpp) or, with
// LeverArm::OverlapMidpoint, R_i - delta/2 in both the torque and the contact velocity: then
// the two arms add up to the centre distance and a pair conserves angular momentum exactly.
// Tested in tests/physics/restitution_test.cpp, chung_ooi_test.cpp, contact_momentum_test.cpp.
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/wall.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/integrate/motion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace fluidbed::contact {

enum class LeverArm { Radius, OverlapMidpoint };

struct CollisionSetup {
  SphereState first;                // particle i
  SphereState second;               // particle j (unused with a wall)
  bool with_wall = false;           // collide `first` with `wall` instead of `second`
  PlaneWall wall;
  real dt = 0.0;                    // time step [s]
  Index max_steps = 100000000;      // give up (separated = false) after this many steps
  Index steps_after_separation = 8; // free flight after the contact, so multistep histories clear
  LeverArm lever_arm = LeverArm::Radius;
};

struct CollisionResult {
  bool separated = false;      // the contact started and ended within max_steps
  Index steps = 0;             // steps taken
  Index contact_steps = 0;     // force evaluations with overlap > 0
  real contact_time = std::numeric_limits<real>::quiet_NaN();  // overlap > 0 duration [s], zero crossings interpolated
  real max_overlap = 0.0;       // [m]
  real peak_normal_force = 0.0; // largest F_n = -F . n [N]
  real approach_speed = 0.0;    // normal relative speed when the contact starts [m s^-1]
  real separation_speed = 0.0;  // normal relative speed after it, along the last normal [m s^-1]
  real restitution = std::numeric_limits<real>::quiet_NaN();  // separation / approach
  Vec3 last_normal = Vec3::Zero();
  SphereState first, second;    // final states
};

// Called at every force evaluation that finds a contact.
struct NoCollisionObserver {
  void operator()(const PairGeometry&, const ContactForce&) const {}
};

template <class Model, class Motion = integrate::MultistepMotion<3>, class Observer = NoCollisionObserver>
CollisionResult simulate_collision(const Model& model, const typename Model::Coefficients& coefficients,
                                   const CollisionSetup& setup, Observer&& observer = Observer{}) {
  require_positive("collision dt", setup.dt);
  const int bodies = setup.with_wall ? 1 : 2;
  const Index values = 3 * bodies;
  std::array<SphereState, 2> body{setup.first, setup.second};
  for (int b = 0; b < bodies; ++b) {
    require_positive("collision sphere radius", body[b].radius);
    require_positive("collision sphere mass", body[b].mass);
  }
  std::array<real, 6> x{}, v{}, a{}, turn{}, w{}, alpha{};
  for (int b = 0; b < bodies; ++b)
    for (int k = 0; k < 3; ++k) {
      x[3 * b + k] = body[b].position[k];
      v[3 * b + k] = body[b].velocity[k];
      w[3 * b + k] = body[b].angular_velocity[k];
    }
  auto state = [&](int b) {
    SphereState s = body[b];
    s.position = Vec3(x[3 * b], x[3 * b + 1], x[3 * b + 2]);
    s.velocity = Vec3(v[3 * b], v[3 * b + 1], v[3 * b + 2]);
    s.angular_velocity = Vec3(w[3 * b], w[3 * b + 1], w[3 * b + 2]);
    return s;
  };
  // Signed overlap (< 0: gap) for the zero-crossing interpolation.
  auto signed_overlap = [&]() {
    const SphereState s0 = state(0);
    if (setup.with_wall) return s0.radius - wall_distance(setup.wall, s0.position);
    return s0.radius + body[1].radius - (state(1).position - s0.position).norm();
  };

  CollisionResult result;
  std::array<real, (Model::history_size > 0 ? Model::history_size : 1)> history{};
  bool touching = false, started = false, ended = false;
  real previous_overlap = signed_overlap(), start_time = 0.0;
  Index after = 0;

  auto forces = [&](Index evaluation) {
    std::fill(a.begin(), a.end(), 0.0);
    std::fill(alpha.begin(), alpha.end(), 0.0);
    const real overlap_now = signed_overlap();
    const SphereState s0 = state(0), s1 = state(1);
    PairGeometry g;
    const bool contact = setup.with_wall ? wall_contact(setup.wall, s0.position, s0.velocity, s0.angular_velocity,
                                                        s0.radius, s0.mass, g)
                                         : pair_contact(s0, s1, g);
    if (contact && !touching) {
      history.fill(0.0);
      if (!started && previous_overlap <= 0.0) {
        started = true;
        start_time = (evaluation - 1 + previous_overlap / (previous_overlap - overlap_now)) * setup.dt;
        result.approach_speed = approach_speed(g);
      }
    }
    if (!contact && touching && started && !ended) {
      ended = true;
      result.contact_time =
          (evaluation - 1 + previous_overlap / (previous_overlap - overlap_now)) * setup.dt - start_time;
    }
    touching = contact;
    previous_overlap = overlap_now;
    if (!contact) return;
    real arm0 = s0.radius, arm1 = s1.radius;
    if (setup.lever_arm == LeverArm::OverlapMidpoint) {
      arm0 -= 0.5 * g.overlap;
      arm1 -= 0.5 * g.overlap;
      g.contact_velocity = s0.velocity + (arm0 * s0.angular_velocity).cross(g.normal);
      if (!setup.with_wall) g.contact_velocity += -s1.velocity + (arm1 * s1.angular_velocity).cross(g.normal);
    }
    const ContactForce f = model.evaluate(g, coefficients, history.data(), setup.dt);
    observer(g, f);
    ++result.contact_steps;
    result.max_overlap = std::max(result.max_overlap, g.overlap);
    result.peak_normal_force = std::max(result.peak_normal_force, -f.force.dot(g.normal));
    result.last_normal = g.normal;
    const Vec3 torque_axis = g.normal.cross(f.tangential);
    for (int k = 0; k < 3; ++k) {
      a[k] = f.force[k] / s0.mass;
      alpha[k] = arm0 * torque_axis[k] / (0.4 * s0.mass * s0.radius * s0.radius);
      if (!setup.with_wall) {
        a[3 + k] = -f.force[k] / s1.mass;
        alpha[3 + k] = arm1 * torque_axis[k] / (0.4 * s1.mass * s1.radius * s1.radius);
      }
    }
  };

  Motion translation, rotation;
  translation.resize(values);
  rotation.resize(values);
  forces(0);  // accelerations of the initial state (velocity Verlet's first half kick)
  for (Index step = 1; step <= setup.max_steps; ++step) {
    translation.before_forces(x.data(), v.data(), a.data(), values, setup.dt);
    rotation.before_forces(turn.data(), w.data(), alpha.data(), values, setup.dt);
    forces(step);
    translation.after_forces(x.data(), v.data(), a.data(), values, setup.dt);
    rotation.after_forces(turn.data(), w.data(), alpha.data(), values, setup.dt);
    result.steps = step;
    if (!std::isfinite(x[0]) || !std::isfinite(v[0]))
      throw RunAborted(step, "collision sphere 0", "position or velocity", x[0] + v[0]);
    if (ended && ++after >= setup.steps_after_separation) break;
  }
  result.separated = ended;
  result.first = state(0);
  result.second = state(1);
  const Vec3 relative = result.first.velocity - (setup.with_wall ? Vec3::Zero() : Vec3(result.second.velocity));
  result.separation_speed = -relative.dot(result.last_normal);
  if (ended && result.approach_speed > 0.0) result.restitution = result.separation_speed / result.approach_speed;
  return result;
}

}  // namespace fluidbed::contact
