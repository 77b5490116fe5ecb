// Verlet pair list with a skin: a half list of candidate pairs (|minimum_image(x_j - x_i)| <
// r_i + r_j + skin, each unordered pair once, CSR by particle) that is rebuilt only when some
// particle has moved more than skin/2 since the last build. Then no pair can have come into
// contact unlisted: an unlisted pair was at least r_i + r_j + skin apart and each end moved at
// most skin/2. Tested in tests/unit/search/verlet_list_test.cpp (equal to brute_force_pairs on
// bounded, periodic and thin domains; after a cell_order permutation; the rebuild rule).
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/search/domain.hpp>
#include <fluidbed/search/half_pair_list.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace fluidbed::search {

class VerletList {
 public:
  // skin [m], stencil, max_threads, parallel_threshold (see PairSearchParams in half_pair_list.hpp).
  using Params = PairSearchParams;

  explicit VerletList(Params params = {}) : params_(params) { params_.validate(); }

  // Rebuilds on the first call, when the particle count, the radii or the domain changed, or when
  // the largest displacement since the last build (minimum image on periodic axes) exceeds
  // skin/2. Returns true when it rebuilt.
  bool update(const Matrix3X& position, const ArrayX& radius, const Domain& domain) {
    if (needs_rebuild(position, radius, domain)) {
      build(position, radius, domain);
      return true;
    }
    return false;
  }

  // Unconditional rebuild; the positions become the reference for the displacement test.
  void build(const Matrix3X& position, const ArrayX& radius, const Domain& domain) {
    list_.build(position, radius, domain, params_);
    list_.release_scratch();  // rebuilt rarely: the search scratch is not kept between builds
    reference_position_ = position;
    reference_radius_ = radius;
    reference_domain_ = domain;
    built_ = true;
    ++build_count_;
  }

  const std::vector<Index>& offsets() const { return list_.offsets(); }
  const std::vector<std::int32_t>& neighbors() const { return list_.neighbors(); }
  Index pair_count() const { return list_.pair_count(); }

  // new_to_old[k] = old index of the particle placed at k, sorted by cell for locality.
  std::vector<Index> cell_order(const Matrix3X& position, const ArrayX& radius, const Domain& domain) const {
    return list_.cell_order(position, radius, domain, params_);
  }

  std::size_t memory_bytes() const {
    return list_.memory_bytes() + sizeof(real) * static_cast<std::size_t>(reference_position_.size() +
                                                                          reference_radius_.size());
  }

  const Params& params() const { return params_; }
  Index build_count() const { return build_count_; }
  // Largest displacement since the previous build, as measured by the last update() [m].
  real last_max_displacement() const { return last_max_displacement_; }
  const HalfPairList& list() const { return list_; }
  // Positions of the last build: rebuilding from them reproduces the list exactly (the build is
  // deterministic), which is how a checkpoint restores it (scene/scene_checkpoint.hpp).
  const Matrix3X& reference_position() const { return reference_position_; }

  // True on the first call, when the particle count, the radii or the domain changed, or when
  // the largest displacement since the last build exceeds skin/2 (records it).
  bool needs_rebuild(const Matrix3X& position, const ArrayX& radius, const Domain& domain) {
    last_max_displacement_ = 0.0;
    const Index n = position.cols();
    if (!built_ || n != reference_position_.cols() || radius.size() != reference_radius_.size() ||
        domain != reference_domain_)
      return true;
    const Vec3 length = domain.length();
    real period[3], half[3];
    for (int a = 0; a < 3; ++a) {
      const bool p = domain.periodic[static_cast<std::size_t>(a)];
      period[a] = length(a);  // never divided by zero, even where unused
      half[a] = p ? 0.5 * length(a) : std::numeric_limits<real>::infinity();
    }
    real max_squared = 0.0;
    int not_a_number = 0, radius_changed = 0;
    const real* x = position.data();
    const real* x0 = reference_position_.data();
    const real* r = radius.data();
    const real* r0 = reference_radius_.data();
    const int threads = detail::search_threads(params_, n);
    // Branch-free, so that it vectorises: the periodic correction is a select (a no-op on
    // bounded axes, where half is infinite), a NaN is flagged apart from the maximum.
#ifdef _OPENMP
#pragma omp parallel for simd schedule(static) num_threads(threads) if (threads > 1) reduction(max : max_squared) \
    reduction(| : not_a_number, radius_changed)
#else
    (void)threads;
#endif
    for (Index i = 0; i < n; ++i) {
      real squared = 0.0;
      for (int a = 0; a < 3; ++a) {
        const real d = x[3 * i + a] - x0[3 * i + a];
        // Positions wrapped by Domain::wrap may jump by whole periods.
        const bool jumped = d > half[a] || d < -half[a];
        const real e = jumped ? d - period[a] * std::floor(d / period[a] + 0.5) : d;
        squared += e * e;
      }
      max_squared = squared > max_squared ? squared : max_squared;
      not_a_number |= static_cast<int>(squared != squared);
      radius_changed |= static_cast<int>(r[i] != r0[i]);
    }
    // A NaN forces a rebuild, whose position check reports it.
    if (not_a_number != 0) max_squared = std::numeric_limits<real>::infinity();
    last_max_displacement_ = std::sqrt(max_squared);
    const real half_skin = 0.5 * params_.skin;
    return radius_changed != 0 || max_squared > half_skin * half_skin;
  }

 private:
  Params params_;
  HalfPairList list_;
  Matrix3X reference_position_;
  ArrayX reference_radius_;
  Domain reference_domain_;
  bool built_ = false;
  Index build_count_ = 0;
  real last_max_displacement_ = 0.0;
};

}  // namespace fluidbed::search
