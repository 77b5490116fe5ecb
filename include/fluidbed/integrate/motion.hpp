// Integrators for Newtonian motion (x' = v, v' = a) behind one two-phase interface, so a
// scene can swap them: before_forces() runs before the forces are evaluated, after_forces()
// after. Each works on flat blocks (3N positions, 3N velocities, 3N accelerations).
//   MultistepMotion<AB, Stored>: x and v each advanced by an Adams–Bashforth block (SPEC §6.4
//                        applies AB3 to the state (x, v) this way); forces at x_n, v_n. Stored
//                        is the type of the past rates' rings (AB3FloatRingMotion: float).
//   VelocityVerletMotion: kick–drift–kick; forces at x_{n+1} with v_{n+1/2}.
//   ExplicitEulerMotion:  x_{n+1} = x_n + dt v_n, v_{n+1} = v_n + dt a_n (first order, reference).
// `rates_from_forces`: the motion can take F and 1/m instead of a (after_forces_scaled), so
// the engine stores no acceleration arrays for it.
// Tested in tests/unit/integrate/motion_test.cpp (harmonic oscillator orders).
#pragma once

#include <fluidbed/integrate/adams_bashforth.hpp>
#include <fluidbed/integrate/history_checkpoint.hpp>

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

// Before a loop whose iterations touch disjoint data (each at its own index), which the
// compiler cannot prove: vectorise it without run-time alias checks.
#if defined(__clang__)
#define FLUIDBED_INDEPENDENT_ITERATIONS _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define FLUIDBED_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define FLUIDBED_INDEPENDENT_ITERATIONS
#endif

namespace fluidbed::integrate {

template <int Order, class Stored = real>
class MultistepMotion {
 public:
  using History = AdamsBashforth<Order, Stored>;
  // The method's name (the ring's type does not change the method; `ring` names it).
  static constexpr const char* name = Order == 3 ? "AB3" : (Order == 2 ? "AB2" : (Order == 1 ? "AB1" : "AB4"));
  static constexpr const char* ring = std::is_same_v<Stored, float> ? "float" : "double";
  static constexpr int order = Order;
  static constexpr bool forces_after_drift = false;  // forces are evaluated at (x_n, v_n)
  // after_forces_scaled() forms a = F / m inside the velocity update: the caller keeps no
  // acceleration arrays (bit-identical to after_forces() on a = force * inverse_mass).
  static constexpr bool rates_from_forces = true;

