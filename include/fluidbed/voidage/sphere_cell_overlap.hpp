// Exact volume of a sphere ∩ axis-aligned box, in closed form (SPEC §7, after Khawaja et al. 2012).
// Method (SPEC §7, derived there; this is our own implementation of it):
//  1. Work relative to the sphere centre in units of R; clamp each box bound to [-1, 1].
//  2. Along each axis write the indicator of [lo, hi] through half-spaces G(t) = {x > t}, t >= 0,
//     using the reflection x -> -x (the ball and the other two axes' constraints are symmetric
//     under it): [lo,hi] ~ G(lo) - G(hi) (0 <= lo), 2 G(0) - G(-lo) - G(hi) (lo < 0 <= hi),
//     G(-hi) - G(-lo) (hi < 0); G(1) is empty. So each axis gives at most three (coefficient, t)
//     terms and V = sum over the product of terms of c_x c_y c_z W(t_x, t_y, t_z). This is the
//     8-corner inclusion–exclusion of SPEC §7 with its reflections applied axis by axis; an axis
//     the sphere does not cross collapses to the single term 2 G(0).
//  3. W(a, b, c) = |ball ∩ {x > a, y > b, z > c}| for a, b, c >= 0 by the divergence theorem:
//       W = (Omega - a Q_a - b Q_b - c Q_c)/3  (R = 1), 0 if a^2 + b^2 + c^2 >= 1,
//       Q_a = b c - (b h_ab + c h_ac)/2 + r_a^2 th_a/2   (disc of radius r_a with y > b, z > c),
//       th_a = pi/2 - asin(b/r_a) - asin(c/r_a),  r_a = sqrt(1 - a^2),  h_ab = sqrt(1 - a^2 - b^2),
//       Omega = 2 pi - (a th_a + b th_b + c th_c) - sum_pairs (pi - acos(p q/(r_p r_q)))  (Gauss–Bonnet).
// Units: lengths [m], volume [m^3]. Absolute error ~1e-16 V_sphere.
// Tested in tests/unit/voidage/sphere_cell_overlap_test.cpp (SPEC §7 reference volumes,
// face/edge/vertex/inside cases, random boxes against numerical quadrature, partition of unity).
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <cmath>

