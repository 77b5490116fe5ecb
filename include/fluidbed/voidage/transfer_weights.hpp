// Particle -> cell transfer weights (CSR), built once per step by a voidage scheme and reused
// for the voidage, for spreading the particles' drag reaction onto the gas and for sampling
// the gas at the particles, so that the momentum exchange is conserved exactly (SPEC §7 step 5).
// Also: the per-axis cell span of a sphere shared by the schemes (periodic wrap, bounded clip).
// Tested in tests/unit/voidage/transfer_weights_test.cpp.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/grid.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace fluidbed::voidage {

// Cell indices and CSR offsets in 32 bits: the coupled step streams the weights every step and
// rebuilds them every few, mostly from memory; with a third fewer bytes its drag part took
// 15-18 % less time and its voidage part 3-5 % (docs/performance.md, "Session 17"). The builds
// check that the grid and the entry count fit.
using WeightIndex = std::int32_t;
inline constexpr Index max_weight_index = std::numeric_limits<WeightIndex>::max();

// Throws when a weights' entry count no longer fits WeightIndex.
inline void check_weight_count(std::size_t entries) {
  if (entries > static_cast<std::size_t>(max_weight_index))
    throw InvalidParameter("transfer weight entries", static_cast<double>(entries),
                           "at most " + std::to_string(max_weight_index) + " (32-bit offsets)");
}

// Particle p's cells and weights (fractions of its volume) are in [offsets[p], offsets[p+1]);
// the weights of a particle are > 0 and sum to 1 (to rounding).
struct TransferWeights {
  std::vector<WeightIndex> offsets{0};
  std::vector<WeightIndex> cells;
  std::vector<real> weights;

  Index particle_count() const { return offsets.empty() ? 0 : static_cast<Index>(offsets.size()) - 1; }
  Index begin(Index p) const { return offsets[static_cast<std::size_t>(p)]; }
  Index end(Index p) const { return offsets[static_cast<std::size_t>(p) + 1]; }
  Index cell(Index k) const { return cells[static_cast<std::size_t>(k)]; }
  real weight(Index k) const { return weights[static_cast<std::size_t>(k)]; }

  // Empties the weights, keeping the capacity (no allocation once a step has been built).
  void clear(Index expected_particles = 0) {
    offsets.clear();
    offsets.reserve(static_cast<std::size_t>(expected_particles) + 1);
    offsets.push_back(0);
    cells.clear();
    weights.clear();
  }
  void push(Index cell_index, real w) {
    cells.push_back(static_cast<WeightIndex>(cell_index));  // < cell count, checked by the build
    weights.push_back(w);
  }
  void close_particle() {
    check_weight_count(cells.size());
    offsets.push_back(static_cast<WeightIndex>(cells.size()));
  }
};

// Weighted average of a cell field at particle p [unit of the field].
inline real sample(const TransferWeights& w, Index p, const ArrayX& cell_field) {
  real value = 0.0;
  for (Index k = w.begin(p); k < w.end(p); ++k) value += w.weight(k) * cell_field(w.cell(k));
  return value;
}
inline Vec3 sample(const TransferWeights& w, Index p, const Matrix3X& cell_field) {
  Vec3 value = Vec3::Zero();
  for (Index k = w.begin(p); k < w.end(p); ++k) value += w.weight(k) * cell_field.col(w.cell(k));
  return value;
}
// Voidage at particle p as 1 - sum w (1 - eps_c): never above 1 when every eps_c <= 1, even
// when the weights sum to 1 only to rounding (a plain average could give 1 + 1e-16).
inline real sample_voidage(const TransferWeights& w, Index p, const ArrayX& cell_voidage) {
  real solids = 0.0;
  for (Index k = w.begin(p); k < w.end(p); ++k) solids += w.weight(k) * (1.0 - cell_voidage(w.cell(k)));
  return 1.0 - solids;
}

// V_p = 4/3 pi R^3 for each particle [m^3].
inline ArrayX sphere_volumes(const ArrayX& radius) { return (4.0 / 3.0) * pi * radius.cube(); }

