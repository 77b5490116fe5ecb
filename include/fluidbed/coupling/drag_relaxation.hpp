// Stiff drag exchange in one cell, advanced exactly (exponential) or by backward Euler, with the
// gas + solids momentum conserved exactly. Needed because the gas-side drag relaxation rate
// beta/(eps rho_g) ~ 2.9e5 s^-1 (SPEC §6.3) limits explicit AB3 to lambda dt <= 6/11 (SPEC §6.1).
// Model (per unit mixture volume, model A drag, SPEC §3.1), a_g = eps rho_g, a_s = (1-eps) rho_p:
//   a_g du/dt = -beta (u - v) + s_g,    a_s dv/dt = +beta (u - v) + s_s
// with beta and the other forces s_g, s_s [N m^-3] held constant over the step. Then
//   M = a_g u + a_s v:  M(dt) = M(0) + (s_g + s_s) dt                    (drag cancels exactly)
//   w = u - v:  dw/dt = -lambda w + sigma,  lambda = beta (1/a_g + 1/a_s),  sigma = s_g/a_g - s_s/a_s
//   exact:      w(dt) = w(0) e^(-lambda dt) + sigma (1 - e^(-lambda dt))/lambda
//   impulse on the solids J = int_0^dt beta w dt' = beta [w0 phi1 + sigma (dt - phi1)/lambda],
//   phi1 = (1 - e^(-lambda dt))/lambda;  backward Euler: w(dt) = (w0 + sigma dt)/(1 + lambda dt).
// Both are stable for every dt and reach the steady slip sigma/lambda; the exact one has no
// error at all for constant beta and sources. How to use it in a scene: docs/coupling.md.
// Tested in tests/unit/coupling/drag_relaxation_test.cpp (closed form, conservation, and the
// largest stable dt of explicit AB3 vs these treatments at eps = 0.36, 0.40, 0.45).
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <cmath>
#include <string>

namespace fluidbed::coupling {

struct TwoPhaseCell {
  real gas_inertia = 0.0;     // a_g = eps rho_g [kg m^-3]
  real solids_inertia = 0.0;  // a_s = (1 - eps) rho_p [kg m^-3]
  real beta = 0.0;            // [kg m^-3 s^-1]
  void validate() const {
    require_positive("TwoPhaseCell.gas_inertia", gas_inertia);
    require_positive("TwoPhaseCell.solids_inertia", solids_inertia);
    require_non_negative("TwoPhaseCell.beta", beta);
  }
  // lambda [s^-1], the decay rate of the slip; explicit AB3 needs lambda dt <= 6/11.
  real relaxation_rate() const { return beta * (1.0 / gas_inertia + 1.0 / solids_inertia); }
};

struct SlipState {
  Vec3 gas_velocity = Vec3::Zero();     // u [m s^-1]
  Vec3 solids_velocity = Vec3::Zero();  // v [m s^-1]
  Vec3 gas_source = Vec3::Zero();       // s_g: every other force on the gas [N m^-3]
  Vec3 solids_source = Vec3::Zero();    // s_s: every other force on the solids [N m^-3]
};

struct RelaxedSlip {
  Vec3 gas_velocity;     // u(dt) [m s^-1]
  Vec3 solids_velocity;  // v(dt) [m s^-1]
  Vec3 drag_impulse;     // J = int beta (u - v) dt on the solids (the gas gets -J) [N s m^-3]
};

namespace detail {
// Velocities from the mixture momentum M and the slip w.
inline RelaxedSlip split_momentum(const TwoPhaseCell& c, const Vec3& momentum, const Vec3& slip, const Vec3& impulse) {
  const real total = c.gas_inertia + c.solids_inertia;
  return {(momentum + c.solids_inertia * slip) / total, (momentum - c.gas_inertia * slip) / total, impulse};
}
}  // namespace detail

// Exact (exponential) drag step over dt [s].
inline RelaxedSlip relax_slip_exactly(const TwoPhaseCell& c, const SlipState& s, real dt) {
  c.validate();
  require_positive("dt", dt);
  const Vec3 momentum = c.gas_inertia * s.gas_velocity + c.solids_inertia * s.solids_velocity + (s.gas_source + s.solids_source) * dt;
  const Vec3 w0 = s.gas_velocity - s.solids_velocity;
  const Vec3 sigma = s.gas_source / c.gas_inertia - s.solids_source / c.solids_inertia;
  const real lambda = c.relaxation_rate();
  const real x = lambda * dt;
  real phi1, phi2;  // phi1 = int_0^dt e^(-lambda t) dt;  phi2 = (dt - phi1)/lambda
  if (x < 1e-4) {   // series: avoids the cancellation in dt - phi1
    phi1 = dt * (1.0 - x / 2.0 + x * x / 6.0);
    phi2 = dt * dt * (0.5 - x / 6.0 + x * x / 24.0);
  } else {
    phi1 = -std::expm1(-x) / lambda;
    phi2 = (dt - phi1) / lambda;
  }
  const Vec3 w1 = w0 * std::exp(-x) + sigma * phi1;
  const Vec3 impulse = c.beta * (w0 * phi1 + sigma * phi2);
  return detail::split_momentum(c, momentum, w1, impulse);
}

// Backward-Euler (semi-implicit) drag step: first order, also stable for every dt.
inline RelaxedSlip relax_slip_backward_euler(const TwoPhaseCell& c, const SlipState& s, real dt) {
  c.validate();
  require_positive("dt", dt);
  const Vec3 momentum = c.gas_inertia * s.gas_velocity + c.solids_inertia * s.solids_velocity + (s.gas_source + s.solids_source) * dt;
  const Vec3 w0 = s.gas_velocity - s.solids_velocity;
  const Vec3 sigma = s.gas_source / c.gas_inertia - s.solids_source / c.solids_inertia;
  const Vec3 w1 = (w0 + sigma * dt) / (1.0 + c.relaxation_rate() * dt);
  return detail::split_momentum(c, momentum, w1, c.beta * w1 * dt);
}

// Many particles in a cell, particle velocities frozen over the step (their own drag rate
// beta/((1-eps) rho_p) ~ 220 s^-1 is not stiff): the gas relaxes exactly towards their
// drag-weighted mean v_bar,  a_g du/dt = -B (u - v_bar) + s_g,  B = sum_p w_pc K_p / V_cell.
// Returns the step-averaged gas velocity u_bar = (1/dt) int u dt. Giving each particle the drag
// K_p (u_bar - v_p) and the gas its reaction moves the gas exactly to u(dt) and conserves
// momentum exactly (docs/coupling.md).
inline Vec3 step_averaged_gas_velocity(real gas_inertia, real drag_density, const Vec3& u0, const Vec3& v_bar,
                                       const Vec3& gas_source, real dt) {
  require_positive("gas_inertia", gas_inertia);
  require_non_negative("drag_density", drag_density);
  require_positive("dt", dt);
  const real x = drag_density / gas_inertia * dt;
  if (x < 1e-4) {  // u_bar = u0 + (s_g/a_g - (B/a_g)(u0 - v_bar)) dt/2 + O(x^2)
    const Vec3 rate = gas_source / gas_inertia - (drag_density / gas_inertia) * (u0 - v_bar);
    return u0 + rate * (0.5 * dt) * (1.0 - x / 3.0);
  }
  const Vec3 target = v_bar + gas_source / drag_density;  // where the gas would settle
  return target + (u0 - target) * (-std::expm1(-x) / x);
}

// The many-particle form of the exponential treatment, for a scene (recipe in docs/coupling.md):
// with K_p from InterphaseForces (ParticleCouplingParts::drag_coefficient),
//   B_c = sum_p w_pc K_p / V_cell,  v_bar_c = sum_p w_pc K_p v_p / (B_c V_cell),
//   u_bar_c = step_averaged_gas_velocity(eps_c rho_c, B_c, u_c, v_bar_c, s_g,c, dt),
//   f_p = K_p (sum_c w_pc u_bar_c - v_p) on the particles, -w_pc f_p / V_cell on the gas.
struct DragExchange {
  const voidage::TransferWeights& weights;
  const ArrayX& drag_coefficient;     // K_p [kg s^-1]
  const Matrix3X& particle_velocity;  // v_p [m s^-1]
  real cell_volume;                   // V_cell [m^3]

