// Integrators for Newtonian motion (x' = v, v' = a) behind one two-phase interface, so a
// scene can swap them: before_forces() runs before the forces are evaluated, after_forces()
// after. Each works on flat blocks (3N positions, 3N velocities, 3N accelerations).
//   MultistepMotion<AB>: x and v each advanced by an Adams–Bashforth block (SPEC §6.4 applies
//                        AB3 to the state (x, v) this way); forces at x_n, v_n.
//   VelocityVerletMotion: kick–drift–kick; forces at x_{n+1} with v_{n+1/2}.
//   ExplicitEulerMotion:  x_{n+1} = x_n + dt v_n, v_{n+1} = v_n + dt a_n (first order, reference).
// Tested in tests/unit/integrate/motion_test.cpp (harmonic oscillator orders).
#pragma once

#include <fluidbed/integrate/adams_bashforth.hpp>

namespace fluidbed::integrate {

template <int Order>
class MultistepMotion {
 public:
  static constexpr const char* name = Order == 3 ? "AB3" : (Order == 2 ? "AB2" : (Order == 1 ? "AB1" : "AB4"));
  static constexpr int order = Order;

  void resize(Index values) {
    position_.resize(values);
    velocity_.resize(values);
  }
  void reset() {
    position_.reset();
    velocity_.reset();
  }
  void before_forces(real*, real*, const real*, Index, real) {}
  void after_forces(real* x, real* v, const real* a, Index, real dt) {
    position_.advance(x, v, dt);  // uses v_n: must come before the velocity update
    velocity_.advance(v, a, dt);
  }
  void permute(const std::vector<Index>& new_to_old, int components) {
    position_.permute(new_to_old, components);
    velocity_.permute(new_to_old, components);
  }
  AdamsBashforth<Order>& position_history() { return position_; }
  AdamsBashforth<Order>& velocity_history() { return velocity_; }
  const AdamsBashforth<Order>& position_history() const { return position_; }
  const AdamsBashforth<Order>& velocity_history() const { return velocity_; }

 private:
  AdamsBashforth<Order> position_;
  AdamsBashforth<Order> velocity_;
};

using AB3Motion = MultistepMotion<3>;

// Kick–drift–kick. The accelerations passed to before_forces are those of the previous
// after_forces (held by the caller), so the scheme needs no history of its own.
class VelocityVerletMotion {
 public:
  static constexpr const char* name = "velocity-Verlet";
  static constexpr int order = 2;
  void resize(Index) {}
  void reset() {}
  void before_forces(real* x, real* v, const real* a, Index n, real dt) {
    const real half = 0.5 * dt;
    for (Index i = 0; i < n; ++i) {
      v[i] += half * a[i];
      x[i] += dt * v[i];
    }
  }
  void after_forces(real*, real* v, const real* a, Index n, real dt) {
    const real half = 0.5 * dt;
    for (Index i = 0; i < n; ++i) v[i] += half * a[i];
  }
  void permute(const std::vector<Index>&, int) {}
};

class ExplicitEulerMotion {
 public:
  static constexpr const char* name = "explicit-Euler";
  static constexpr int order = 1;
  void resize(Index) {}
  void reset() {}
  void before_forces(real*, real*, const real*, Index, real) {}
  void after_forces(real* x, real* v, const real* a, Index n, real dt) {
    for (Index i = 0; i < n; ++i) {
      x[i] += dt * v[i];
      v[i] += dt * a[i];
    }
  }
  void permute(const std::vector<Index>&, int) {}
};

}  // namespace fluidbed::integrate
