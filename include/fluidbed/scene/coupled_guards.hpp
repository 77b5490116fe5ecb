// Guards of a CFD-DEM scene: a set-up check of dt against the explicit drag relaxation rate,
// and a cheap run-time check of the gas and particle state that stops a failing run with the
// step, the cell or particle and the value (optionally after a last-snapshot callback).
//
// Drag stiffness (SPEC §6.3, §6.1). Per cell, with the drag explicit in both phases, the slip
// w = u - v relaxes at
//   lambda = beta (1/(eps rho_g) + 1/((1 - eps) rho_p)) = 18 mu F(eps, Re) / d^2 ((1 - eps)/rho_g + eps/rho_p)  [s^-1]
// (beta = 18 mu eps (1 - eps) F / d^2, F the normalized drag of the law; the second form stays
// finite at eps = 1), and explicit AB3 needs lambda dt <= 6/11 on the negative real axis
// (SPEC §6.1). Re = rho_g d eps |w| / mu at an assumed slip `slip_speed` (beta grows with Re,
// so a larger slip is the safer guess). The stiffest cell is the densest one and the smallest,
// lightest particle. The paper's gas and particles at eps 0.40 give lambda = 2.9e5 s^-1, so
// dt <= 1.9e-6 s; the paper's 3.25e-7 s is lambda dt = 0.094 (SPEC §6.3). Measured against
// the coupled scene's own largest stable dt in bench/stability_sweep.cpp (docs/stability.md).
// A scene that steps the drag exactly (coupling/drag_relaxation.hpp) opts out (enabled = false).
//
// Run time, every `every_steps` steps: NaN/Inf in the gas conserved block, gas density <= 0,
// gas speed above max_gas_speed, gas eps outside [floor, 1] (and the raw, unfloored eps of the
// last voidage build below the floor), NaN/Inf particle position or velocity, particle speed
// above max_particle_speed. The first failure calls `before_abort` (e.g. to write a last
// snapshot; it must not throw, anything it throws is swallowed) and throws RunAborted.
// Tested in tests/unit/scene/coupled_guards_test.cpp; used by tests/physics/stability_hard_cases_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/drag/drag_law.hpp>
#include <fluidbed/drag/reynolds.hpp>
#include <fluidbed/fluid/grid.hpp>
#include <fluidbed/particles/particle_store.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