namespace fluidbed::voidage {

namespace detail {

// asin/acos arguments are inside [-1, 1] mathematically when a^2+b^2+c^2 < 1 (SPEC §7 step 4);
// this only guards against the last-bit rounding of the quotient.
inline real unit_clamp(real x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }

// W(a, b, 0), a, b > 0, a^2 + b^2 < 1: the general formula below at c = 0, where r_c = 1,
// h_ac = r_a, h_bc = r_b, th_c's asin(c/r_c) and two of the three acos terms are constants:
//   Omega = acos(a b/(r_a r_b)) - a th_a - b th_b,  Q_a = r_a^2 th_a/2 - b h_ab/2 (Q_b alike),
// 2 asin and 1 acos instead of 6 and 3 (tested against the general formula).
inline real two_cut_wedge(real a, real b) {
  const real ra = std::sqrt(1.0 - a * a), rb = std::sqrt(1.0 - b * b);
  const real hab = std::sqrt(std::max(0.0, 1.0 - a * a - b * b));
  const real tha = 0.5 * pi - std::asin(unit_clamp(b / ra));
  const real thb = 0.5 * pi - std::asin(unit_clamp(a / rb));
  const real omega = std::acos(unit_clamp(a * b / (ra * rb))) - a * tha - b * thb;
  const real qa = 0.5 * (ra * ra * tha - b * hab);
  const real qb = 0.5 * (rb * rb * thb - a * hab);
  return (omega - a * qa - b * qb) / 3.0;
}

inline real general_octant_wedge(real a, real b, real c);

// W(a, b, c) for the unit ball, a, b, c >= 0 (symmetric in its arguments).
inline real unit_octant_wedge(real a, real b, real c) {
  const real a2 = a * a, b2 = b * b, c2 = c * c;
  if (a2 + b2 + c2 >= 1.0) return 0.0;
  // Two cuts through the centre (the common case of a sphere crossing one face): a quarter of
  // the cap of height h = 1 - t, pi h^2 (3 - h)/12 = pi (1 - t)^2 (2 + t)/12; all three: pi/6.
  const int zeros = (a == 0.0) + (b == 0.0) + (c == 0.0);
  if (zeros >= 2) {
    const real t = a + b + c;
    return pi * (1.0 - t) * (1.0 - t) * (2.0 + t) / 12.0;
  }
  if (zeros == 1) {  // two cuts (a sphere across an edge of a 2-D grid): the formula at c = 0
    const real p = a == 0.0 ? b : a, q = c == 0.0 ? b : c;  // the two non-zero cuts
    return two_cut_wedge(p, q);
  }
  return general_octant_wedge(a, b, c);
}

// W(a, b, c) by the general formula (any a, b, c >= 0 with a^2 + b^2 + c^2 < 1).
inline real general_octant_wedge(real a, real b, real c) {
  const real a2 = a * a, b2 = b * b, c2 = c * c;
  const real ra = std::sqrt(1.0 - a2), rb = std::sqrt(1.0 - b2), rc = std::sqrt(1.0 - c2);
  const real hab = std::sqrt(std::max(0.0, 1.0 - a2 - b2));
  const real hac = std::sqrt(std::max(0.0, 1.0 - a2 - c2));
  const real hbc = std::sqrt(std::max(0.0, 1.0 - b2 - c2));
  const real half_pi = 0.5 * pi;
  const real tha = half_pi - std::asin(unit_clamp(b / ra)) - std::asin(unit_clamp(c / ra));
  const real thb = half_pi - std::asin(unit_clamp(a / rb)) - std::asin(unit_clamp(c / rb));
  const real thc = half_pi - std::asin(unit_clamp(a / rc)) - std::asin(unit_clamp(b / rc));
  const real omega = 2.0 * pi - (a * tha + b * thb + c * thc) -
                     (3.0 * pi - std::acos(unit_clamp(a * b / (ra * rb))) - std::acos(unit_clamp(a * c / (ra * rc))) -
                      std::acos(unit_clamp(b * c / (rb * rc))));
  const real qa = b * c - 0.5 * (b * hab + c * hac) + 0.5 * ra * ra * tha;
  const real qb = a * c - 0.5 * (a * hab + c * hbc) + 0.5 * rb * rb * thb;
  const real qc = a * b - 0.5 * (a * hac + b * hbc) + 0.5 * rc * rc * thc;
  return (omega - a * qa - b * qb - c * qc) / 3.0;
}

// The half-space terms of one axis: indicator of [lo, hi] (unit-ball coordinates).
struct AxisTerms {
  int count = 0;
  real coefficient[3];
  real cut[3];  // t in [0, 1)
  void add(real c, real t) {
    if (t < 1.0) {
      coefficient[count] = c;
      cut[count] = t;
      ++count;
    }
  }
};

// Terms of [lo, hi] after clamping to [-1, 1]; count == 0 when the slab misses the ball.
inline AxisTerms axis_terms(real lo, real hi) {
  lo = std::max(lo, -1.0);
  hi = std::min(hi, 1.0);
  AxisTerms terms;
  if (!(lo < hi)) return terms;
  if (lo >= 0.0) {
    terms.add(1.0, lo);
    terms.add(-1.0, hi);
  } else if (hi >= 0.0) {
    terms.add(2.0, 0.0);
    terms.add(-1.0, -lo);
    terms.add(-1.0, hi);
  } else {
    terms.add(1.0, -hi);
    terms.add(-1.0, -lo);
  }
  return terms;
}

// Overlap of the unit ball with the box [lo, hi] given by its per-axis terms.
inline real unit_overlap(const AxisTerms& x, const AxisTerms& y, const AxisTerms& z) {
  real volume = 0.0;
  for (int i = 0; i < x.count; ++i)
    for (int j = 0; j < y.count; ++j) {
      const real cxy = x.coefficient[i] * y.coefficient[j];
      for (int k = 0; k < z.count; ++k)
        volume += cxy * z.coefficient[k] * unit_octant_wedge(x.cut[i], y.cut[j], z.cut[k]);
    }
  return volume;
}

}  // namespace detail

// |sphere(centre, radius) ∩ [lower, upper]| [m^3]. Bounds may be infinite (an uncut axis).
inline real sphere_box_overlap(const Vec3& centre, real radius, const Vec3& lower, const Vec3& upper) {
  require_positive("sphere radius", radius);
  const real inv = 1.0 / radius;
  detail::AxisTerms terms[3];
  for (int a = 0; a < 3; ++a) {
    if (!(lower[a] <= upper[a])) throw InvalidParameter("box lower bound", lower[a], "<= the upper bound");
    terms[a] = detail::axis_terms((lower[a] - centre[a]) * inv, (upper[a] - centre[a]) * inv);
    if (terms[a].count == 0) return 0.0;
  }
  return radius * radius * radius * detail::unit_overlap(terms[0], terms[1], terms[2]);
}

}  // namespace fluidbed::voidage
