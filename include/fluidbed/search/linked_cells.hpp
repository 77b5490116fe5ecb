// Linked cells: the same half list of candidate pairs as VerletList (|minimum_image(x_j - x_i)|
// < r_i + r_j + skin, CSR by particle) but rebuilt on every update(), by default with skin 0,
// i.e. a pure linked-cell search each step. Tested in tests/unit/search/linked_cells_test.cpp
// against brute_force_pairs.
#pragma once

#include <fluidbed/core/types.hpp>
#include <fluidbed/search/domain.hpp>
#include <fluidbed/search/half_pair_list.hpp>

#include <cstdint>
#include <vector>

namespace fluidbed::search {

class LinkedCells {
 public:
  // skin [m], stencil, max_threads, parallel_threshold (see PairSearchParams in half_pair_list.hpp).
  using Params = PairSearchParams;

  explicit LinkedCells(Params params = {}) : params_(params) { params_.validate(); }

  // Always true: the cells are rebuilt every step (the same query as VerletList::needs_rebuild).
  bool needs_rebuild(const Matrix3X&, const ArrayX&, const Domain&) const { return true; }

  // Always rebuilds; returns true.
  bool update(const Matrix3X& position, const ArrayX& radius, const Domain& domain) {
    build(position, radius, domain);
    return true;
  }
  void build(const Matrix3X& position, const ArrayX& radius, const Domain& domain) {
    list_.build(position, radius, domain, params_);
    ++build_count_;
  }

  const std::vector<Index>& offsets() const { return list_.offsets(); }
  const std::vector<std::int32_t>& neighbors() const { return list_.neighbors(); }
  Index pair_count() const { return list_.pair_count(); }

  // new_to_old[k] = old index of the particle placed at k, sorted by cell for locality.
  std::vector<Index> cell_order(const Matrix3X& position, const ArrayX& radius, const Domain& domain) const {
    return list_.cell_order(position, radius, domain, params_);
  }

  std::size_t memory_bytes() const { return list_.memory_bytes(); }
  const Params& params() const { return params_; }
  Index build_count() const { return build_count_; }
  const HalfPairList& list() const { return list_; }

 private:
  Params params_;
  HalfPairList list_;
  Index build_count_ = 0;
};

}  // namespace fluidbed::search
