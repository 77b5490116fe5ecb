// Stiff drag exchange (coupling/drag_relaxation.hpp): the exact and backward-Euler steps against
// an RK4 reference, exact momentum conservation, and the ODE experiment of SPEC §6.3: the largest
// stable dt of explicit AB3 against these treatments for the paper's gas and particles at
// eps = 0.36, 0.40, 0.45 (printed as a table; docs/coupling.md quotes it).
#include <fluidbed/coupling/drag_relaxation.hpp>
#include <fluidbed/coupling/interphase_forces.hpp>
#include <fluidbed/coupling/minimum_fluidization.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/drag/drag_law.hpp>
#include <fluidbed/integrate/adams_bashforth.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace fluidbed;
using namespace fluidbed::coupling;

namespace {

// RK4 reference for a_g u' = -beta (u - v) + s_g, a_s v' = beta (u - v) + s_s (3-D), and the
// impulse J = int beta (u - v) dt carried as a third state.
RelaxedSlip rk4_reference(const TwoPhaseCell& c, const SlipState& s, double dt, int steps) {
  Vec3 u = s.gas_velocity, v = s.solids_velocity, J = Vec3::Zero();
  const double h = dt / steps;
  auto du = [&](const Vec3& uu, const Vec3& vv) { return Vec3((-c.beta * (uu - vv) + s.gas_source) / c.gas_inertia); };
  auto dv = [&](const Vec3& uu, const Vec3& vv) { return Vec3((c.beta * (uu - vv) + s.solids_source) / c.solids_inertia); };
  for (int n = 0; n < steps; ++n) {
    const Vec3 k1u = du(u, v), k1v = dv(u, v), k1j = c.beta * (u - v);
    const Vec3 u2 = u + 0.5 * h * k1u, v2 = v + 0.5 * h * k1v;
    const Vec3 k2u = du(u2, v2), k2v = dv(u2, v2), k2j = c.beta * (u2 - v2);
    const Vec3 u3 = u + 0.5 * h * k2u, v3 = v + 0.5 * h * k2v;
    const Vec3 k3u = du(u3, v3), k3v = dv(u3, v3), k3j = c.beta * (u3 - v3);
    const Vec3 u4 = u + h * k3u, v4 = v + h * k3v;
    const Vec3 k4u = du(u4, v4), k4v = dv(u4, v4), k4j = c.beta * (u4 - v4);
    u += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    J += h / 6 * (k1j + 2 * k2j + 2 * k3j + k4j);
  }
  return {u, v, J};
}

// The paper's gas and particles (SPEC Table 1 values, §11): one cell of a bed at eps, gas and
// solids driven by the pressure gradient that carries the mixture, -dp/dy = rho_m g. Then the
// other forces are s_g = -eps dp/dy - eps rho_g g = eps (1-eps)(rho_p - rho_g) g = -s_s, and the
// steady slip is the minimum-fluidization slip: beta(w) w = s_g.
struct PaperCell {
  double eps, rho_g = 1.13, mu = 1.8e-5, rho_p = 1000.0, d = 150e-6, g = 9.81;
  double gas_inertia() const { return eps * rho_g; }
  double solids_inertia() const { return (1 - eps) * rho_p; }
  double source() const { return eps * (1 - eps) * (rho_p - rho_g) * g; }
  double beta_of_slip(double w) const {
    const double re = drag::superficial_reynolds(rho_g, d, eps, std::fabs(w), mu);
    return drag::beta(drag::Beetstra{}, eps, re, mu, d);
  }
  double steady_slip() const {
    FluidizationCase fc;
    return minimum_fluidization_velocity(drag::Beetstra{}, eps, fc) / eps;
  }
};

// Explicit AB3 on (u, v) from rest; beta frozen at beta_frozen (> 0) or from the law each step.
// Stable if the slip error has not grown after `steps` steps.
bool ab3_stable(const PaperCell& pc, double dt, double beta_frozen, int steps = 4000) {
  integrate::AdamsBashforth<3> stepper(2);
  double y[2] = {0.0, 0.0};
  const double w_ss = beta_frozen > 0 ? pc.source() / beta_frozen : pc.steady_slip();
  for (int n = 0; n < steps; ++n) {
    const double w = y[0] - y[1];
    const double b = beta_frozen > 0 ? beta_frozen : pc.beta_of_slip(w);
    const double rate[2] = {(-b * w + pc.source()) / pc.gas_inertia(), (b * w - pc.source()) / pc.solids_inertia()};
    stepper.advance(y, rate, dt);
    if (!std::isfinite(y[0]) || std::fabs(y[0] - y[1] - w_ss) > 10 * w_ss) return false;
  }
  return std::fabs(y[0] - y[1] - w_ss) < w_ss;
}

// Largest stable dt by bisection between a stable and an unstable step (0.05 % resolution).
double largest_stable_dt(const PaperCell& pc, double beta_frozen, double guess) {
  double lo = 0.5 * guess, hi = 2.0 * guess;
  REQUIRE(ab3_stable(pc, lo, beta_frozen));
  REQUIRE_FALSE(ab3_stable(pc, hi, beta_frozen));
  while (hi / lo > 1.0005) {
    const double mid = std::sqrt(lo * hi);
    (ab3_stable(pc, mid, beta_frozen) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEST_CASE("exact slip relaxation matches an RK4 reference and conserves momentum", "[coupling]") {
  const TwoPhaseCell cell{0.4 * 1.13, 600.0, 1.308e5};  // SPEC §4: beta at eps 0.4, U_mf
  SlipState s;
  s.gas_velocity = Vec3(0.02, 0.3, -0.01);
  s.solids_velocity = Vec3(-0.01, 0.05, 0.02);
  s.gas_source = Vec3(10, 3500, -20);
  s.solids_source = Vec3(-5, -3530, 8);
  for (double dt : {1e-8, 3.25e-7, 2e-6, 1e-4}) {
    INFO("dt = " << dt);
    const RelaxedSlip exact = relax_slip_exactly(cell, s, dt);
    // RK4 with lambda h <= 0.01: error ~ (lambda h)^4/120 relative, below 1e-10.
    const int steps = static_cast<int>(std::ceil(cell.relaxation_rate() * dt / 0.01)) + 10;
    const RelaxedSlip ref = rk4_reference(cell, s, dt, steps);
    const double scale = (s.gas_velocity - s.solids_velocity).norm() + 1e-3;
    CHECK((exact.gas_velocity - ref.gas_velocity).norm() <= 1e-10 * scale);
    CHECK((exact.solids_velocity - ref.solids_velocity).norm() <= 1e-10 * scale);
    CHECK((exact.drag_impulse - ref.drag_impulse).norm() <= 1e-9 * (ref.drag_impulse.norm() + 1e-12));
    // Momentum: each phase changes by its own source plus or minus the same impulse.
    const Vec3 gas_change = cell.gas_inertia * (exact.gas_velocity - s.gas_velocity);
    const Vec3 solids_change = cell.solids_inertia * (exact.solids_velocity - s.solids_velocity);
    const double p_scale = cell.solids_inertia * s.solids_velocity.norm() + cell.gas_inertia * s.gas_velocity.norm();
    CHECK((gas_change - (s.gas_source * dt - exact.drag_impulse)).norm() <= 1e-13 * p_scale);
    CHECK((solids_change - (s.solids_source * dt + exact.drag_impulse)).norm() <= 1e-13 * p_scale);
  }
  // No drag: both phases just accelerate.
  const RelaxedSlip free = relax_slip_exactly(TwoPhaseCell{0.45, 600, 0.0}, s, 1e-3);
  CHECK((free.gas_velocity - (s.gas_velocity + s.gas_source * 1e-3 / 0.45)).norm() < 1e-14);
  CHECK(free.drag_impulse.norm() == 0.0);
  CHECK_THROWS_AS(relax_slip_exactly(TwoPhaseCell{0.0, 600, 1.0}, s, 1e-3), InvalidParameter);
  CHECK_THROWS_AS(relax_slip_exactly(cell, s, 0.0), InvalidParameter);
}

TEST_CASE("backward-Euler slip relaxation: first order, conservative, steady state exact", "[coupling]") {
  const TwoPhaseCell cell{0.452, 600.0, 1.308e5};
  SlipState s;
  s.gas_velocity = Vec3(0, 0.5, 0);
  s.gas_source = Vec3(0, 2000, 0);
  s.solids_source = Vec3(0, -2000, 0);
  const double steady = 2000 / cell.beta;  // sigma/lambda
  const RelaxedSlip big = relax_slip_backward_euler(cell, s, 100.0);  // lambda dt = 2.9e7
  CHECK((big.gas_velocity - big.solids_velocity)[1] == Approx(steady).epsilon(3e-6));  // w0/(sigma dt) = 1.1e-6 left
  const Vec3 change = cell.gas_inertia * big.gas_velocity + cell.solids_inertia * big.solids_velocity -
                      cell.gas_inertia * s.gas_velocity;
  CHECK(change.norm() <= 1e-13 * cell.solids_inertia * big.solids_velocity.norm() + 1e-15);
  // Error against the exact step falls by ~2 when dt halves (first order) in the resolved regime.
  auto error = [&](double dt) {
    return (relax_slip_backward_euler(cell, s, dt).gas_velocity - relax_slip_exactly(cell, s, dt).gas_velocity).norm();
  };
  const double dt = 0.05 / cell.relaxation_rate();
  CHECK(error(dt) / error(dt / 2) == Approx(4.0).epsilon(0.05));  // local error O(dt^2)
}

TEST_CASE("step-averaged gas velocity for many particles with frozen velocities", "[coupling]") {
  const double a_g = 0.452, B = 1.3e5;
  const Vec3 u0(0.01, 0.2, 0), v_bar(0, 0.01, 0.002), s_g(0, 2500, 10);
  for (double dt : {1e-10, 3.25e-7, 1e-5}) {
    INFO("dt = " << dt);
    const Vec3 avg = step_averaged_gas_velocity(a_g, B, u0, v_bar, s_g, dt);
    // Reference: midpoint-rule average of u(t) = target + (u0 - target) e^(-B t/a_g).
    const Vec3 target = v_bar + s_g / B;
    Vec3 ref = Vec3::Zero();
    const int m = 20000;
    for (int i = 0; i < m; ++i) ref += target + (u0 - target) * std::exp(-B / a_g * (i + 0.5) * dt / m);
    ref /= m;
    CHECK((avg - ref).norm() <= 1e-9 * ref.norm());
    // The gas reaction -B (u_bar - v_bar) dt plus the source moves the gas exactly to u(dt).
    const Vec3 u_end = target + (u0 - target) * std::exp(-B / a_g * dt);
    const Vec3 moved = u0 + (s_g - B * (avg - v_bar)) * dt / a_g;
    CHECK((moved - u_end).norm() <= 1e-12 * u_end.norm());
  }
  // The two branches (series below x = 1e-4) join.
  const double dt_switch = 1e-4 * a_g / B;
  CHECK((step_averaged_gas_velocity(a_g, B, u0, v_bar, s_g, dt_switch * (1 - 1e-9)) -
         step_averaged_gas_velocity(a_g, B, u0, v_bar, s_g, dt_switch * (1 + 1e-9)))
            .norm() < 1e-12);
}

TEST_CASE("largest stable dt: explicit AB3 against the exact and implicit drag steps (SPEC §6.3)", "[coupling]") {
  std::printf("\nDrag relaxation, paper gas (rho_g 1.13, mu 1.8e-5) and particles (d 150 um, rho_p 1000), Beetstra:\n");
  std::printf("  eps    beta[kg/m3/s]  lambda[1/s]  dt_AB3 linear  (6/11)/lambda  dt_AB3 law-beta  lambda*3.25e-7  exact/BE\n");
  for (double eps : {0.36, 0.40, 0.45}) {
    INFO("eps = " << eps);
    PaperCell pc;
    pc.eps = eps;
    const double w_ss = pc.steady_slip();
    const double beta_ss = pc.beta_of_slip(w_ss);
    const TwoPhaseCell cell{pc.gas_inertia(), pc.solids_inertia(), beta_ss};
    const double lambda = cell.relaxation_rate();
    // Frozen beta: the ODE is linear with eigenvalues 0 and -lambda, so AB3's limit is exactly
    // (6/11)/lambda (SPEC §6.1); the bisection resolves it to 0.05 %, detection to ~0.1 %.
    const double dt_linear = largest_stable_dt(pc, beta_ss, 0.5 / lambda);
    CHECK(dt_linear * lambda == Approx(6.0 / 11.0).epsilon(3e-3));
    // beta from the law at each step: the linearisation is d(beta w)/dw = beta + w dbeta/dw.
    const double h = 1e-6 * w_ss;
    const double beta_eff = (pc.beta_of_slip(w_ss + h) * (w_ss + h) - pc.beta_of_slip(w_ss - h) * (w_ss - h)) / (2 * h);
    const double lambda_eff = beta_eff * (1 / pc.gas_inertia() + 1 / pc.solids_inertia());
    const double dt_law = largest_stable_dt(pc, 0.0, 0.5 / lambda_eff);
    CHECK(dt_law * lambda_eff == Approx(6.0 / 11.0).epsilon(3e-3));
    // The exact step (beta from the law at the step's start) from rest, at up to 1e4 times the AB3
    // limit: bounded, momentum conserved, and converged to the steady slip.
    for (double factor : {0.5, 2.0, 10.0, 1e2, 1e4}) {
      const double dt = factor * dt_law;
      SlipState s;
      s.gas_source = Vec3(0, pc.source(), 0);
      s.solids_source = Vec3(0, -pc.source(), 0);
      for (int n = 0; n < 400; ++n) {
        const double w = s.gas_velocity[1] - s.solids_velocity[1];
        const TwoPhaseCell c{pc.gas_inertia(), pc.solids_inertia(), pc.beta_of_slip(w)};
        const RelaxedSlip r = relax_slip_exactly(c, s, dt);
        s.gas_velocity = r.gas_velocity;
        s.solids_velocity = r.solids_velocity;
      }
      const double w = s.gas_velocity[1] - s.solids_velocity[1];
      CHECK(w == Approx(w_ss).epsilon(1e-9));
      // The sources cancel, so the mixture momentum stays at its initial value 0.
      const double momentum = pc.gas_inertia() * s.gas_velocity[1] + pc.solids_inertia() * s.solids_velocity[1];
      CHECK(std::fabs(momentum) <= 1e-12 * pc.solids_inertia() * std::fabs(s.solids_velocity[1]) + 1e-18);
      const RelaxedSlip be = relax_slip_backward_euler(TwoPhaseCell{pc.gas_inertia(), pc.solids_inertia(), beta_ss},
                                                       SlipState{Vec3::Zero(), Vec3::Zero(), s.gas_source, s.solids_source}, dt);
      CHECK(std::isfinite(be.gas_velocity[1]));
      CHECK(std::fabs(be.gas_velocity[1] - be.solids_velocity[1]) <= 1.0001 * w_ss);
    }
    std::printf("  %.2f   %.4e     %.4e   %.4e s   %.4e s   %.4e s     %.4f          stable to 1e4 x dt_AB3\n", eps,
                beta_ss, lambda, dt_linear, 6.0 / 11.0 / lambda, dt_law, lambda * 3.25e-7);
  }
}

TEST_CASE("exponential drag exchange for many particles: stable beyond AB3's limit, exact momentum", "[coupling]") {
  // One periodic cell at eps 0.4 holding 20 particles of the paper's size with scattered
  // velocities; gas and particles driven by the mixture's pressure gradient (PaperCell sources).
  PaperCell pc;
  pc.eps = 0.4;
  const Index n = 20;
  const double vp = M_PI * pc.d * pc.d * pc.d / 6, mp = pc.rho_p * vp;
  fluid::Grid grid;
  grid.spacing = Vec3::Constant(std::cbrt(n * vp / (1 - pc.eps)));
  grid.periodic = {true, true, true};
  Matrix3X x = Matrix3X::Zero(3, n), v(3, n);
  for (Index p = 0; p < n; ++p) v.col(p) = Vec3(0.002 * std::sin(p), 0.01 * std::cos(3.0 * p), 0.0);
  const ArrayX r = ArrayX::Constant(n, pc.d / 2);
  voidage::TransferWeights w;
  voidage::ExactOverlap{}.build(grid, x, r, w);
  ArrayX eps;
  voidage::voidage_field(grid, w, voidage::sphere_volumes(r), eps);
  REQUIRE(eps(0) == Approx(0.4).epsilon(1e-12));
  const double V = grid.cell_volume();
  const ArrayX rho = ArrayX::Constant(1, pc.rho_g), a_g = eps * pc.rho_g;
  Matrix3X u = Matrix3X::Zero(3, 1), grad_p = Matrix3X::Zero(3, 1), gas_source(3, 1);
  gas_source.col(0) = Vec3(0, pc.source(), 0);                           // -eps dp/dy - eps rho_g g
  const Vec3 particle_other(0, -vp * pc.eps * (pc.rho_p - pc.rho_g) * pc.g, 0);  // -V_p dp/dy - m g
  const double dt_ab3 = 1.8848e-6;  // the AB3 limit measured above at eps 0.4
  auto momentum = [&]() {
    Vec3 m = a_g(0) * V * u.col(0);
    for (Index p = 0; p < n; ++p) m += mp * v.col(p);
    return m;
  };
  for (double factor : {0.5, 10.0, 100.0}) {
    INFO("dt = " << factor << " x the AB3 limit");
    const double dt = factor * dt_ab3;
    u.setZero();
    for (Index p = 0; p < n; ++p) v.col(p) = Vec3(0.002 * std::sin(p), 0.01 * std::cos(3.0 * p), 0.0);
    const Vec3 m0 = momentum();
    const coupling::InterphaseForces<drag::Beetstra> kernel;
    // Long enough for the particles' own relaxation (beta/((1-eps) rho_p) = 218 s^-1): 0.1 s.
    const int steps = static_cast<int>(std::ceil(0.1 / dt));
    for (int step = 0; step < steps; ++step) {
      // K_p from the drag law at the current state (the forces of this call are not used here).
      Matrix3X f_unused = Matrix3X::Zero(3, n), c_unused = Matrix3X::Zero(3, 1);
      coupling::ParticleCouplingParts parts;
      const coupling::GasAtCells gas{&eps, &rho, &u, &grad_p, pc.mu, V};
      kernel.apply(w, gas, v, r, f_unused, c_unused, &parts);
      const DragExchange exchange{w, parts.drag_coefficient, v, V};
      Matrix3X u_bar, f_drag = Matrix3X::Zero(3, n), cell_drag = Matrix3X::Zero(3, 1);
      exchange.step_averaged_gas(a_g, u, gas_source, dt, u_bar);
      exchange.apply(u_bar, f_drag, cell_drag);
      u.col(0) += dt * (gas_source.col(0) + cell_drag.col(0)) / a_g(0);
      for (Index p = 0; p < n; ++p) v.col(p) += dt * (particle_other + f_drag.col(p)) / mp;
    }
    // Momentum: the sources cancel (n V_p eps drho g = V s_g), the drag is exchanged exactly.
    CHECK((momentum() - m0).norm() <= 1e-12 * (mp * n * 0.01));
    // The slip of every particle reaches the minimum-fluidization slip (no splitting error: the
    // source enters the exponential), the particles at rest relative to one another.
    for (Index p = 0; p < n; ++p) CHECK(u(1, 0) - v(1, p) == Approx(pc.steady_slip()).epsilon(1e-6));
  }
  // The same drag explicitly at 10x the AB3 limit blows up (the contrast): forward Euler
  // on the gas side with lambda dt = 5.5 > 2.
  u.setZero();
  v.setZero();
  bool finite = true;
  for (int step = 0; step < 200 && finite; ++step) {
    const double b = pc.beta_of_slip(u(1, 0) - v(1, 0));
    const double drag_density = b * (u(1, 0) - v(1, 0));
    u(1, 0) += 10 * dt_ab3 * (pc.source() - drag_density) / a_g(0);
    v.row(1).array() += 10 * dt_ab3 * (drag_density - pc.source()) / pc.solids_inertia();
    finite = std::fabs(u(1, 0)) < 1e3;
  }
  CHECK_FALSE(finite);
}

TEST_CASE("drag density of a cell equals beta when the particles fill it", "[coupling]") {
  // Particles all inside one cell: B = sum K_p / V_cell = sum V_p beta/((1-eps) V_cell) = beta.
  PaperCell pc;
  pc.eps = 0.45;
  const Index n = 12;
  const double vp = M_PI * pc.d * pc.d * pc.d / 6;
  fluid::Grid grid;
  grid.spacing = Vec3::Constant(std::cbrt(n * vp / (1 - pc.eps)));
  grid.periodic = {true, true, true};
  const Matrix3X x = Matrix3X::Zero(3, n), v = Matrix3X::Zero(3, n);
  const ArrayX r = ArrayX::Constant(n, pc.d / 2);
  voidage::TransferWeights w;
  voidage::ExactOverlap{}.build(grid, x, r, w);
  ArrayX eps;
  voidage::voidage_field(grid, w, voidage::sphere_volumes(r), eps);
  const ArrayX rho = ArrayX::Constant(1, pc.rho_g);
  Matrix3X u(3, 1), grad_p = Matrix3X::Zero(3, 1);
  u.col(0) = Vec3(0, 0.02, 0);
  const coupling::GasAtCells gas{&eps, &rho, &u, &grad_p, pc.mu, grid.cell_volume()};
  Matrix3X f = Matrix3X::Zero(3, n), cf = Matrix3X::Zero(3, 1);
  coupling::ParticleCouplingParts parts;
  coupling::InterphaseForces<drag::Beetstra>{}.apply(w, gas, v, r, f, cf, &parts);
  const DragExchange exchange{w, parts.drag_coefficient, v, grid.cell_volume()};
  ArrayX B;
  Matrix3X v_bar;
  exchange.cell_densities(1, B, v_bar);
  const double re = drag::superficial_reynolds(pc.rho_g, pc.d, eps(0), 0.02, pc.mu);
  CHECK(B(0) == Approx(drag::beta(drag::Beetstra{}, eps(0), re, pc.mu, pc.d)).epsilon(1e-12));
  // ...and the reaction is then exactly -beta (u - v) per unit volume (SPEC §3.1, S).
  CHECK(cf(1, 0) == Approx(-B(0) * 0.02).epsilon(1e-12));
}