namespace detail {

inline const char* axis_name(int a) { return a == 0 ? "position.x" : (a == 1 ? "position.y" : "position.z"); }

// The cells a sphere's bounding interval [x - R, x + R] touches along one axis.
struct AxisSpan {
  Index first = 0, last = 0;            // unwrapped indices of the whole interval
  Index keep_first = 0, keep_last = 0;  // the part inside the grid (== first/last when periodic)
  bool cut = false;                     // false: the axis is not cut (one cell, 2-D path)
};

// Cell index of coordinate x along axis a, computed in floating point and bounded before the
// conversion so that a far-away particle cannot overflow the integer.
inline Index axis_index(const fluid::Grid& g, int a, real x) {
  const real s = std::floor((x - g.origin[a]) / g.spacing[a]);
  const real limit = 4.0e15;
  return static_cast<Index>(s < -limit ? -limit : (s > limit ? limit : s));
}

// The throws of check_sphere_on_axis and axis_span, out of line: with their messages built
// inline the per-particle checks were not inlined into the schemes' loops (a quarter of
// ExactOverlap's build time; docs/performance.md, "Session 9").
FLUIDBED_COLD_THROW inline void throw_sphere_off_axis(int a, real x, Index p) {
  if (!std::isfinite(x))
    throw RunAborted(-1, "particle " + std::to_string(p), axis_name(a), x, "non-finite position in a voidage scheme");
  throw RunAborted(-1, "particle " + std::to_string(p), axis_name(a), x,
                   "sphere lies wholly outside the bounded grid along this axis");
}
FLUIDBED_COLD_THROW inline void throw_sphere_wider_than_period(int a, real R, Index p) {
  throw InvalidParameter("particle " + std::to_string(p) + " diameter", 2.0 * R,
                         "at most the periodic length of the grid along " + std::string(axis_name(a)));
}

// Rejects a non-finite centre, a sphere wholly outside a bounded axis and a sphere wider than
// a periodic axis. A particle leaving the domain is a run going wrong: RunAborted with step -1
// (the scheme does not know the step; the scene may rethrow with it).
inline void check_sphere_on_axis(const fluid::Grid& g, int a, real x, real R, Index p) {
  if (!std::isfinite(x) ||
      (!g.periodic[a] && !(x + R > g.origin[a] && x - R < g.origin[a] + g.spacing[a] * real(g.cells[a]))))
    throw_sphere_off_axis(a, x, p);
}

inline AxisSpan axis_span(const fluid::Grid& g, int a, real x, real R, bool cut_single_cell_axes, Index p) {
  check_sphere_on_axis(g, a, x, R, p);
  AxisSpan s;
  const Index n = g.cells[a];
  if (n == 1 && !cut_single_cell_axes) return s;  // the whole sphere sits in the one layer
  s.cut = true;
  s.first = axis_index(g, a, x - R);
  s.last = axis_index(g, a, x + R);
  if (g.periodic[a]) {
    if (s.last - s.first + 1 > n) throw_sphere_wider_than_period(a, R, p);
    s.keep_first = s.first;
    s.keep_last = s.last;
  } else {
    s.keep_first = s.first < 0 ? 0 : s.first;
    s.keep_last = s.last > n - 1 ? n - 1 : s.last;
  }
  return s;
}

// Grid index along axis a of an unwrapped in-span index (wraps a periodic axis).
inline Index wrapped(const fluid::Grid& g, int a, Index i) { return g.cells[a] == 1 ? 0 : g.wrap(a, i); }

inline void check_inputs(const fluid::Grid& grid, const Matrix3X& position, const ArrayX& radius) {
  grid.validate();
  if (grid.cell_count() > max_weight_index)
    throw InvalidParameter("grid cell count", static_cast<double>(grid.cell_count()),
                           "at most " + std::to_string(max_weight_index) + " (the weights' 32-bit cell indices)");
  if (position.cols() != radius.size())
    throw InvalidParameter("position count", static_cast<double>(position.cols()),
                           "equal to the radius count " + std::to_string(radius.size()));
  for (Index p = 0; p < radius.size(); ++p)
    if (!(radius(p) > 0.0) || !std::isfinite(radius(p)))
      throw InvalidParameter("radius of particle " + std::to_string(p), radius(p), "(0, inf)");
}

}  // namespace detail

}  // namespace fluidbed::voidage
