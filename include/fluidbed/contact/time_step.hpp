// Time scales of a contact for time-step guards (SPEC §5.1, §5.3, §5.5):
//   Rayleigh time  T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766)   (G = E / (2 (1 + nu)))
//   Hertz contact time t_c = 2.94328 delta_max / v (normal_hertz.hpp), LSD t_c = pi / (omega0 sqrt(1 - zeta^2))
// The paper's dt = 3.25e-7 s is 0.27 T_R and 14-30 steps per contact (SPEC §5.5); SPEC §6.4
// asks for >= 50 steps per contact to keep the AB3 restitution bias below 0.002.
// Tested in tests/unit/contact/time_step_test.cpp.
#pragma once

#include <fluidbed/contact/normal_hertz.hpp>
#include <fluidbed/contact/normal_hooke.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>

#include <cmath>

namespace fluidbed::contact {

// Rayleigh-wave transit time across a sphere of `radius` [m] of material m [s].
inline real rayleigh_time(const particles::Material& m, real radius) {
  m.validate();
  require_positive("radius", radius);
  return pi * radius * std::sqrt(m.density / m.shear_modulus()) / (0.1631 * m.poisson_ratio + 0.8766);
}

// Number of time steps dt that one contact of duration `contact_time` spans.
inline real steps_per_contact(real contact_time, real dt) {
  require_positive("contact time", contact_time);
  require_positive("dt", dt);
  return contact_time / dt;
}

// Largest dt that resolves a contact of duration `contact_time` with `min_steps` steps.
inline real time_step_for(real contact_time, real min_steps) {
  require_positive("contact time", contact_time);
  require_positive("steps per contact", min_steps);
  return contact_time / min_steps;
}

}  // namespace fluidbed::contact