  // B_c [kg m^-3 s^-1] and v_bar_c [m s^-1] (0 in a cell without particles).
  void cell_densities(Index cells, ArrayX& drag_density, Matrix3X& mean_velocity) const {
    check();
    drag_density.setZero(cells);
    mean_velocity.setZero(3, cells);
    for (Index p = 0; p < weights.particle_count(); ++p)
      for (Index k = weights.begin(p); k < weights.end(p); ++k) {
        const real share = weights.weight(k) * drag_coefficient(p) / cell_volume;
        drag_density(weights.cell(k)) += share;
        mean_velocity.col(weights.cell(k)) += share * particle_velocity.col(p);
      }
    for (Index c = 0; c < cells; ++c)
      if (drag_density(c) > 0.0) mean_velocity.col(c) /= drag_density(c);
  }
  // u_bar per cell from the gas inertia eps rho [kg m^-3], velocity u and other-force density s_g.
  void step_averaged_gas(const ArrayX& gas_inertia, const Matrix3X& gas_velocity, const Matrix3X& gas_source, real dt,
                         Matrix3X& averaged) const {
    const Index cells = gas_inertia.size();
    ArrayX b;
    Matrix3X v_bar;
    cell_densities(cells, b, v_bar);
    averaged.resize(3, cells);
    for (Index c = 0; c < cells; ++c)
      averaged.col(c) =
          step_averaged_gas_velocity(gas_inertia(c), b(c), gas_velocity.col(c), v_bar.col(c), gas_source.col(c), dt);
  }
  // Drag with the given gas velocity field, added to particle_force and cell_force_density with the
  // same exact momentum balance as InterphaseForces.
  void apply(const Matrix3X& gas_velocity, Matrix3X& particle_force, Matrix3X& cell_force_density) const {
    check();
    const real inv_volume = 1.0 / cell_volume;
    for (Index p = 0; p < weights.particle_count(); ++p) {
      const Vec3 f = drag_coefficient(p) * (voidage::sample(weights, p, gas_velocity) - particle_velocity.col(p));
      particle_force.col(p) += f;
      for (Index k = weights.begin(p); k < weights.end(p); ++k)
        cell_force_density.col(weights.cell(k)) -= (weights.weight(k) * inv_volume) * f;
    }
  }

 private:
  void check() const {
    require_positive("DragExchange.cell_volume", cell_volume);
    if (drag_coefficient.size() != weights.particle_count() || particle_velocity.cols() != weights.particle_count())
      throw InvalidParameter("DragExchange particle count", static_cast<double>(drag_coefficient.size()),
                             "the weights' particle count " + std::to_string(weights.particle_count()));
  }
};

}  // namespace fluidbed::coupling
