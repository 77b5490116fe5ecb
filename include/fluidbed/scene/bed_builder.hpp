// Building a settled bed fast while keeping the production physics (SPEC §14): particles on a
// jittered simple-cubic lattice (mechanically unstable, so it collapses into a disordered
// packing) are settled in two stages with a documented, temporary speed-up: (1) gravity
// scaled by `gravity_factor` (the collapse is sqrt(gravity_factor) faster) with the
// restitution lowered to `restitution`; (2) normal gravity, same low restitution, until at
// rest. Both stages add a background drag -m v / damping_time on every particle, standing in
// for the gas the paper settles in (SPEC §14: drag damps a dense bed within a few ms), so the
// collapsing packing does not ring as a granular gas. Stiffness and dt stay those of production: softening the contacts and stiffening them
// afterwards releases the stored elastic energy and blows the bed apart (measured: rms speed
// 0.37 m/s after a x100 stiffening). The production engine then starts from rest with
// contacts at their elastic equilibrium, which does not depend on the restitution.
// Tested in tests/physics/dem_settling_test.cpp.
#pragma once

#include <fluidbed/io/progress.hpp>
#include <fluidbed/particles/packing.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/settle.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace fluidbed::scene {

struct BedBuildParams {
  search::Domain domain;                  // particle box (gravity along -y)
  real fill_height = 0.0;                 // [m] lattice region height above domain.lower.y (0: whole box)
  Index count = 0;
  real mean_diameter = 150e-6;            // [m]
  real diameter_half_width = 6.25e-6;     // [m] uniform diameters in [mean - hw, mean + hw]
  real lattice_spacing_factor = 1.0;      // lattice spacing / max diameter (>= 1); 1: solid fraction 0.46
  std::uint64_t seed = 1;
  particles::Material material = particles::paper_material();
  real dt = 3.25e-7;                      // production time step [s]
  Vec3 gravity = Vec3(0.0, -standard_gravity, 0.0);
  // Temporary settle-stage speed-ups (reported by the drivers; 1 / material value = none).
  real gravity_factor = 30.0;
  real restitution = 0.3;
  real damping_time = 3e-3;                    // [s] background drag time scale (0: none)
  real unload_time = 2e-3;                     // [s] gravity ramped from gravity_factor x g to g over this
  SettleParams fast{0.1, 0.004, 2e-2, 500};    // the accelerated collapse (a case-1-tall lattice needs ~60 ms)
  SettleParams relax{0.01, 0.001, 2e-3, 500};  // normal gravity, low restitution
  int threads = 1;                             // OpenMP chunks of the DEM force loops (0: all)

  void validate() const {
    domain.validate();
    require_in_range("fill_height", fill_height, 0.0, domain.upper[1] - domain.lower[1]);
    for (int a = 0; a < 3; ++a) require_finite(std::string("gravity.") + "xyz"[a], gravity[a]);
    require_positive("particle count", static_cast<double>(count));
    require_positive("mean_diameter", mean_diameter);
    require_in_range("diameter_half_width", diameter_half_width, 0.0, mean_diameter, false, true);
    require_in_range("lattice_spacing_factor", lattice_spacing_factor, 1.0, 3.0);
    material.validate("material");
    require_positive("dt", dt);
    require_in_range("gravity_factor", gravity_factor, 1.0, 1000.0);
    require_in_range("settle restitution", restitution, 0.0, 1.0, true, false);
    require_non_negative("settle damping_time", damping_time);
    require_non_negative("settle unload_time", unload_time);
    require_in_range("threads", threads, 0, 4096);
    fast.validate();
    relax.validate();
  }
};

struct BedBuildReport {
  SettleResult fast, relax;
  long long unload_steps = 0;
  long long steps = 0;
};

// A DEM engine whose step adds the background drag -m v / damping_time and an extra body force
// m g_extra(t) (the settle stages' temporary extra gravity). Settle stages only.
template <class Engine>
struct DampedSettleStep {
  Engine& engine;
  real damping_time;
  Vec3 extra_gravity = Vec3::Zero();   // [m s^-2] at ramp start
  real ramp_start = 0.0, ramp_duration = 0.0;  // [s]; duration 0: extra_gravity held constant
  void step() {
    engine.begin_step();
    engine.compute_contact_forces();
    real scale = 1.0;
    if (ramp_duration > 0.0) scale = std::max(real(0), 1.0 - (engine.time() - ramp_start) / ramp_duration);
    const Vec3 g = scale * extra_gravity;
    auto& p = engine.particles();
    const real rate = damping_time > 0.0 ? 1.0 / damping_time : 0.0;
    for (Index i = 0; i < p.size(); ++i) p.force.col(i) += p.mass(i) * (g - rate * p.velocity.col(i));
    engine.finish_step();
  }
  real time() const { return engine.time(); }
  const particles::ParticleStore& particles() const { return engine.particles(); }
};

template <class Recipe>
particles::ParticleStore build_settled_bed(const BedBuildParams& p, io::Progress& progress, BedBuildReport* report = nullptr) {
  p.validate();
  particles::PackingParams pack;
  pack.lower = p.domain.lower;
  pack.upper = p.domain.upper;
  if (p.fill_height > 0.0) pack.upper[1] = p.domain.lower[1] + p.fill_height;
  pack.count = p.count;
  pack.mean_diameter = p.mean_diameter;
  pack.diameter_half_width = p.diameter_half_width;
  pack.lattice = particles::Lattice::simple_cubic;
  pack.lattice_spacing = p.lattice_spacing_factor * (p.mean_diameter + p.diameter_half_width);
  pack.seed = p.seed;
  const particles::Packing packing = particles::lattice_packing(pack);

  particles::ParticleStore store;
  store.resize(p.count);
  for (Index i = 0; i < p.count; ++i) store.set_sphere(i, packing.position.col(i), packing.radius(i), p.material.density);

  BedBuildReport local;
  BedBuildReport& out = report ? *report : local;
  using Engine = DemEngine<Recipe>;
  particles::Material lossy = p.material;
  lossy.restitution = p.restitution;
  particles::MaterialTable table;
  table.add(lossy);
  typename Engine::Params params;
  params.dt = p.dt;
  params.gravity = p.gravity;
  params.threads = p.threads;
  // One engine throughout (contact history and integrator history carry over); the extra
  // (gravity_factor - 1) g is a body force, held while collapsing, then ramped to zero over
  // unload_time: dropping it at once releases the elastic energy of the x30 overlaps and the
  // bed rings for many milliseconds.
  Engine engine(store, table, p.domain, params);
  DampedSettleStep<Engine> damped{engine, p.damping_time, (p.gravity_factor - 1.0) * p.gravity};
  std::ostringstream stage;
  stage << "settle (x" << p.gravity_factor << " g)";
  out.fast = settle(damped, p.fast, progress, stage.str());
  out.steps += out.fast.steps;
  damped.ramp_start = engine.time();
  damped.ramp_duration = p.unload_time;
  if (p.unload_time > 0.0)
    while (engine.time() - damped.ramp_start < p.unload_time) {
      damped.step();
      ++out.unload_steps;
    }
  out.steps += out.unload_steps;
  damped.extra_gravity.setZero();
  out.relax = settle(damped, p.relax, progress, "settle (1 g)");
  out.steps += out.relax.steps;
  store = engine.particles();
  store.velocity.setZero();
  store.angular_velocity.setZero();
  return store;
}

}  // namespace fluidbed::scene