  // `values` = 3N translational values; `spin_values` = 3N when rotation is integrated, else 0.
  void resize(Index values, Index spin_values = 0) {
    position_.resize(values);
    velocity_.resize(values);
    spin_.resize(spin_values);
  }
  void reset() {
    position_.reset();
    velocity_.reset();
    spin_.reset();
  }
  void before_forces(real*, real*, const real*, Index, real) {}
  void after_forces(real* x, real* v, const real* a, Index, real dt) {
    position_.advance(x, v, dt);  // uses v_n: must come before the velocity update
    velocity_.advance(v, a, dt);
  }
  // The same with a = force * inverse_mass per particle (3 values per particle).
  void after_forces_scaled(real* x, real* v, const real* force, const real* inverse_mass, Index, real dt) {
    position_.advance(x, v, dt);
    velocity_.template advance_scaled<3>(v, force, inverse_mass, dt);
  }
  void spin_after_forces_scaled(real* w, const real* torque, const real* inverse_inertia, Index, real dt) {
    spin_.template advance_scaled<3>(w, torque, inverse_inertia, dt);
  }
  // after_forces_scaled and spin_after_forces_scaled in one pass over the particles (w, torque,
  // inverse_inertia null: no spin), cut into `threads` OpenMP ranges; per value the same
  // arithmetic, so the same bits for any `threads`. `values` = 3N.
  void after_forces_fused(real* x, real* v, const real* force, const real* inverse_mass, real* w, const real* torque,
                          const real* inverse_inertia, Index values, real dt, int threads) {
    const bool spin = w != nullptr;
    if (position_.history_depth() != velocity_.history_depth() ||
        (spin && spin_.history_depth() != position_.history_depth())) {  // seeded apart: one block at a time
      after_forces_scaled(x, v, force, inverse_mass, values, dt);
      if (spin) spin_after_forces_scaled(w, torque, inverse_inertia, values, dt);
      return;
    }
    const Pass px = position_.begin_pass(dt), pv = velocity_.begin_pass(dt);
    const Pass pw = spin ? spin_.begin_pass(dt) : Pass{};
    with_used_rates(px.used, [&](auto used) {
      fused<decltype(used)::value>(px, pv, pw, x, v, force, inverse_mass, w, torque, inverse_inertia, values, dt, threads);
    });
    position_.end_pass();
    velocity_.end_pass();
    if (spin) spin_.end_pass();
  }
  // after_forces_fused over the caller's blocks of particles (blocks.blocks(), blocks.begin(b),
  // blocks.end(b): consecutive ranges covering all particles), in an OpenMP loop over the
  // blocks: `before_block(b)` (which may add to the block's forces) and then the block's advance.
  // The same arithmetic per value, so the same bits as before_block on every block followed by
  // after_forces_fused.
  template <class Blocks, class BeforeBlock>
  void after_forces_blocks(real* x, real* v, const real* force, const real* inverse_mass, real* w, const real* torque,
                           const real* inverse_inertia, Index values, real dt, int threads, const Blocks& blocks,
                           BeforeBlock&& before_block) {
    const bool spin = w != nullptr;
    if (position_.history_depth() != velocity_.history_depth() ||
        (spin && spin_.history_depth() != position_.history_depth())) {
      const Index count = blocks.blocks();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#endif
      for (Index b = 0; b < count; ++b) before_block(b);
      after_forces_fused(x, v, force, inverse_mass, w, torque, inverse_inertia, values, dt, threads);
      return;
    }
    const Pass px = position_.begin_pass(dt), pv = velocity_.begin_pass(dt);
    const Pass pw = spin ? spin_.begin_pass(dt) : Pass{};
    with_used_rates(px.used, [&](auto used) {
      constexpr int Used = decltype(used)::value;
      const Index count = blocks.blocks();
      (void)threads;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#endif
      for (Index b = 0; b < count; ++b) {
        before_block(b);
        if (spin)
          advance_particles<Used, true>(px, pv, pw, x, v, force, inverse_mass, w, torque, inverse_inertia,
                                        blocks.begin(b), blocks.end(b), dt);
        else
          advance_particles<Used, false>(px, pv, px, x, v, force, inverse_mass, w, torque, inverse_inertia,
                                         blocks.begin(b), blocks.end(b), dt);
      }
    });
    position_.end_pass();
    velocity_.end_pass();
    if (spin) spin_.end_pass();
  }
  // First-order block (angular velocity from angular acceleration), same scheme.
  void spin_before_forces(real*, const real*, Index, real) {}
  void spin_after_forces(real* w, const real* alpha, Index, real dt) { spin_.advance(w, alpha, dt); }
  void permute(const std::vector<Index>& new_to_old, int components) {
    position_.permute(new_to_old, components);
    velocity_.permute(new_to_old, components);
    if (spin_.size() > 0) spin_.permute(new_to_old, components);
  }
  History& spin_history() { return spin_; }
  const History& spin_history() const { return spin_; }
  History& position_history() { return position_; }
  History& velocity_history() { return velocity_; }
  const History& position_history() const { return position_; }
  const History& velocity_history() const { return velocity_; }
  // The derivative histories, for bit-identical restarts (scene/scene_checkpoint.hpp).
  template <class Writer>
  void save_state(Writer& out, const std::string& prefix) const {
    save_history(out, prefix + ".position", position_);
    save_history(out, prefix + ".velocity", velocity_);
    save_history(out, prefix + ".spin", spin_);
  }
  template <class Reader>
  void load_state(Reader& in, const std::string& prefix) {
    load_history(in, prefix + ".position", position_);
    load_history(in, prefix + ".velocity", velocity_);
    load_history(in, prefix + ".spin", spin_);
  }

 private:
  using Pass = typename History::Pass;

  // f(std::integral_constant<int, Used>) for the number of past rates the pass uses (1 while the
  // history fills, then Order): the advance is compiled once per count, its loops unrolled.
  template <class F>
  static void with_used_rates(int used, F&& f) {
    switch (used) {
      case 1:
        f(std::integral_constant<int, 1>{});
        break;
      case 2:
        if constexpr (Order >= 2) f(std::integral_constant<int, 2>{});
        break;
      case 3:
        if constexpr (Order >= 3) f(std::integral_constant<int, 3>{});
        break;
      default:
        if constexpr (Order >= 4) f(std::integral_constant<int, 4>{});
        break;
    }
  }

  template <int Used>
  static void fused(const Pass& px, const Pass& pv, const Pass& pw, real* x, real* v, const real* force,
                    const real* inverse_mass, real* w, const real* torque, const real* inverse_inertia, Index values,
                    real dt, int threads) {
    const Index n = values / 3;
    if (w != nullptr)
      advance_range<Used, true>(px, pv, pw, x, v, force, inverse_mass, w, torque, inverse_inertia, n, dt, threads);
    else
      advance_range<Used, false>(px, pv, px, x, v, force, inverse_mass, w, torque, inverse_inertia, n, dt, threads);
  }

  // x, v (and w) of particles [0, n), cut into `threads` static ranges.
  template <int Used, bool Spin>
  static void advance_range(const Pass& rx, const Pass& rv, const Pass& rw, real* x, real* v, const real* force,
                            const real* inverse_mass, real* w, const real* torque, const real* inverse_inertia, Index n,
                            real dt, int threads) {
#ifdef _OPENMP
    if (threads > 1) {
#pragma omp parallel num_threads(threads)
      {
        const Index team = omp_get_num_threads(), t = omp_get_thread_num();
        advance_particles<Used, Spin>(rx, rv, rw, x, v, force, inverse_mass, w, torque, inverse_inertia, n * t / team,
                                      n * (t + 1) / team, dt);
      }
      return;
    }
#else
    (void)threads;
#endif
    advance_particles<Used, Spin>(rx, rv, rw, x, v, force, inverse_mass, w, torque, inverse_inertia, 0, n, dt);
  }

