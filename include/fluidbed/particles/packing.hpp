// Seeded, deterministic initial placements of non-overlapping spheres in a box: random
// sequential addition (loose, solid fraction <= 0.3) and a jittered lattice filled from the
// bottom (dense starts for tall beds). Every pair ends with a surface gap >= `gap`, every sphere
// at least gap/2 from each wall. Tested in tests/unit/particles/packing_test.cpp.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/random.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/search/cell_grid.hpp>
#include <fluidbed/search/domain.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace fluidbed::particles {

enum class Lattice { hexagonal, simple_cubic };

struct PackingParams {
  Vec3 lower = Vec3::Zero();            // [m] box corner
  Vec3 upper = Vec3::Ones();            // [m] opposite corner
  Index count = 0;                      // number of spheres
  real mean_diameter = 0.0;             // [m]
  real diameter_half_width = 0.0;       // [m] diameters uniform in [mean - hw, mean + hw]
  real gap = 0.0;                       // [m] minimum surface gap between spheres (gap/2 to walls)
  std::uint64_t seed = 1;
  // random_packing: requests above this solid fraction (counting each sphere at diameter d + gap)
  // are refused; random sequential addition jams near 0.38.
  real max_solid_fraction = 0.30;
  Index max_attempts = 100000;          // random_packing: tries per sphere before giving up
  // lattice_packing: layers of this kind stacked along y; site spacing (centre distance of
  // neighbouring sites), 0 meaning d_max + 2 gap. Each sphere is jittered within the free space
  // s - gap - d_i, so the spacing sets both the solid fraction and the randomness.
  Lattice lattice = Lattice::hexagonal;
  real lattice_spacing = 0.0;           // [m]

  real max_diameter() const { return mean_diameter + diameter_half_width; }
  real spacing() const { return lattice_spacing > 0.0 ? lattice_spacing : max_diameter() + 2.0 * gap; }
  // Expected solid fraction of `count` spheres of diameter d + extra in the box.
  real expected_fraction(real extra) const {
    const real big = mean_diameter + extra;
    const real mean_cube = big * big * big + big * diameter_half_width * diameter_half_width;
    return static_cast<real>(count) * (pi / 6.0) * mean_cube / (upper - lower).prod();
  }

  void validate() const {
    static const char* const axis[3] = {"x", "y", "z"};
    require_positive("packing mean_diameter", mean_diameter);
    require_in_range("packing diameter_half_width", diameter_half_width, 0.0, mean_diameter, false, true);
    require_non_negative("packing gap", gap);
    require_non_negative("packing count", static_cast<double>(count));
    require_in_range("packing max_solid_fraction", max_solid_fraction, 0.0, 0.38, true, false);
    require_positive("packing max_attempts", static_cast<double>(max_attempts));
    for (int a = 0; a < 3; ++a) {
      require_finite(std::string("packing lower.") + axis[a], lower(a));
      require_finite(std::string("packing upper.") + axis[a], upper(a));
      const real need = max_diameter() + gap;
      if (!(upper(a) - lower(a) >= need))
        throw InvalidParameter(std::string("packing box length along ") + axis[a], upper(a) - lower(a),
                               "[d_max + gap = " + std::to_string(need) + ", inf)");
    }
    if (lattice_spacing != 0.0 && !(lattice_spacing >= max_diameter() + gap && std::isfinite(lattice_spacing)))
      throw InvalidParameter("packing lattice_spacing", lattice_spacing,
                             "0 or [d_max + gap = " + std::to_string(max_diameter() + gap) + ", inf)");
  }
};

struct Packing {
  Matrix3X position;  // [m]
  ArrayX radius;      // [m]
};

// Products added to a sum are written as std::fma, which is correctly rounded everywhere, so a
// compiler that contracts a * b + c into an FMA (-march=native) cannot change the bits: the same
// seed gives the same packing on every compiler and flag set.
namespace detail {

inline real draw_diameter(Random& random, const PackingParams& p) {
  return std::fma(p.diameter_half_width, 2.0 * random.uniform01() - 1.0, p.mean_diameter);
}

}  // namespace detail

