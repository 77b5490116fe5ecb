// The drag reaction scattered from the particles to the cells, cell by cell:
//   cell_force_density(:, c) -= sum_p (w_pc / V_cell) f_drag(:, p),  p in particle order.
// The transfer weights are particle-major (voidage/transfer_weights.hpp). Scattered in that order,
// each cell's sum is a chain of read-modify-writes through memory, and the particles of a cell
// follow one another, so the chain sets the pace. Here the weights are first indexed cell-major,
// once per set of weights (a counting sort). Then each cell's sum runs in registers, the cells
// are independent, and they may be cut into threads. The operations on each cell are those of the
// particle-major loop in the same order: the same bits for any thread count.
// Used by coupling/interphase_forces.hpp; tested in tests/unit/coupling/interphase_forces_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fluidbed::coupling {

class ReactionScatter {
 public:
  // Fewer particles than this: index() runs on one thread (the team's start costs more).
  static constexpr Index parallel_threshold = 4000;

  // Indexes `weights` (particle-major) by cell; `cells` is the grid's cell count. A parallel
  // counting sort: each of `threads` threads counts, then places, the entries of its run of
  // particles, after those of the runs before it in every cell, so each cell's entries are in
  // particle order and the index is the same for any thread count (the serial sort took 2.2 ms
  // per voidage update of case 1).
  void index(const voidage::TransferWeights& weights, Index cells, int threads = 1) {
    const Index n = weights.particle_count();
    if (n > 2147483647)
      throw InvalidParameter("ReactionScatter particle count", static_cast<double>(n), "below 2^31 (32-bit entries)");
    const std::size_t entries = weights.cells.size();
    const int team = threads > 1 && n >= parallel_threshold ? threads : 1;
    const auto columns = static_cast<std::size_t>(cells);
    // count_[t * cells + c]: thread t's entries in cell c, then where they start.
    count_.assign(static_cast<std::size_t>(team) * columns, 0);
    if (n == 0) {
      offsets_.assign(columns + 1, 0);
      particle_.clear();
      weight_.clear();
      source_ = &weights;
      particles_ = 0;
      entries_ = 0;
      return;
    }
    particle_.resize(entries);
    weight_.resize(entries);
    const Index* offset = weights.offsets.data();
    const Index* cell = weights.cells.data();
    const real* weight = weights.weights.data();
#ifdef _OPENMP
#pragma omp parallel num_threads(team) if (team > 1)
#endif
    {
#ifdef _OPENMP
      const int t = team > 1 ? omp_get_thread_num() : 0;
#else
      const int t = 0;
#endif
      Index* mine = count_.data() + static_cast<std::size_t>(t) * columns;
      const Index p0 = n * t / team, p1 = n * (t + 1) / team;
      for (Index k = offset[p0]; k < offset[p1]; ++k) ++mine[cell[k]];
#ifdef _OPENMP
#pragma omp barrier
#pragma omp single
#endif
      {
        offsets_.assign(columns + 1, 0);
        Index at = 0;
        for (std::size_t c = 0; c < columns; ++c) {
          offsets_[c] = at;
          for (int u = 0; u < team; ++u) {
            Index& slot = count_[static_cast<std::size_t>(u) * columns + c];
            const Index here = slot;
            slot = at;
            at += here;
          }
        }
        offsets_[columns] = at;
      }  // implicit barrier
      for (Index p = p0; p < p1; ++p)
        for (Index k = offset[p]; k < offset[p + 1]; ++k) {
          const auto to = static_cast<std::size_t>(mine[cell[k]]++);
          particle_[to] = static_cast<std::int32_t>(p);
          weight_[to] = weight[k];
        }
    }
    source_ = &weights;
    particles_ = n;
    entries_ = entries;
  }
  // Whether the index was made from these weights (same object and sizes, not forgotten since):
  // whoever changes the weights in place calls forget() or index() (InterphaseForces).
  void forget() { source_ = nullptr; }
  bool indexes(const voidage::TransferWeights& weights, Index cells) const {
    return source_ == &weights && particles_ == weights.particle_count() && entries_ == weights.cells.size() &&
           static_cast<Index>(offsets_.size()) == cells + 1;
  }

  // cell_force_density(:, c) -= (w / V_cell) drag(:, p) over the entries of each cell; `drag` is
  // 3 x N (column p: particle p), `out` 3 x cells. Each thread takes a run of cells holding an
  // equal share of the entries, not of the cells: a bed fills the lower cells and leaves the
  // freeboard's empty, so equal cell counts gave one thread all the work (2 threads, case 1:
  // 0.54 ms, as slow as one thread's 0.60).
  void scatter(const real* drag, real inv_cell_volume, real* out, int threads) const {
    const Index cells = static_cast<Index>(offsets_.size()) - 1;
    const int team = threads > 1 && cells >= 64 ? threads : 1;
    (void)team;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(team) if (team > 1)
#endif
    for (int t = 0; t < team; ++t) scatter_cells(first_cell(t, team), first_cell(t + 1, team), drag, inv_cell_volume, out);
  }

 private:
  // The first cell of thread t's run: the cell holding entry t E / team (E entries in all).
  Index first_cell(int t, int team) const {
    const Index cells = static_cast<Index>(offsets_.size()) - 1;
    if (t == 0) return 0;
    if (t == team) return cells;
    const Index target = static_cast<Index>(entries_) * t / team;
    return static_cast<Index>(std::upper_bound(offsets_.begin(), offsets_.end() - 1, target) - offsets_.begin()) - 1;
  }
  void scatter_cells(Index c0, Index c1, const real* drag, real inv_cell_volume, real* out) const {
    const Index* offset = offsets_.data();
    const std::int32_t* particle = particle_.data();
    const real* weight = weight_.data();
    for (Index c = c0; c < c1; ++c) {
      real x = out[3 * c], y = out[3 * c + 1], z = out[3 * c + 2];
      for (Index e = offset[c]; e < offset[c + 1]; ++e) {
        const real share = weight[e] * inv_cell_volume;
        const real* f = drag + 3 * static_cast<Index>(particle[e]);
        x -= share * f[0];
        y -= share * f[1];
        z -= share * f[2];
      }
      out[3 * c] = x;
      out[3 * c + 1] = y;
      out[3 * c + 2] = z;
    }
  }

  std::vector<Index> offsets_;          // cell c: entries [offsets_[c], offsets_[c + 1])
  std::vector<Index> count_;            // index(): per thread and cell, counts then write positions
  std::vector<std::int32_t> particle_;  // the entry's particle
  std::vector<real> weight_;            // its weight w_pc
  const voidage::TransferWeights* source_ = nullptr;
  Index particles_ = 0;
  std::size_t entries_ = 0;
};

}  // namespace fluidbed::coupling
