// Test helpers for the broad phases: random polydisperse particle sets and a check that a CSR
// half list is well formed and equal, as a set of unordered pairs, to brute_force_pairs.
#pragma once

#include <fluidbed/core/random.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/search/brute_force.hpp>
#include <fluidbed/search/domain.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace pair_check {

using fluidbed::ArrayX;
using fluidbed::Index;
using fluidbed::Matrix3X;
using fluidbed::real;
using fluidbed::Vec3;
using fluidbed::search::Domain;

// The paper's particles: d = 0.15 mm +- 0.00625 mm.
inline constexpr real mean_diameter = 0.15e-3;
inline constexpr real diameter_half_width = 0.00625e-3;

struct ParticleSet {
  Matrix3X position;
  ArrayX radius;
};

// n particles uniform in the box grown by `margin` on every side (overlaps allowed: a broad
// phase must list overlapping pairs too), diameters uniform in the paper's range.
inline ParticleSet random_set(Index n, const Domain& domain, std::uint64_t seed, real margin = 0.0) {
  fluidbed::Random random(seed);
  ParticleSet set;
  set.position.resize(3, n);
  set.radius.resize(n);
  for (Index i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a)
      set.position(a, i) = random.uniform(domain.lower(a) - margin, domain.upper(a) + margin);
    set.radius(i) = 0.5 * (mean_diameter + diameter_half_width * random.uniform(-1.0, 1.0));
  }
  return set;
}

// Box with n particles at roughly `neighbours` expected candidates per particle within 2 r + skin.
inline Vec3 box_for(Index n, real neighbours, real skin, Vec3 shape) {
  const real cut = mean_diameter + skin;
  const real volume_per_particle = (4.0 / 3.0) * 3.14159265358979 * cut * cut * cut / neighbours;
  const real scale = std::cbrt(static_cast<real>(n) * volume_per_particle / shape.prod());
  return shape * scale;
}

using PairVector = std::vector<std::pair<Index, Index>>;

// The list as sorted (min, max) pairs, after checking its structure: offsets of size N + 1,
// non-decreasing, from 0 to the pair count; neighbours in range and never the particle itself.
template <class List>
PairVector pairs_of(const List& list, Index n) {
  const auto& offsets = list.offsets();
  const auto& neighbors = list.neighbors();
  REQUIRE(static_cast<Index>(offsets.size()) == n + 1);
  REQUIRE(offsets.front() == 0);
  REQUIRE(offsets.back() == static_cast<Index>(neighbors.size()));
  REQUIRE(list.pair_count() == static_cast<Index>(neighbors.size()));
  PairVector pairs;
  pairs.reserve(neighbors.size());
  bool structure_ok = true;
  for (Index i = 0; i < n; ++i) {
    structure_ok = structure_ok && offsets[static_cast<std::size_t>(i)] <= offsets[static_cast<std::size_t>(i + 1)];
    for (Index k = offsets[static_cast<std::size_t>(i)]; k < offsets[static_cast<std::size_t>(i + 1)]; ++k) {
      const Index j = neighbors[static_cast<std::size_t>(k)];
      structure_ok = structure_ok && j >= 0 && j < n && j != i;
      pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  REQUIRE(structure_ok);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Equal as sets, and no unordered pair listed twice.
template <class List>
void require_equals_brute_force(const List& list, const ParticleSet& set, const Domain& domain, real skin) {
  const Index n = set.position.cols();
  const PairVector listed = pairs_of(list, n);
  const PairVector duplicates_removed = [&] {
    PairVector unique = listed;
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    return unique;
  }();
  CHECK(duplicates_removed.size() == listed.size());
  PairVector reference = fluidbed::search::brute_force_pairs(set.position, set.radius, domain, skin);
  std::sort(reference.begin(), reference.end());
  // A few pairs expected at least, or the comparison would be vacuous.
  REQUIRE(reference.size() > 0);
  CHECK(duplicates_removed.size() == reference.size());
  CHECK(duplicates_removed == reference);
}

}  // namespace pair_check