// Bulk solid fraction of lattice_packing far from walls: (sqrt(2) pi / 6 hexagonal, pi / 6
// simple cubic) * <d^3> / s^3.
inline real lattice_solid_fraction(const PackingParams& p) {
  const real s = p.spacing();
  const real hw = p.diameter_half_width;
  const real mean_cube = p.mean_diameter * (p.mean_diameter * p.mean_diameter + hw * hw);
  const real packing = p.lattice == Lattice::hexagonal ? std::sqrt(2.0) * pi / 6.0 : pi / 6.0;
  return packing * mean_cube / (s * s * s);
}

// Random sequential addition: each sphere takes the first of up to max_attempts uniform
// positions that keeps the gap to every placed sphere (found through a cell grid) and to the walls.
inline Packing random_packing(const PackingParams& p) {
  p.validate();
  if (p.count >= std::numeric_limits<std::int32_t>::max())
    throw InvalidParameter("packing count", static_cast<double>(p.count), "below 2^31 - 1 for random_packing");
  const real requested = p.expected_fraction(p.gap);
  if (requested > p.max_solid_fraction) {
    const auto achievable = static_cast<Index>(std::floor(static_cast<real>(p.count) * p.max_solid_fraction / requested));
    std::ostringstream allowed;
    allowed.precision(4);
    allowed << "[0, " << achievable << "]: random sequential addition jams near solid fraction 0.38 and is refused above "
            << p.max_solid_fraction << " (counting diameters d + gap); this request is " << requested
            << ", use lattice_packing for denser beds";
    throw InvalidParameter("packing count", static_cast<double>(p.count), allowed.str());
  }
  search::Domain box;
  box.lower = p.lower;
  box.upper = p.upper;
  const search::CellGrid grid(box, p.max_diameter() + p.gap, 4 * p.count + 4096);
  std::vector<std::int32_t> head(static_cast<std::size_t>(grid.cell_count()), -1);
  std::vector<std::int32_t> next(static_cast<std::size_t>(p.count), -1);

  Packing out;
  out.position.resize(3, p.count);
  out.radius.resize(p.count);
  Random random(p.seed);
  std::int32_t cells[27];
  for (Index k = 0; k < p.count; ++k) {
    const real r = 0.5 * detail::draw_diameter(random, p);
    const Vec3 lo = p.lower.array() + (r + 0.5 * p.gap);
    const Vec3 span = (p.upper - p.lower).array() - 2.0 * (r + 0.5 * p.gap);
    bool placed = false;
    for (Index attempt = 0; attempt < p.max_attempts && !placed; ++attempt) {
      Vec3 x;
      for (int a = 0; a < 3; ++a) x(a) = std::fma(span(a), random.uniform01(), lo(a));
      const std::int32_t cell = grid.cell_of(x(0), x(1), x(2));
      const int m = grid.neighbour_cells(cell, cells);
      bool free = true;
      for (int q = 0; q < m && free; ++q)
        for (std::int32_t j = head[static_cast<std::size_t>(cells[q])]; j >= 0 && free; j = next[static_cast<std::size_t>(j)]) {
          const real reach = r + out.radius(j) + p.gap;
          free = (out.position.col(j) - x).squaredNorm() >= reach * reach;
        }
      if (!free) continue;
      out.position.col(k) = x;
      out.radius(k) = r;
      next[static_cast<std::size_t>(k)] = head[static_cast<std::size_t>(cell)];
      head[static_cast<std::size_t>(cell)] = static_cast<std::int32_t>(k);
      placed = true;
    }
    if (!placed) {
      std::ostringstream allowed;
      allowed << "[0, " << k << "]: random sequential addition placed only " << k << " spheres (solid fraction "
              << static_cast<real>(k) / static_cast<real>(p.count) * p.expected_fraction(0.0) << ") before "
              << p.max_attempts << " tries failed; use a larger box or lattice_packing";
      throw InvalidParameter("packing count", static_cast<double>(p.count), allowed.str());
    }
  }
  return out;
}

