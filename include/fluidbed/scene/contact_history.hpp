// Per-contact history (e.g. the tangential spring of Mindlin–Tsuji) that survives neighbour
// list rebuilds and particle reordering: entries are keyed by the two particles' ids, not by
// their current indices. Used by scene/dem_engine.hpp; tested in
// tests/unit/scene/contact_history_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fluidbed::scene {

// A snapshot of the non-zero history entries of a CSR half list, grouped by owner id.
// Zero entries are not kept: a contact that ended has its history zeroed by the pair loop,
// so "zero" and "absent" are the same state.
// Value: the stored type of the history (DemEngine's history_real).
template <int HistorySize, class Value = real>
class HistorySnapshot {
 public:
  // `ids[i]` is the id of the particle at index i when `offsets/neighbors/history` were built
  // (ids unique). When `partners_are_particles` is false the partners are not particle indices
  // but fixed keys (e.g. wall numbers) and are stored as they are. `threads` OpenMP threads
  // share the passes over the particles; the snapshot is the same for any count.
  void capture(const std::vector<Index>& offsets, const std::vector<std::int32_t>& neighbors,
               const std::vector<Value>& history, const std::vector<Index>& ids, bool partners_are_particles = true,
               int threads = 1) {
    const Index* id = ids.data();
    capture_keyed(offsets, neighbors, history, static_cast<Index>(ids.size()), [id](Index i) { return id[i]; },
                  partners_are_particles, threads);
  }
  // The same keyed by the particles' indices at the capture (key i for index i, no id table):
  // the rows lie in index order, so a restore that walks the particles in (nearly) that order
  // reads the snapshot sequentially instead of at random ids. Restore with the capture-time
  // index of each particle (DemEngine: its index, or the sort's old index when it reordered).
  void capture_by_index(const std::vector<Index>& offsets, const std::vector<std::int32_t>& neighbors,
                        const std::vector<Value>& history, Index n, int threads = 1) {
    capture_keyed(offsets, neighbors, history, n, [](Index i) { return i; }, true, threads);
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
  // key(i): the unique key of the particle at index i (its id, or i itself).
  template <class KeyOf>
  void capture_keyed(const std::vector<Index>& offsets, const std::vector<std::int32_t>& neighbors,
                     const std::vector<Value>& history, Index n, KeyOf key, bool partners_are_particles, int threads) {
    // Nothing active (e.g. the first build): no row table either (8 B per particle at a rebuild).
    bool any = false;
    if (offsets.size() == static_cast<std::size_t>(n + 1))
      for (Index k = offsets.front(); k < offsets.back() && !any; ++k) any = active(history, k) != 0;
    if (!any) {
      clear();
      return;
    }
    Index max_id = -1;
    for (Index i = 0; i < n; ++i) max_id = std::max(max_id, key(i));
    row_start_.assign(static_cast<std::size_t>(max_id + 2), 0);
    const Index* off = offsets.data();
    const Value* h = history.data();
    // Active entries per owner (one owner per id), then their prefix sum: the rows.
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#else
    (void)threads;
#endif
    for (Index i = 0; i < n; ++i) {
      Index count = 0;
      for (Index k = off[i]; k < off[i + 1]; ++k) count += active_at(h, k);
      row_start_[static_cast<std::size_t>(key(i) + 1)] = count;
    }
    for (std::size_t r = 1; r < row_start_.size(); ++r) row_start_[r] += row_start_[r - 1];
    // One spare entry per thread past the rows takes the inactive entries' stores: the fill
    // below has no branch on the (unpredictable) activity of each entry. The spares are
    // `spare_stride` entries apart: adjacent ones shared a cache line, which the threads then
    // wrote in turn for every other entry (docs/performance.md, "Session 9").
    const Index total = row_start_.back();
    const int team = std::max(1, threads);
    partner_.resize(static_cast<std::size_t>(total + team * spare_stride));
    values_.resize(static_cast<std::size_t>(total + team * spare_stride) * HistorySize);
    Index* partner = partner_.data();
    Value* values = values_.data();
    const std::int32_t* nb = neighbors.data();
#ifdef _OPENMP
#pragma omp parallel num_threads(team) if (team > 1)
#endif
    {
      Index spare = total;
#ifdef _OPENMP
      spare += spare_stride * omp_get_thread_num();
#pragma omp for schedule(static)
#endif
      for (Index i = 0; i < n; ++i) {
        Index slot = row_start_[static_cast<std::size_t>(key(i))];
        for (Index k = off[i]; k < off[i + 1]; ++k) {
          const Index on = active_at(h, k);
          const Index at = on ? slot : spare;
          const Index p = nb[k];
          partner[at] = partners_are_particles ? key(p) : p;
          for (int c = 0; c < HistorySize; ++c) values[at * HistorySize + c] = h[k * HistorySize + c];
          slot += on;
        }
      }
    }
    partner_.resize(static_cast<std::size_t>(total));
    values_.resize(static_cast<std::size_t>(total) * HistorySize);
  }

  static Index active(const std::vector<Value>& history, Index k) { return active_at(history.data(), k); }
  // 1 when any of entry k's values is non-zero, without a branch (integer ORs).
  static Index active_at(const Value* history, Index k) {
    unsigned any = 0;
    for (int c = 0; c < HistorySize; ++c) any |= static_cast<unsigned>(history[k * HistorySize + c] != Value(0));
    return static_cast<Index>(any);
  }
  const Value* find(Index owner, Index partner) const {
    if (owner + 1 >= static_cast<Index>(row_start_.size())) return nullptr;
    for (Index s = row_start_[static_cast<std::size_t>(owner)]; s < row_start_[static_cast<std::size_t>(owner + 1)]; ++s)
      if (partner_[static_cast<std::size_t>(s)] == partner) return values_.data() + s * HistorySize;
    return nullptr;
  }
  static constexpr Index spare_stride = 16;  // entries: >= 128 B of partners, of values
  std::vector<Index> row_start_;
  std::vector<Index> partner_;
  std::vector<Value> values_;
};

}  // namespace fluidbed::scene
