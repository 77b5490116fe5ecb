// Mathematical and physical constants (SI).
#pragma once

#include <fluidbed/core/types.hpp>

namespace fluidbed {

inline constexpr real pi = 3.14159265358979323846264338327950288;
// Specific gas constant of dry air [J kg^-1 K^-1], the value used by the paper (SPEC §1).
inline constexpr real gas_constant_air = 287.0;
inline constexpr real standard_gravity = 9.81;  // [m s^-2], as in SPEC §11

inline real sphere_volume(real radius) { return (4.0 / 3.0) * pi * radius * radius * radius; }

}  // namespace fluidbed