namespace detail {

// Lattice sites (x, z) of one layer, kept where a sphere fits with the wall clearance.
inline void layer_sites(const PackingParams& p, int layer, std::vector<Vec3>& sites, real y) {
  const real s = p.spacing();
  const real lo_x = p.lower(0) + 0.5 * s, hi_x = p.upper(0) - 0.5 * s;
  const real lo_z = p.lower(2) + 0.5 * s, hi_z = p.upper(2) - 0.5 * s;
  const bool hex = p.lattice == Lattice::hexagonal;
  const real row_step = hex ? s * std::sqrt(3.0) / 2.0 : s;
  // Hexagonal layers alternate A/B: B sits over the centroids of A's triangles.
  const bool b_layer = hex && (layer % 2 == 1);
  const real shift_z = b_layer ? s / (2.0 * std::sqrt(3.0)) : 0.0;
  sites.clear();
  for (int row = 0;; ++row) {
    const real z = std::fma(row, row_step, lo_z + shift_z);
    if (z > hi_z) break;
    const real shift_x = (hex && row % 2 == 1 ? 0.5 * s : 0.0) + (b_layer ? 0.5 * s : 0.0);
    for (int col = 0;; ++col) {
      const real x = std::fma(col, s, lo_x + shift_x - (shift_x >= s ? s : 0.0));
      if (x > hi_x) break;
      sites.emplace_back(x, y, z);
    }
  }
}

}  // namespace detail

// Layers of lattice sites from the bottom (lower y first: gravity is -y); the top layer, if only
// partly needed, takes a random subset of its sites. Each sphere gets an independent diameter
// and a jitter uniform in a cube of half-width (s - gap - d_i) / (2 sqrt 3) per axis, so its
// centre stays within (s - gap - d_i)/2 of the site and every pair keeps the gap.
inline Packing lattice_packing(const PackingParams& p) {
  p.validate();
  const real s = p.spacing();
  const bool hex = p.lattice == Lattice::hexagonal;
  const real layer_step = hex ? s * std::sqrt(2.0 / 3.0) : s;
  const real lo_y = p.lower(1) + 0.5 * s, hi_y = p.upper(1) - 0.5 * s;

  Packing out;
  out.position.resize(3, p.count);
  out.radius.resize(p.count);
  Random random(p.seed);
  std::vector<Vec3> sites;
  std::vector<std::int32_t> pick;
  Index filled = 0;
  Index capacity = 0;
  for (int layer = 0; filled < p.count; ++layer) {
    const real y = std::fma(layer, layer_step, lo_y);
    if (y > hi_y) {
      std::ostringstream allowed;
      allowed << "[0, " << capacity << "]: the box holds " << capacity << " lattice sites at spacing " << s
              << " m; use a taller box or a smaller spacing";
      throw InvalidParameter("packing count", static_cast<double>(p.count), allowed.str());
    }
    detail::layer_sites(p, layer, sites, y);
    capacity += static_cast<Index>(sites.size());
    const Index take = std::min<Index>(p.count - filled, static_cast<Index>(sites.size()));
    pick.resize(sites.size());
    for (std::size_t q = 0; q < sites.size(); ++q) pick[q] = static_cast<std::int32_t>(q);
    if (take < static_cast<Index>(sites.size())) {
      // A partial Fisher-Yates draw of `take` sites, then back in site order for locality.
      for (Index q = 0; q < take; ++q) {
        const auto other = static_cast<std::size_t>(q) + static_cast<std::size_t>(random.below(sites.size() - static_cast<std::size_t>(q)));
        std::swap(pick[static_cast<std::size_t>(q)], pick[other]);
      }
      pick.resize(static_cast<std::size_t>(take));
      std::sort(pick.begin(), pick.end());
    }
    for (Index q = 0; q < take; ++q) {
      const real d = detail::draw_diameter(random, p);
      const real half_width = (s - p.gap - d) / (2.0 * std::sqrt(3.0));
      Vec3 x = sites[static_cast<std::size_t>(pick[static_cast<std::size_t>(q)])];
      for (int a = 0; a < 3; ++a) x(a) = std::fma(half_width, 2.0 * random.uniform01() - 1.0, x(a));
      out.position.col(filled) = x;
      out.radius(filled) = 0.5 * d;
      ++filled;
    }
  }
  return out;
}

}  // namespace fluidbed::particles
