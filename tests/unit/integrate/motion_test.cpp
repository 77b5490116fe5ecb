// Motion integrators on a harmonic oscillator x'' = -x: convergence orders and energy behaviour.
#include <fluidbed/integrate/motion.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using fluidbed::real;
namespace integ = fluidbed::integrate;

namespace {

// x(0) = 1, v(0) = 0, integrated to T = 2 (before/after force phases as the engine calls them).
template <class Motion>
double oscillator_error(double dt) {
  Motion motion;
  motion.resize(1);
  real x = 1.0, v = 0.0, a = -x;
  const int steps = static_cast<int>(std::lround(2.0 / dt));
  for (int n = 0; n < steps; ++n) {
    motion.before_forces(&x, &v, &a, 1, dt);
    a = -x;
    motion.after_forces(&x, &v, &a, 1, dt);
  }
  const double t = steps * dt;
  return std::hypot(x - std::cos(t), v + std::sin(t));
}

template <class Motion>
double order_of() {
  return std::log2(oscillator_error<Motion>(0.01) / oscillator_error<Motion>(0.005));
}

}  // namespace

TEST_CASE("motion integrators converge at their stated order", "[integrate]") {
  // AB3 with the AB1/AB2 ramp is second order globally (SPEC §6.2); Verlet second; Euler first.
  // Tolerance 0.15: the observed order at dt = 0.01/0.005 is within a few per cent of the limit.
  CHECK(order_of<integ::AB3Motion>() == Approx(2.0).margin(0.15));
  CHECK(order_of<integ::VelocityVerletMotion>() == Approx(2.0).margin(0.15));
  CHECK(order_of<integ::ExplicitEulerMotion>() == Approx(1.0).margin(0.15));
}

TEST_CASE("AB3 motion with an exact start is third order", "[integrate]") {
  auto error = [](double dt) {
    integ::AB3Motion motion;
    motion.resize(1);
    // History at t = -dt, -2dt from the exact solution x = cos t, v = -sin t.
    const real v1 = -std::sin(-dt), v2 = -std::sin(-2 * dt);
    const real a1 = -std::cos(-dt), a2 = -std::cos(-2 * dt);
    motion.position_history().seed_history({&v1, &v2}, dt);
    motion.velocity_history().seed_history({&a1, &a2}, dt);
    real x = 1.0, v = 0.0, a = 0.0;
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    for (int n = 0; n < steps; ++n) {
      a = -x;
      motion.after_forces(&x, &v, &a, 1, dt);
    }
    return std::hypot(x - std::cos(steps * dt), v + std::sin(steps * dt));
  };
  CHECK(std::log2(error(0.01) / error(0.005)) == Approx(3.0).margin(0.1));
}

TEST_CASE("AB3 is stable up to 0.7236 on the imaginary axis and damps inside it", "[integrate]") {
  // SPEC §6.1: |r| ~ 1 - (3/8)(w dt)^4 per step inside the region; unstable beyond 12/sqrt(275).
  auto amplitude_after = [](double w_dt, int steps) {
    integ::AB3Motion motion;
    motion.resize(1);
    real x = 1.0, v = 0.0, a = 0.0;
    for (int n = 0; n < steps; ++n) {
      a = -w_dt * w_dt * x;  // w = w_dt, dt = 1
      motion.after_forces(&x, &v, &a, 1, 1.0);
    }
    return std::hypot(x, v / w_dt);
  };
  // Note: AB3 on (x, v) for x'' = -w^2 x has eigenvalues +-i w: the same imaginary-axis limit.
  CHECK(amplitude_after(0.70, 20000) < 1.0);
  CHECK(amplitude_after(0.75, 3000) > 1.0);  // (few enough steps that the growth stays finite)
  // Per-step decay at w dt = 0.2: 5.87e-4 (SPEC §6.1). The AB1/AB2 start adds a one-off ~2 %
  // growth, so compare the decay between steps 1000 and 2000: 0.5 % tolerance covers the
  // 3-digit SPEC value and the decaying parasitic roots.
  CHECK(amplitude_after(0.2, 2000) / amplitude_after(0.2, 1000) ==
        Approx(std::pow(1.0 - 5.87e-4, 1000)).epsilon(0.005));
}

TEMPLATE_TEST_CASE("AB3's fused particle pass gives the bits of the separate passes", "[integrate]", integ::AB3Motion,
                   integ::AB3FloatRingMotion) {
  // The engine's after_forces_fused (one vectorised pass over x, v and w, in tiles of 64
  // particles, cut into thread ranges) against after_forces_scaled + spin_after_forces_scaled:
  // per value the same arithmetic, so equal bits, through the AB1 -> AB2 -> AB3 ramp. 130
  // particles: two whole tiles and a partial one; 2 threads cut inside a tile. The same with the
  // rings stored as float (both passes round the same stored rates).
  constexpr fluidbed::Index n = 130, values = 3 * n;
  const real dt = 1e-3;
  for (int threads : {1, 2}) {
    TestType fused, separate;
    fused.resize(values, values);
    separate.resize(values, values);
    std::vector<real> x(values), v(values), w(values), inverse_mass(n), inverse_inertia(n);
    for (fluidbed::Index i = 0; i < values; ++i) {
      x[i] = std::sin(0.37 * i);
      v[i] = std::cos(0.21 * i);
      w[i] = std::sin(0.11 * i + 1.0);
    }
    for (fluidbed::Index e = 0; e < n; ++e) {
      inverse_mass[e] = 1.0 + 0.01 * e;
      inverse_inertia[e] = 2.0 + 0.03 * e;
    }
    std::vector<real> xs = x, vs = v, ws = w, force(values), torque(values);
    for (int step = 0; step < 6; ++step) {
      for (fluidbed::Index i = 0; i < values; ++i) {  // a spring and a rotational drag
        force[i] = -x[i] - 0.1 * v[i];
        torque[i] = -0.5 * w[i];
      }
      fused.after_forces_fused(x.data(), v.data(), force.data(), inverse_mass.data(), w.data(), torque.data(),
                               inverse_inertia.data(), values, dt, threads);
      separate.after_forces_scaled(xs.data(), vs.data(), force.data(), inverse_mass.data(), values, dt);
      separate.spin_after_forces_scaled(ws.data(), torque.data(), inverse_inertia.data(), values, dt);
      INFO("threads " << threads << ", step " << step);
      CHECK(x == xs);
      CHECK(v == vs);
      CHECK(w == ws);
      xs = x, vs = v, ws = w;  // the next step starts from one state (forces from x, v, w)
    }
  }
}