namespace fluidbed::scene {

// ---- set-up: dt against the explicit drag relaxation --------------------------------------

struct DragDtGuard {
  bool enabled = true;                    // false: accept any dt (exact/implicit drag step, experiments)
  real max_relaxation_number = 6.0 / 11;  // [-] largest lambda dt (AB3 real axis, SPEC §6.1)
  real slip_speed = 0.1;                  // [m s^-1] interstitial slip |u - v| assumed for Re
  void validate() const {
    require_in_range("drag_dt_guard.max_relaxation_number", max_relaxation_number, 0.0, 2.0, true, false);
    require_non_negative("drag_dt_guard.slip_speed", slip_speed);
  }
};

// What the drag stiffness depends on: the cells' eps and gas density, and the particles.
struct DragStiffnessInputs {
  const ArrayX* voidage = nullptr;      // eps per cell [-]
  const ArrayX* gas_density = nullptr;  // rho_g per cell [kg m^-3]
  real viscosity = 1.8e-5;              // mu [Pa s]
  real diameter = 150e-6;               // smallest particle diameter [m]
  real particle_density = 1000.0;       // smallest particle density [kg m^-3]
};

struct DragStiffness {
  real rate = 0.0;         // lambda of the stiffest cell [s^-1]
  Index cell = -1;         // its index (-1: no cell)
  real voidage = 1.0;      // its eps [-]
  real gas_density = 0.0;  // its rho_g [kg m^-3]
  real beta = 0.0;         // its beta [kg m^-3 s^-1]
  real reynolds = 0.0;     // Re at the assumed slip [-]
};

// lambda of one cell [s^-1] (header comment); eps in (0, 1].
template <class DragLaw>
real drag_relaxation_rate(const DragLaw& law, real eps, real gas_density, real reynolds, const DragStiffnessInputs& in) {
  const real F = drag::normalized_drag(law, eps, reynolds);
  return 18.0 * in.viscosity * F / (in.diameter * in.diameter) * ((1.0 - eps) / gas_density + eps / in.particle_density);
}

template <class DragLaw>
DragStiffness stiffest_drag_cell(const DragLaw& law, const DragStiffnessInputs& in, real slip_speed) {
  if (!in.voidage || !in.gas_density) throw InvalidParameter("DragStiffnessInputs fields", 0.0, "voidage and gas_density set");
  if (in.voidage->size() != in.gas_density->size())
    throw InvalidParameter("DragStiffnessInputs.gas_density size", double(in.gas_density->size()),
                           "the voidage size " + std::to_string(in.voidage->size()));
  require_positive("viscosity", in.viscosity);
  require_positive("particle diameter", in.diameter);
  require_positive("particle density", in.particle_density);
  require_non_negative("slip_speed", slip_speed);
  DragStiffness out;
  for (Index c = 0; c < in.voidage->size(); ++c) {
    const real eps = (*in.voidage)(c), rho = (*in.gas_density)(c);
    require_in_range("voidage of cell " + std::to_string(c), eps, 0.0, 1.0, true, false);
    if (!(rho > 0.0) || !std::isfinite(rho))
      throw InvalidParameter("gas density of cell " + std::to_string(c), rho, "(0, inf): set the gas state first");
    const real re = drag::superficial_reynolds(rho, in.diameter, eps, slip_speed, in.viscosity);
    const real rate = drag_relaxation_rate(law, eps, rho, re, in);
    if (rate > out.rate) {
      out.rate = rate;
      out.cell = c;
      out.voidage = eps;
      out.gas_density = rho;
      out.reynolds = re;
      out.beta = 18.0 * in.viscosity * eps * (1.0 - eps) * drag::normalized_drag(law, eps, re) / (in.diameter * in.diameter);
    }
  }
  return out;
}

// Throws InvalidParameter("dt", ...) naming the limit, the cell and the guard's parameters.
template <class DragLaw>
void check_dt_against_drag(real dt, const DragLaw& law, const DragStiffnessInputs& in, const DragDtGuard& guard) {
  require_positive("dt", dt);
  if (!guard.enabled) return;
  guard.validate();
  const DragStiffness s = stiffest_drag_cell(law, in, guard.slip_speed);
  if (s.rate <= 0.0) return;
  const real limit = guard.max_relaxation_number / s.rate;
  if (dt <= limit) return;
  std::ostringstream allowed;
  allowed.precision(6);
  allowed << "(0, " << limit << "] s: explicit drag (" << DragLaw::name << ") in cell " << s.cell << " at eps " << s.voidage
          << ", rho_g " << s.gas_density << " kg/m3, beta " << s.beta << " kg/m3/s (Re " << s.reynolds
          << ") relaxes the slip at lambda = beta (1/(eps rho_g) + 1/((1-eps) rho_p)) = " << s.rate
          << " 1/s and needs lambda dt <= " << guard.max_relaxation_number
          << " (drag_dt_guard.max_relaxation_number, drag_dt_guard.slip_speed = " << guard.slip_speed
          << " m/s; drag_dt_guard.enabled = false opts out)";
  throw InvalidParameter("dt", dt, allowed.str());
}

// Smallest diameter [m] and smallest density [kg m^-3] of the particles in a store.
inline void smallest_particle(const particles::ParticleStore& p, real& diameter, real& density) {
  diameter = std::numeric_limits<real>::infinity();
  density = std::numeric_limits<real>::infinity();
  for (Index i = 0; i < p.size(); ++i) {
    diameter = std::min(diameter, 2.0 * p.radius(i));
    density = std::min(density, p.mass(i) / sphere_volume(p.radius(i)));
  }
}

// The check for a CoupledScene-like scene (params().dem.dt, params().viscosity, gas(),
// particles(), Scene::DragLaw), on its current eps and gas state. Call it once the gas state
// is set, e.g. at the first step.
template <class Scene>
void check_coupled_dt(const Scene& scene, const DragDtGuard& guard) {
  if (!guard.enabled || scene.particles().size() == 0) return;
  ArrayX density;
  scene.gas().fill_density(density);
  DragStiffnessInputs in;
  in.voidage = &scene.gas().voidage();
  in.gas_density = &density;
  in.viscosity = scene.params().viscosity;
  smallest_particle(scene.particles(), in.diameter, in.particle_density);
  check_dt_against_drag(scene.params().dem.dt, typename Scene::DragLaw{}, in, guard);
}

// ---- run time: state checks ---------------------------------------------------------------

struct CoupledRunGuard {
  bool enabled = true;
  int every_steps = 100;                  // check when step % every_steps == 0 (0: never)
  real voidage_floor = 0.0;               // [-] smallest allowed eps (0: the scene's voidage floor)
  real max_particle_speed = 50.0;         // [m s^-1]
  real max_gas_speed = 1000.0;            // [m s^-1] (~3x the sound speed of air)
  bool abort_below_floor = true;          // also stop when the raw eps of the last voidage build is below the floor
  std::function<void(const RunAborted&)> before_abort;  // e.g. write a last snapshot; must not throw
  void validate() const {
    require_non_negative("run_guard.every_steps", every_steps);
    require_in_range("run_guard.voidage_floor", voidage_floor, 0.0, 1.0, false, true);
    require_positive("run_guard.max_particle_speed", max_particle_speed);
    require_positive("run_guard.max_gas_speed", max_gas_speed);
  }
};

// The state the run-time check reads (a hand-built state in tests, a scene's in a run).
struct CoupledStateView {
  long long step = 0;
  const fluid::Grid* grid = nullptr;
  const ArrayX* voidage = nullptr;                  // eps per cell, as handed to the gas
  const ArrayX* conserved = nullptr;                // 4C: eps rho, then eps rho u_x, u_y, u_z blocks
  const particles::ParticleStore* particles = nullptr;
  const voidage::VoidageReport* report = nullptr;   // optional: the last voidage build (raw min eps)
  real voidage_floor = 0.25;                        // [-]
};

namespace detail {
[[noreturn]] inline void abort_run(const CoupledRunGuard& guard, const RunAborted& error) {
  if (guard.before_abort) {
    try {
      guard.before_abort(error);
    } catch (...) {  // the diagnostic must reach the caller whatever the hook does
    }
  }
  throw error;
}
inline std::string cell_label(const fluid::Grid& grid, Index c) {
  const auto t = grid.triple(c);
  return "gas cell " + std::to_string(c) + " (" + std::to_string(t[0]) + "," + std::to_string(t[1]) + "," +
         std::to_string(t[2]) + ")";
}
}  // namespace detail

// Checks the state now; throws RunAborted (after guard.before_abort) at the first failure.
inline void check_coupled_state(const CoupledStateView& s, const CoupledRunGuard& guard) {
  guard.validate();
  if (!s.grid || !s.voidage || !s.conserved || !s.particles)
    throw InvalidParameter("CoupledStateView fields", 0.0, "grid, voidage, conserved and particles set");
  const Index C = s.grid->cell_count();
  if (s.voidage->size() != C || s.conserved->size() != 4 * C)
    throw InvalidParameter("CoupledStateView sizes", double(s.conserved->size()), "voidage C and conserved 4C values");
  const ArrayX& q = *s.conserved;
  const real floor = s.voidage_floor;
  for (Index c = 0; c < C; ++c) {
    const real eps = (*s.voidage)(c);
    if (!(eps >= floor && eps <= 1.0))
      detail::abort_run(guard, RunAborted(s.step, detail::cell_label(*s.grid, c), "voidage", eps,
                                          "outside [" + std::to_string(floor) + ", 1]"));
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(q(k * C + c)))
        detail::abort_run(guard, RunAborted(s.step, detail::cell_label(*s.grid, c),
                                            k == 0 ? std::string("gas eps*rho") : std::string("gas momentum ") + "xyz"[k - 1],
                                            q(k * C + c), "not finite"));
    const real rho = q(c) / eps;
    if (!(rho > 0.0))
      detail::abort_run(guard, RunAborted(s.step, detail::cell_label(*s.grid, c), "gas density [kg/m3]", rho, "must be positive"));
    const real speed = Vec3(q(C + c), q(2 * C + c), q(3 * C + c)).norm() / q(c);
    if (!(speed <= guard.max_gas_speed))
      detail::abort_run(guard, RunAborted(s.step, detail::cell_label(*s.grid, c), "gas speed [m/s]", speed,
                                          "above max_gas_speed " + std::to_string(guard.max_gas_speed)));
  }
  if (guard.abort_below_floor && s.report && s.report->min_cell >= 0 && s.report->min_voidage < floor)
    detail::abort_run(guard, RunAborted(s.step, detail::cell_label(*s.grid, s.report->min_cell), "unfloored voidage",
                                        s.report->min_voidage, "below the floor " + std::to_string(floor) +
                                                                   " (overlapping particles)"));
  const particles::ParticleStore& p = *s.particles;
  for (Index i = 0; i < p.size(); ++i) {
    const std::string who = "particle id " + std::to_string(p.id[static_cast<std::size_t>(i)]);
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(p.velocity(a, i)))
        detail::abort_run(guard, RunAborted(s.step, who, std::string("velocity.") + "xyz"[a], p.velocity(a, i), "not finite"));
      if (!std::isfinite(p.position(a, i)))
        detail::abort_run(guard, RunAborted(s.step, who, std::string("position.") + "xyz"[a], p.position(a, i), "not finite"));
    }
    const real speed = p.velocity.col(i).norm();
    if (speed > guard.max_particle_speed)
      detail::abort_run(guard, RunAborted(s.step, who, "speed [m/s]", speed,
                                          "above max_particle_speed " + std::to_string(guard.max_particle_speed)));
  }
}

// The view of a CoupledScene-like scene (gas(), particles(), step_count(), voidage_report(),
// params().voidage.floor).
template <class Scene>
CoupledStateView coupled_state_view(const Scene& scene, const CoupledRunGuard& guard) {
  CoupledStateView v;
  v.step = scene.step_count();
  v.grid = &scene.gas().grid();
  v.voidage = &scene.gas().voidage();
  v.conserved = &scene.gas().conserved();
  v.particles = &scene.particles();
  v.report = &scene.voidage_report();
  v.voidage_floor = guard.voidage_floor > 0.0 ? guard.voidage_floor : scene.params().voidage.floor;
  return v;
}

// One line at the end of CoupledScene::step(): checks every guard.every_steps steps.
template <class Scene>
void guard_coupled_step(const Scene& scene, const CoupledRunGuard& guard) {
  if (!guard.enabled || guard.every_steps <= 0 || scene.step_count() % guard.every_steps != 0) return;
  check_coupled_state(coupled_state_view(scene, guard), guard);
}

}  // namespace fluidbed::scene
