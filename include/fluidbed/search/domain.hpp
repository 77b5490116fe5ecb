// The particle domain: an axis-aligned box, each axis bounded by walls or periodic, with the
// minimum-image convention on periodic axes. Tested in tests/unit/search/domain_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <array>
#include <cmath>
#include <string>

namespace fluidbed::search {

struct Domain {
  Vec3 lower = Vec3::Zero();  // [m]
  Vec3 upper = Vec3::Ones();  // [m]
  std::array<bool, 3> periodic{false, false, false};

  void validate() const {
    static const char* const names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      require_finite(std::string("domain.lower.") + names[a], lower(a));
      require_finite(std::string("domain.upper.") + names[a], upper(a));
      if (!(upper(a) > lower(a)))
        throw InvalidParameter(std::string("domain.upper.") + names[a], upper(a),
                               "(domain.lower." + std::string(names[a]) + " = " + std::to_string(lower(a)) + ", inf)");
    }
  }

  Vec3 length() const { return upper - lower; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  // The image of d with components in [-L/2, L/2] on periodic axes; unchanged on bounded axes.
  Vec3 minimum_image(const Vec3& d) const {
    Vec3 out = d;
    for (int a = 0; a < 3; ++a) {
      if (!periodic[static_cast<std::size_t>(a)]) continue;
      const real period = upper(a) - lower(a);
      out(a) -= period * std::floor(out(a) / period + 0.5);
    }
    return out;
  }

  // Coordinate x mapped into [lower, upper) on a periodic axis a.
  real wrap_coordinate(real x, int a) const {
    const real period = upper(a) - lower(a);
    real y = x - period * std::floor((x - lower(a)) / period);
    // Rounding can land exactly on upper (or a hair below lower); both mean the lower face.
    if (y >= upper(a) || y < lower(a)) y = lower(a);
    return y;
  }

  // Puts every position back into the box on periodic axes; bounded axes are left alone.
  void wrap(Matrix3X& position) const {
    for (int a = 0; a < 3; ++a) {
      if (!periodic[static_cast<std::size_t>(a)]) continue;
      for (Index i = 0; i < position.cols(); ++i) {
        const real x = position(a, i);
        if (!(x >= lower(a) && x < upper(a))) position(a, i) = wrap_coordinate(x, a);
      }
    }
  }

  bool operator==(const Domain& other) const {
    return lower == other.lower && upper == other.upper && periodic == other.periodic;
  }
  bool operator!=(const Domain& other) const { return !(*this == other); }
};

}  // namespace fluidbed::search
