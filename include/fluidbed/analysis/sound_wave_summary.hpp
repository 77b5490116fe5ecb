// The physical estimates of a sound-wave run from its standing-wave fit (the joint fit of
// standing_wave_fit.hpp) and the bed's properties: speed of sound three ways (2 omega h/pi,
// eq. 22 and eq. 2 at the bed's voidage), damping (fitted tau against eq. 3) and particle
// viscosity (eq. 23 printed, corrected, drag-subtracted; SPEC §10.3), with one-sigma
// uncertainties propagated from the joint covariance (correlations included). to_json() gives
// the summary.json block named in issue 5. Tested in tests/unit/analysis/sound_wave_summary_test.cpp.
#pragma once

#include <fluidbed/analysis/damping.hpp>
#include <fluidbed/analysis/sound_speed.hpp>
#include <fluidbed/analysis/standing_wave_fit.hpp>
#include <fluidbed/io/json.hpp>

#include <cmath>

namespace fluidbed::analysis {

struct BedProperties {
  real voidage = 0.4;                        // eps of the fluidized bed [-]
  real minimum_fluidization_velocity = 0.0085;  // U_mf for eq. 3 [m s^-1]
  real gravity = standard_gravity;           // [m s^-2]
  MixtureSoundSpeed::Params gas;             // rho_g, T, rho_s (= particle density), R for eq. 2
  void validate() const {
    require_in_range("voidage", voidage, 0.0, 1.0, true, true);
    require_positive("minimum fluidization velocity", minimum_fluidization_velocity);
    require_positive("gravity", gravity);
    gas.validate();
  }
};

struct SoundWaveEstimates {
  Estimate bed_height, omega, damping_time, pressure_amplitude, velocity_amplitude;  // from the joint fit
  Estimate speed_from_omega;     // 2 omega h / pi [m s^-1]
  Estimate speed_from_eq22;      // P0 / ((1-eps) rho_p Up0) [m s^-1] (paper's form, gas mass neglected)
  real speed_theory_eq2 = 0.0;   // eq. (2) at the bed's voidage [m s^-1]
  real damping_time_eq3 = 0.0;   // 2 g/(omega^2 U_mf) [s]
  Estimate viscosity_printed;    // rho_p/(tau c^2) [Pa s]
  Estimate viscosity_corrected;  // 2 rho_p/(tau c^2) [Pa s]
  real viscosity_drag_subtracted = 0.0;  // 2 rho_p (1/tau - omega^2 U_mf/(2g))/c^2 [Pa s]
  real impedance_ratio = 0.0;    // P0/Up0 against rho_m u_s(eq. 2): the 15 % target
};

inline SoundWaveEstimates estimate_sound_wave(const StandingWaveFit& fit, const BedProperties& bed) {
  bed.validate();
  const FieldFit &p = fit.joint_pressure, &u = fit.joint_velocity;
  const Eigen::MatrixXd& C = fit.joint_covariance;  // (P0, phi_p, Up0, phi_u, gamma, omega, h)
  const real rho_p = bed.gas.solid_density;
  SoundWaveEstimates e;
  e.bed_height = p.height, e.omega = p.omega, e.damping_time = p.damping_time;
  e.pressure_amplitude = p.amplitude, e.velocity_amplitude = u.amplitude;
  const real w = p.omega.value, h = p.height.value, P0 = p.amplitude.value, U = u.amplitude.value;
  auto sigma = [&](const Eigen::VectorXd& grad) { return std::sqrt(std::max(0.0, grad.dot(C * grad))); };
  Eigen::VectorXd g = Eigen::VectorXd::Zero(7);
  g(5) = 2.0 * h / pi, g(6) = 2.0 * w / pi;
  e.speed_from_omega = {speed_from_frequency(w, h), sigma(g)};
  const real us22 = speed_from_impedance(P0, U, bed.voidage, rho_p);
  g.setZero();
  g(0) = us22 / P0, g(2) = -us22 / U;
  e.speed_from_eq22 = {us22, sigma(g)};
  const MixtureSoundSpeed eq2(bed.gas);
  e.speed_theory_eq2 = eq2(bed.voidage);
  e.damping_time_eq3 = drag_damping_time(w, bed.minimum_fluidization_velocity, bed.gravity);
  // mu = k rho_p gamma (2h/pi)^2 with k = 1 (printed) or 2 (corrected); gamma = 1/tau.
  const real gamma = p.decay_rate.value, mu = particle_viscosity_printed(rho_p, 1.0 / gamma, h);
  g.setZero();
  g(4) = mu / gamma, g(6) = 2.0 * mu / h;
  e.viscosity_printed = {mu, sigma(g)};
  e.viscosity_corrected = {2.0 * mu, 2.0 * sigma(g)};
  e.viscosity_drag_subtracted = particle_viscosity_drag_subtracted(rho_p, 1.0 / gamma, h, w,
                                                                   bed.minimum_fluidization_velocity, bed.gravity);
  e.impedance_ratio = (P0 / U) / (mixture_density(bed.voidage, rho_p, bed.gas.gas_density) * e.speed_theory_eq2);
  return e;
}

// Keys as in issue 5's summary.json; each value with a sigma has a sibling "<key>_sigma".
inline io::Json to_json(const SoundWaveEstimates& e) {
  return io::Json::object(
      {{"bed_height_m", e.bed_height.value},
       {"bed_height_sigma_m", e.bed_height.sigma},
       {"P0_Pa", e.pressure_amplitude.value},
       {"P0_sigma_Pa", e.pressure_amplitude.sigma},
       {"Up0_m_s", e.velocity_amplitude.value},
       {"Up0_sigma_m_s", e.velocity_amplitude.sigma},
       {"tau_s", e.damping_time.value},
       {"tau_sigma_s", e.damping_time.sigma},
       {"omega_rad_s", e.omega.value},
       {"omega_sigma_rad_s", e.omega.sigma},
       {"speed_of_sound_m_s", io::Json::object({{"from_omega", e.speed_from_omega.value},
                                                {"from_omega_sigma", e.speed_from_omega.sigma},
                                                {"from_eq22", e.speed_from_eq22.value},
                                                {"from_eq22_sigma", e.speed_from_eq22.sigma},
                                                {"theory_eq2", e.speed_theory_eq2}})},
       {"damping_time_eq3_s", e.damping_time_eq3},
       {"particle_viscosity_Pa_s", io::Json::object({{"eq23_printed", e.viscosity_printed.value},
                                                     {"eq23_printed_sigma", e.viscosity_printed.sigma},
                                                     {"corrected", e.viscosity_corrected.value},
                                                     {"corrected_sigma", e.viscosity_corrected.sigma},
                                                     {"drag_subtracted", e.viscosity_drag_subtracted}})},
       {"impedance_over_rho_m_us_eq2", e.impedance_ratio}});
}

}  // namespace fluidbed::analysis
