// Per-contact history (e.g. the tangential spring of Mindlin–Tsuji) that survives neighbour
// list rebuilds and particle reordering: entries are keyed by the two particles' ids, not by
// their current indices. Used by scene/dem_engine.hpp; tested in
// tests/unit/scene/contact_history_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace fluidbed::scene {

// A snapshot of the non-zero history entries of a CSR half list, grouped by owner id.
// Zero entries are not kept: a contact that ended has its history zeroed by the pair loop,
// so "zero" and "absent" are the same state.
// Value: the stored type of the history (DemEngine's history_real).
template <int HistorySize, class Value = real>
class HistorySnapshot {
 public:
  // `ids[i]` is the id of the particle at index i when `offsets/neighbors/history` were built.
  // When `partners_are_particles` is false the partners are not particle indices but fixed
  // keys (e.g. wall numbers) and are stored as they are.
  void capture(const std::vector<Index>& offsets, const std::vector<std::int32_t>& neighbors,
               const std::vector<Value>& history, const std::vector<Index>& ids, bool partners_are_particles = true) {
    const Index n = static_cast<Index>(ids.size());
    // Nothing active (e.g. the first build): no row table either (8 B per particle at a rebuild).
    bool any = false;
    if (offsets.size() == static_cast<std::size_t>(n + 1))
      for (Index k = offsets.front(); k < offsets.back() && !any; ++k) any = active(history, k);
    if (!any) {
      clear();
      return;
    }
    Index max_id = -1;
    for (Index id : ids) max_id = std::max(max_id, id);
    row_start_.assign(static_cast<std::size_t>(max_id + 2), 0);
    partner_.clear();
    values_.clear();
    // Count active entries per owner id, then fill (counting sort by id).
    for (Index i = 0; i < n; ++i)
      for (Index k = offsets[i]; k < offsets[i + 1]; ++k)
        if (active(history, k)) ++row_start_[static_cast<std::size_t>(ids[i] + 1)];
    for (std::size_t r = 1; r < row_start_.size(); ++r) row_start_[r] += row_start_[r - 1];
    partner_.resize(static_cast<std::size_t>(row_start_.back()));
    values_.resize(partner_.size() * HistorySize);
    std::vector<Index> fill(row_start_.begin(), row_start_.end() - 1);
    for (Index i = 0; i < n; ++i)
      for (Index k = offsets[i]; k < offsets[i + 1]; ++k)
        if (active(history, k)) {
          const Index slot = fill[static_cast<std::size_t>(ids[i])]++;
          const Index partner = neighbors[static_cast<std::size_t>(k)];
          partner_[static_cast<std::size_t>(slot)] =
              partners_are_particles ? ids[static_cast<std::size_t>(partner)] : partner;
          std::copy_n(history.data() + k * HistorySize, HistorySize, values_.data() + slot * HistorySize);
        }
  }

  // Copies into `out` (HistorySize reals) the stored history of the pair (a, b) — in either
  // order when `either_order` (particle pairs), else only with owner a (particle–wall) —
  // or zeros when there is none.
  void restore(Index a, Index b, Value* out, bool either_order = true) const {
    if (const Value* v = find(a, b)) {
      std::copy_n(v, HistorySize, out);
      return;
    }
    if (either_order) if (const Value* v = find(b, a)) {
      std::copy_n(v, HistorySize, out);
      return;
    }
    std::fill_n(out, HistorySize, Value(0));
  }
  Index size() const { return static_cast<Index>(partner_.size()); }
  // Frees the snapshot once restored (the engine keeps none between rebuilds).
  void clear() {
    std::vector<Index>().swap(row_start_);
    std::vector<Index>().swap(partner_);
    std::vector<Value>().swap(values_);
  }

 private:
  static bool active(const std::vector<Value>& history, Index k) {
    for (int c = 0; c < HistorySize; ++c)
      if (history[static_cast<std::size_t>(k * HistorySize + c)] != 0.0) return true;
    return false;
  }
  const Value* find(Index owner, Index partner) const {
    if (owner + 1 >= static_cast<Index>(row_start_.size())) return nullptr;
    for (Index s = row_start_[static_cast<std::size_t>(owner)]; s < row_start_[static_cast<std::size_t>(owner + 1)]; ++s)
      if (partner_[static_cast<std::size_t>(s)] == partner) return values_.data() + s * HistorySize;
    return nullptr;
  }
  std::vector<Index> row_start_;
  std::vector<Index> partner_;
  std::vector<Value> values_;
};

}  // namespace fluidbed::scene
