// Exact links between the coefficient of normal restitution e and the dashpot coefficients
// of the linear and Hertzian spring-dashpots (SPEC §5.2, §5.3).
//
//   Linear spring-dashpot  m* x'' + c x' + k x = 0,  zeta = c / (2 sqrt(m* k)):
//     e = exp(-pi zeta / sqrt(1 - zeta^2))   <=>   zeta = -ln e / sqrt(pi^2 + ln^2 e)
//   Hertz dashpot of Tsuji et al. (1992), F = k delta^1.5 + alpha sqrt(m* k) delta^(1/4) d(delta)/dt:
//     the substitution delta = (5/4)^(2/5) x^(4/5) maps it exactly onto the linear case with
//     zeta = alpha / sqrt(5) (Antypov & Elliott 2011, EPL 94:50004; SPEC §5.2), hence
//     alpha = -sqrt(5) ln e / sqrt(pi^2 + ln^2 e)   (any impact speed).
// Both are exact only when the small tensile force near separation is kept (no F_n >= 0 clamp).
// Tested in tests/unit/contact/restitution_test.cpp (SPEC §5.2 / §5.3 tables) and
// tests/physics/restitution_test.cpp (integrated impacts).
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <cmath>
#include <string>

namespace fluidbed::contact {

// e in (0, 1]; e = 1 is the elastic limit (zero damping).
inline void require_restitution(const std::string& name, real restitution) {
  require_in_range(name, restitution, 0.0, 1.0, true, false);
}

// Damping ratio zeta of the linear spring-dashpot that rebounds with restitution e (SPEC §5.3).
inline real damping_ratio_from_restitution(real restitution) {
  require_restitution("restitution", restitution);
  const real log_e = std::log(restitution);
  return -log_e / std::sqrt(pi * pi + log_e * log_e);
}

// Inverse of damping_ratio_from_restitution, zeta in [0, 1) (underdamped).
inline real restitution_from_damping_ratio(real damping_ratio) {
  require_in_range("damping ratio", damping_ratio, 0.0, 1.0, false, true);
  return std::exp(-pi * damping_ratio / std::sqrt(1.0 - damping_ratio * damping_ratio));
}

// alpha(e) of the Tsuji Hertz dashpot, exact (SPEC §5.2): alpha = sqrt(5) zeta(e).
inline real tsuji_alpha(real restitution) { return std::sqrt(5.0) * damping_ratio_from_restitution(restitution); }

// LIGGGHTS/EDEM write the same dashpot as gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*),
// S_n = 2 E* sqrt(R* delta), beta = -ln e / sqrt(pi^2 + ln^2 e) = zeta(e) (SPEC §5.2).
inline real liggghts_beta(real restitution) { return damping_ratio_from_restitution(restitution); }

}  // namespace fluidbed::contact