  // Particles [e0, e1), a tile at a time: each particle's 1/m (1/I) is first spread over its
  // three values, so the updates below are plain loops over values. Each value is read and
  // written at its own index only, in every array (the ring's store included): the iterations
  // are independent, which FLUIDBED_INDEPENDENT_ITERATIONS tells the compiler (GCC otherwise
  // keeps the loop scalar for fear of aliasing). Per value the arithmetic is unchanged
  // (docs/performance.md "Session 7").
  template <int Used, bool Spin>
  static void advance_particles(const Pass& rx, const Pass& rv, const Pass& rw, real* x, real* v,
                                const real* force, const real* inverse_mass, real* w, const real* torque,
                                const real* inverse_inertia, Index e0, Index e1, real dt) {
    constexpr Index tile = 64;
    alignas(64) real scale[3 * tile];
    const Pass lx = rx, lv = rv, lw = rw;  // local copies: their pointers are not reloaded after each store
    for (Index t0 = e0; t0 < e1; t0 += tile) {
      const Index m = std::min(tile, e1 - t0), i0 = 3 * t0;
      spread(inverse_mass + t0, m, scale);
      FLUIDBED_INDEPENDENT_ITERATIONS
      for (Index k = 0; k < 3 * m; ++k) {
        const Index i = i0 + k;
        x[i] += dt * lx.template increment<Used>(i, v[i]);  // v_n: before the velocity update
        v[i] += dt * lv.template increment<Used>(i, force[i] * scale[k]);
      }
      if constexpr (Spin) {
        spread(inverse_inertia + t0, m, scale);
        FLUIDBED_INDEPENDENT_ITERATIONS
        for (Index k = 0; k < 3 * m; ++k) {
          const Index i = i0 + k;
          w[i] += dt * lw.template increment<Used>(i, torque[i] * scale[k]);
        }
      }
    }
    (void)lw;
    (void)w;
    (void)torque;
    (void)inverse_inertia;
  }
  // out[3 k + c] = per_particle[k], c = 0, 1, 2.
  static void spread(const real* per_particle, Index m, real* out) {
    for (Index k = 0; k < m; ++k) out[3 * k] = out[3 * k + 1] = out[3 * k + 2] = per_particle[k];
  }

  History position_;
  History velocity_;
  History spin_;
};

using AB3Motion = MultistepMotion<3>;
// AB3 with its past rates (v, F/m, T/I) stored as float: 72 B per particle less memory and 108 B
// less traffic per particle-step. The sum is formed in double, so each past rate is rounded
// once, a relative 2^-24 (tests/unit/integrate/adams_bashforth_test.cpp and
// tests/physics/float_storage_test.cpp bound what that does; docs/performance.md "Session 8").
using AB3FloatRingMotion = MultistepMotion<3, float>;

// Kick–drift–kick. The accelerations passed to before_forces are those of the previous
// after_forces (held by the caller), so the scheme needs no history of its own.
class VelocityVerletMotion {
 public:
  static constexpr const char* name = "velocity-Verlet";
  static constexpr int order = 2;
  static constexpr bool forces_after_drift = true;  // needs a_0 before the first step
  static constexpr bool rates_from_forces = false;   // the caller keeps a between steps
  void resize(Index, Index = 0) {}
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
  void spin_before_forces(real* w, const real* alpha, Index n, real dt) {
    const real half = 0.5 * dt;
    for (Index i = 0; i < n; ++i) w[i] += half * alpha[i];
  }
  void spin_after_forces(real* w, const real* alpha, Index n, real dt) { spin_before_forces(w, alpha, n, dt); }
  void permute(const std::vector<Index>&, int) {}
  template <class Writer>
  void save_state(Writer&, const std::string&) const {}  // no state of its own
  template <class Reader>
  void load_state(Reader&, const std::string&) {}
};

class ExplicitEulerMotion {
 public:
  static constexpr const char* name = "explicit-Euler";
  static constexpr int order = 1;
  static constexpr bool forces_after_drift = false;
  static constexpr bool rates_from_forces = false;
  void resize(Index, Index = 0) {}
  void reset() {}
  void before_forces(real*, real*, const real*, Index, real) {}
  void after_forces(real* x, real* v, const real* a, Index n, real dt) {
    for (Index i = 0; i < n; ++i) {
      x[i] += dt * v[i];
      v[i] += dt * a[i];
    }
  }
  void spin_before_forces(real*, const real*, Index, real) {}
  void spin_after_forces(real* w, const real* alpha, Index n, real dt) {
    for (Index i = 0; i < n; ++i) w[i] += dt * alpha[i];
  }
  void permute(const std::vector<Index>&, int) {}
  template <class Writer>
  void save_state(Writer&, const std::string&) const {}  // no state of its own
  template <class Reader>
  void load_state(Reader&, const std::string&) {}
};

}  // namespace fluidbed::integrate
