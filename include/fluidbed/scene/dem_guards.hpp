// Set-up guard of the DEM time step against the contact time scales (SPEC §5.5, §14):
//   dt <= max_rayleigh_fraction * T_R of the smallest particle (Hertz laws only: T_R is the
//         elastic-wave time that Hertz contacts resolve), and
//   t_c(impact_speed) / dt >= min_steps_per_contact for the shortest particle–particle and
//         particle–wall contact (every law; Hertz t_c shrinks as v^(-1/5)).
// The paper's dt = 3.25e-7 s is 0.27 T_R and 12 steps per wall contact at 0.5 m/s, which
// the defaults accept. The assumed impact speed is impact_speed x impact_speed_scale: a stage
// that scales gravity by G (a settle stage, bed_builder.hpp) scales free-fall speeds by sqrt(G),
// for_gravity_factor(G) says so (at G = 30 the paper's dt gives 8.6 steps per wall contact of
// 2.74 m/s and is refused at the default 10 steps; docs/stability.md). Refusals name the limit and the parameter that sets it; `enabled =
// false` is the explicit opt-out for experiments. Tested in tests/unit/scene/dem_engine_test.cpp.
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/time_step.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>
#include <fluidbed/particles/particle_store.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace fluidbed::scene {

struct DtGuard {
  bool enabled = true;                 // false: accept any dt (experiments only)
  real max_rayleigh_fraction = 0.3;    // [-] of the Rayleigh time of the smallest particle
  real impact_speed = 0.5;             // [m s^-1] fastest normal impact the run must resolve
  real min_steps_per_contact = 10.0;   // [-]
  real impact_speed_scale = 1.0;       // [-] multiplies impact_speed (e.g. sqrt of a gravity factor)

  void validate() const {
    require_in_range("dt_guard.max_rayleigh_fraction", max_rayleigh_fraction, 0.0, 1.0, true, false);
    require_positive("dt_guard.impact_speed", impact_speed);
    require_positive("dt_guard.min_steps_per_contact", min_steps_per_contact);
    require_positive("dt_guard.impact_speed_scale", impact_speed_scale);
  }
  // The speed the contact-time check uses [m s^-1].
  real effective_impact_speed() const { return impact_speed * impact_speed_scale; }
  // This guard for a stage whose gravity is `gravity_factor` x the production one: free-fall
  // impact speeds grow as sqrt(gravity_factor).
  DtGuard for_gravity_factor(real gravity_factor) const {
    require_positive("gravity_factor", gravity_factor);
    DtGuard scaled = *this;
    scaled.impact_speed_scale *= std::sqrt(gravity_factor);
    return scaled;
  }
};

// Throws InvalidParameter("dt", ...) when dt violates the guard.
template <class Model>
void check_dt_against_contacts(real dt, const particles::ParticleStore& store, const particles::MaterialTable& materials,
                               const DtGuard& guard, const Model& model) {
  if (!guard.enabled || store.size() == 0) return;
  guard.validate();
  // Smallest particle of each material sets the shortest contact of that material.
  std::vector<Index> smallest(static_cast<std::size_t>(materials.size()), -1);
  for (Index i = 0; i < store.size(); ++i) {
    Index& s = smallest[static_cast<std::size_t>(store.material[static_cast<std::size_t>(i)])];
    if (s < 0 || store.radius(i) < store.radius(s)) s = i;
  }
  for (int m = 0; m < materials.size(); ++m) {
    const Index i = smallest[static_cast<std::size_t>(m)];
    if (i < 0) continue;
    const real radius = store.radius(i), mass = store.mass(i);
    if constexpr (Model::NormalRole::law == contact::NormalLaw::Hertz) {
      const real limit = guard.max_rayleigh_fraction * contact::rayleigh_time(materials[m], radius);
      if (dt > limit) {
        std::ostringstream allowed;
        allowed << "(0, " << limit << "] s = " << guard.max_rayleigh_fraction << " x the Rayleigh time of a particle of radius "
                << radius << " m of material " << m << " (dt_guard.max_rayleigh_fraction)";
        throw InvalidParameter("dt", dt, allowed.str());
      }
    }
    const real speed = guard.effective_impact_speed();
    const real pair_time = model.contact_time(model.coefficients(materials.pair(m, m)), 0.5 * radius, 0.5 * mass,
                                              speed);
    const real wall_time = model.contact_time(model.coefficients(materials.wall(m)), radius, mass, speed);
    const real shortest = pair_time < wall_time ? pair_time : wall_time;
    const real limit = shortest / guard.min_steps_per_contact;
    if (dt > limit) {
      std::ostringstream allowed;
      allowed << "(0, " << limit << "] s: a " << speed << " m/s impact of the smallest particle (radius " << radius
              << " m, material " << m << ") lasts " << shortest << " s and needs " << guard.min_steps_per_contact
              << " steps (dt_guard.impact_speed x dt_guard.impact_speed_scale = " << guard.impact_speed << " x "
              << guard.impact_speed_scale << ", dt_guard.min_steps_per_contact)";
      throw InvalidParameter("dt", dt, allowed.str());
    }
  }
}

}  // namespace fluidbed::scene
