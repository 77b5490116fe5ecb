// Test helper: a value quoted in SPEC.md to a given last digit matches when it lies within half
// a unit of that digit (the quote's own rounding), with a 1e-9 relative slack for round-off.
#pragma once

#include <cmath>

namespace fluidbed::test {

inline bool matches_quoted(double value, double quoted, double last_digit_unit) {
  return std::abs(value - quoted) <= 0.5 * last_digit_unit * (1.0 + 1e-9) + 1e-12 * std::abs(quoted);
}

}  // namespace fluidbed::test
