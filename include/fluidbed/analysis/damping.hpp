// Damping of the bed's standing wave: the drag-only damping time of Roy et al. (eq. 3) and
// the effective particle viscosity from a measured damping time (eq. 23 as printed, the
// corrected form and the drag-subtracted form of SPEC §10.3), plus a checker for the rows of
// the paper's Table 6. Equation numbers: Khawaja et al., "Study of sound waves in fluidized
// bed using CFD-DEM simulations". Units SI; c = pi/(2h) is the quarter-wave wavenumber.
// Tested in tests/unit/analysis/damping_test.cpp (Table 5 and all Table 6 rows).
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <cmath>
#include <string>

namespace fluidbed::analysis {

// Quarter-wave wavenumber c = pi / (2 h) [m^-1] of eqs. (16)-(17).
inline real quarter_wavenumber(real bed_height) {
  require_positive("bed height", bed_height);
  return pi / (2.0 * bed_height);
}

// Eq. (3), Roy et al. (1990), re-derived in SPEC §2 from the linear two-phase equations
// with drag beta = eps^2 (1-eps) rho_s g / U_mf and gas inertia neglected:
//   tau = 2 g / (omega^2 U_mf)   [s]   (amplitude ~ exp(-t/tau))
inline real drag_damping_time(real omega, real minimum_fluidization_velocity, real gravity = standard_gravity) {
  require_positive("angular frequency", omega);
  require_positive("minimum fluidization velocity", minimum_fluidization_velocity);
  require_positive("gravity", gravity);
  return 2.0 * gravity / (omega * omega * minimum_fluidization_velocity);
}

// Eq. (23) exactly as printed: tau = rho_p / (mu_p c^2), so mu_p = rho_p / (tau c^2) [Pa s].
// Use it to reproduce Table 6 only: SPEC §0 item 9 shows the viscous decay of an
// oscillating standing wave is mu_p c^2 / (2 rho_p), i.e. a factor 2 is missing.
inline real particle_viscosity_printed(real particle_density, real damping_time, real bed_height) {
  require_positive("particle density", particle_density);
  require_positive("damping time", damping_time);
  const real c = quarter_wavenumber(bed_height);
  return particle_density / (damping_time * c * c);
}

// Corrected eq. (23) (SPEC §10.3): 1/tau = mu_p c^2 / (2 rho_p), all damping viscous:
//   mu_p = 2 rho_p / (tau c^2)   [Pa s]
inline real particle_viscosity_corrected(real particle_density, real damping_time, real bed_height) {
  return 2.0 * particle_viscosity_printed(particle_density, damping_time, bed_height);
}

// Drag-subtracted form (SPEC §10.3): 1/tau = omega^2 U_mf/(2 g) + mu_p c^2/(2 rho_p), so
//   mu_p = 2 rho_p (1/tau - omega^2 U_mf / (2 g)) / c^2   [Pa s].
// Negative when the measured damping is weaker than drag alone predicts; returned as is
// (a consistency check, not a property).
inline real particle_viscosity_drag_subtracted(real particle_density, real damping_time, real bed_height, real omega,
                                               real minimum_fluidization_velocity, real gravity = standard_gravity) {
  require_positive("particle density", particle_density);
  require_positive("damping time", damping_time);
  const real c = quarter_wavenumber(bed_height);
  const real drag_rate = 1.0 / drag_damping_time(omega, minimum_fluidization_velocity, gravity);
  return 2.0 * particle_density * (1.0 / damping_time - drag_rate) / (c * c);
}

// Inverses of the printed eq. (23), used to say what a disagreeing row would need.
inline real damping_time_for_printed_viscosity(real particle_density, real viscosity, real bed_height) {
  require_positive("particle density", particle_density);
  require_positive("particle viscosity", viscosity);
  const real c = quarter_wavenumber(bed_height);
  return particle_density / (viscosity * c * c);
}
inline real height_for_printed_viscosity(real particle_density, real viscosity, real damping_time) {
  require_positive("particle density", particle_density);
  require_positive("particle viscosity", viscosity);
  require_positive("damping time", damping_time);
  return 0.5 * pi * std::sqrt(viscosity * damping_time / particle_density);
}

// One row of Table 6 and what its inputs give.
struct ViscosityRow {
  std::string label;                       // material or case
  real bed_height = 0.0;                   // h [m]
  real period = 0.0;                       // T [s]
  real damping_time = 0.0;                 // tau [s]
  real particle_density = 0.0;             // rho_p [kg m^-3]
  real minimum_fluidization_velocity = 0;  // U_mf [m s^-1]
  real reported_viscosity = 0.0;           // mu_p as printed in the table [Pa s]
};

struct ViscosityCheck {
  real omega = 0.0;                  // 2 pi / T [rad s^-1]
  real printed = 0.0;                // eq. (23) as printed [Pa s]
  real corrected = 0.0;              // 2 rho_p/(tau c^2) [Pa s]
  real drag_subtracted = 0.0;        // [Pa s]
  real eq3_damping_time = 0.0;       // 2 g/(omega^2 U_mf) [s]
  real difference = 0.0;             // printed - reported [Pa s]
  real damping_time_needed = 0.0;    // tau that would give the reported value [s]
  real height_needed = 0.0;          // h that would give the reported value [m]
  bool agrees = false;               // |difference| <= tolerance
};

// `tolerance` [Pa s]: the table prints one decimal, so a row whose inputs are right
// reproduces within 0.05; SPEC §10.3 uses +-0.1.
inline ViscosityCheck check_viscosity_row(const ViscosityRow& row, real tolerance = 0.1,
                                          real gravity = standard_gravity) {
  require_positive(row.label + ": period", row.period);
  require_positive(row.label + ": reported viscosity", row.reported_viscosity);
  require_non_negative("tolerance", tolerance);
  ViscosityCheck c;
  c.omega = 2.0 * pi / row.period;
  c.printed = particle_viscosity_printed(row.particle_density, row.damping_time, row.bed_height);
  c.corrected = particle_viscosity_corrected(row.particle_density, row.damping_time, row.bed_height);
  c.drag_subtracted = particle_viscosity_drag_subtracted(row.particle_density, row.damping_time, row.bed_height,
                                                         c.omega, row.minimum_fluidization_velocity, gravity);
  c.eq3_damping_time = drag_damping_time(c.omega, row.minimum_fluidization_velocity, gravity);
  c.difference = c.printed - row.reported_viscosity;
  c.damping_time_needed = damping_time_for_printed_viscosity(row.particle_density, row.reported_viscosity,
                                                             row.bed_height);
  c.height_needed = height_for_printed_viscosity(row.particle_density, row.reported_viscosity, row.damping_time);
  c.agrees = std::abs(c.difference) <= tolerance;
  return c;
}

}  // namespace fluidbed::analysis
