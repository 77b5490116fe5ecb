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

#include <cstdint>
#include <vector>

namespace fluidbed::coupling {

class ReactionScatter {
 public:
  // Indexes `weights` (particle-major) by cell; `cells` is the grid's cell count.
  void index(const voidage::TransferWeights& weights, Index cells) {
    const Index n = weights.particle_count();
    if (n > 2147483647)
      throw InvalidParameter("ReactionScatter particle count", static_cast<double>(n), "below 2^31 (32-bit entries)");
    const std::size_t entries = weights.cells.size();
    offsets_.assign(static_cast<std::size_t>(cells + 1), 0);
    for (const Index c : weights.cells) ++offsets_[static_cast<std::size_t>(c + 1)];
    for (std::size_t c = 1; c < offsets_.size(); ++c) offsets_[c] += offsets_[c - 1];
    particle_.resize(entries);
    weight_.resize(entries);
    std::vector<Index> next(offsets_.begin(), offsets_.end() - 1);
    for (Index p = 0; p < n; ++p)  // in particle order, so each cell's entries are too
      for (Index k = weights.begin(p); k < weights.end(p); ++k) {
        const auto at = static_cast<std::size_t>(next[static_cast<std::size_t>(weights.cell(k))]++);
        particle_[at] = static_cast<std::int32_t>(p);
        weight_[at] = weights.weight(k);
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
  // 3 x N (column p: particle p), `out` 3 x cells.
  void scatter(const real* drag, real inv_cell_volume, real* out, int threads) const {
    const Index cells = static_cast<Index>(offsets_.size()) - 1;
    const Index* offset = offsets_.data();
    const std::int32_t* particle = particle_.data();
    const real* weight = weight_.data();
    (void)threads;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && cells >= 64)
#endif
    for (Index c = 0; c < cells; ++c) {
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

 private:
  std::vector<Index> offsets_;          // cell c: entries [offsets_[c], offsets_[c + 1])
  std::vector<std::int32_t> particle_;  // the entry's particle
  std::vector<real> weight_;            // its weight w_pc
  const voidage::TransferWeights* source_ = nullptr;
  Index particles_ = 0;
  std::size_t entries_ = 0;
};

}  // namespace fluidbed::coupling
