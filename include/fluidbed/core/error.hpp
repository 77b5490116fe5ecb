// Errors: bad input names the parameter, its value and the allowed range; a run that goes
// wrong stops with the step, the entity and the quantity.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

// For the functions that only build an error's message and throw: kept out of line and cold so
// that the checks calling them stay small enough to inline into hot loops.
#ifndef FLUIDBED_COLD_THROW
#if defined(__GNUC__) || defined(__clang__)
#define FLUIDBED_COLD_THROW [[noreturn]] __attribute__((noinline, cold))
#else
#define FLUIDBED_COLD_THROW [[noreturn]]
#endif
#endif

namespace fluidbed {

// A parameter outside its allowed range. Thrown at set-up, never clamped.
class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(const std::string& parameter, double value, const std::string& allowed)
      : std::invalid_argument(compose(parameter, value, allowed)), parameter_(parameter), value_(value) {}
  const std::string& parameter() const { return parameter_; }
  double value() const { return value_; }

 private:
  static std::string compose(const std::string& parameter, double value, const std::string& allowed) {
    std::ostringstream out;
    out.precision(10);
    out << "invalid parameter '" << parameter << "' = " << value << ": allowed range is " << allowed;
    return out.str();
  }
  std::string parameter_;
  double value_;
};

// A run that became unphysical or unstable (NaN, particle out of the domain, negative density...).
class RunAborted : public std::runtime_error {
 public:
  RunAborted(long long step, const std::string& entity, const std::string& quantity, double value,
             const std::string& detail = "")
      : std::runtime_error(compose(step, entity, quantity, value, detail)), step_(step), entity_(entity),
        quantity_(quantity) {}
  long long step() const { return step_; }
  const std::string& entity() const { return entity_; }
  const std::string& quantity() const { return quantity_; }

 private:
  static std::string compose(long long step, const std::string& entity, const std::string& quantity, double value,
                             const std::string& detail) {
    std::ostringstream out;
    out.precision(10);
    out << "run aborted at step " << step << ": " << entity << ", " << quantity << " = " << value;
    if (!detail.empty()) out << " (" << detail << ")";
    return out.str();
  }
  long long step_;
  std::string entity_;
  std::string quantity_;
};

// Range checks used by every Params::validate(). NaN fails all of them.
inline void require_positive(const std::string& name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) throw InvalidParameter(name, value, "(0, inf)");
}
inline void require_non_negative(const std::string& name, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) throw InvalidParameter(name, value, "[0, inf)");
}
inline void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value)) throw InvalidParameter(name, value, "a finite number");
}
// lo < value <= hi when lo_open, lo <= value <= hi otherwise; hi likewise.
inline void require_in_range(const std::string& name, double value, double lo, double hi, bool lo_open = false,
                             bool hi_open = false) {
  const bool lo_ok = lo_open ? value > lo : value >= lo;
  const bool hi_ok = hi_open ? value < hi : value <= hi;
  if (!(lo_ok && hi_ok)) {
    std::ostringstream range;
    range.precision(10);
    range << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    throw InvalidParameter(name, value, range.str());
  }
}

}  // namespace fluidbed
