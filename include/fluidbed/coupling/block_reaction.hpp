// The drag reaction summed block by block, inside the force pass:
//   cell_force_density(:, c) -= sum_p (w_pc / V_cell) f_drag(:, p).
// The particles are cut into blocks of a fixed count (the same for any thread count). Each block
// sums its particles' reaction, in particle order, into a buffer of its own that spans the cells
// its weights touch; the buffers are then added to the cells block by block, in block order. So
// every sum, and the result, is the same bit for bit for any thread count, and the reaction is
// made while the force pass has the particle's drag in registers: no per-particle drag is stored
// and read back, and no cell-major index is built (coupling/interphase_forces.hpp).
// The DEM keeps its particles sorted by cell with y slowest (search/cell_grid.hpp), so a block's
// cells are a few rows of the grid and its buffer stays in the first-level cache. Particles in
// any order give the same sums; blocks are then made larger, so that the buffers stay within a
// few copies of the cell array (plan()).
// Used by coupling/interphase_forces.hpp; tested in tests/unit/coupling/interphase_forces_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <algorithm>
#include <vector>

namespace fluidbed::coupling {

class BlockReaction {
 public:
  // Particles per block when the blocks' cell ranges are narrow (sorted particles): about 1/200
  // of case 1's bed, a row or two of its cells.
  static constexpr Index smallest_block = 512;
  // The buffers' total length is kept within this many copies of the cells (doubling the block
  // size while it is not), which bounds the memory and the serial final sum.
  static constexpr Index buffer_cell_copies = 4;

  // The blocks and each one's cell range for `weights` over `cells` cells; `threads` scan the
  // ranges. Depends only on the weights, never on the thread count.
  void plan(const voidage::TransferWeights& weights, Index cells, int threads = 1) {
    const Index n = weights.particle_count();
    const voidage::WeightIndex* offset = weights.offsets.data();
    const voidage::WeightIndex* cell = weights.cells.data();
    block_ = smallest_block;
    for (;;) {
      const Index blocks = n == 0 ? 0 : (n + block_ - 1) / block_;
      low_.assign(static_cast<std::size_t>(blocks), 0);
      base_.assign(static_cast<std::size_t>(blocks) + 1, 0);
      const Index team = threads > 1 && blocks > 1 ? threads : 1;
      (void)team;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(static_cast<int>(team)) if (team > 1)
#endif
      for (Index b = 0; b < blocks; ++b) {
        const Index p0 = b * block_, p1 = std::min(n, p0 + block_);
        Index lo = cells, hi = -1;
        for (Index k = offset[p0]; k < offset[p1]; ++k) {
          lo = std::min(lo, Index(cell[k]));
          hi = std::max(hi, Index(cell[k]));
        }
        if (hi < lo) lo = hi = 0;  // no entries: an empty range
        else ++hi;
        low_[static_cast<std::size_t>(b)] = lo;
        base_[static_cast<std::size_t>(b) + 1] = 3 * (hi - lo);
      }
      for (Index b = 0; b < blocks; ++b) base_[static_cast<std::size_t>(b) + 1] += base_[static_cast<std::size_t>(b)];
      if (base_.back() <= 3 * buffer_cell_copies * std::max<Index>(cells, 1) || block_ >= n) break;
      block_ *= 2;
    }
    buffer_.assign(static_cast<std::size_t>(base_.back()), 0.0);
    source_ = &weights;
    particles_ = n;
    entries_ = weights.cells.size();
    cells_ = cells;
  }
  // Whether the plan was made from these weights (same object and sizes, not forgotten since):
  // whoever changes the weights in place calls forget() or plan() (InterphaseForces).
  bool plans(const voidage::TransferWeights& weights, Index cells) const {
    return source_ == &weights && particles_ == weights.particle_count() && entries_ == weights.cells.size() &&
           cells_ == cells;
  }
  void forget() { source_ = nullptr; }

  Index block_size() const { return block_; }
  Index blocks() const { return static_cast<Index>(low_.size()); }
  Index begin(Index b) const { return b * block_; }
  Index end(Index b) const { return std::min(particles_, (b + 1) * block_); }
  // Block b's first cell and its zeroed buffer: 3 sums per cell from that cell on.
  Index low_cell(Index b) const { return low_[static_cast<std::size_t>(b)]; }
  real* zeroed_buffer(Index b) const {
    real* out = buffer_.data() + base_[static_cast<std::size_t>(b)];
    std::fill(out, buffer_.data() + base_[static_cast<std::size_t>(b) + 1], 0.0);
    return out;
  }
  // Adds every block's buffer to `out` (3 x cells), block by block.
  void add_to(real* out) const {
    for (Index b = 0; b < blocks(); ++b) {
      const real* from = buffer_.data() + base_[static_cast<std::size_t>(b)];
      real* to = out + 3 * low_[static_cast<std::size_t>(b)];
      const Index count = base_[static_cast<std::size_t>(b) + 1] - base_[static_cast<std::size_t>(b)];
      for (Index i = 0; i < count; ++i) to[i] += from[i];
    }
  }

 private:
  Index block_ = smallest_block;
  std::vector<Index> low_, base_;    // per block: first cell; offset of its buffer in buffer_
  mutable std::vector<real> buffer_;  // the blocks' sums (written by the force pass)
  const voidage::TransferWeights* source_ = nullptr;
  Index particles_ = 0, cells_ = 0;
  std::size_t entries_ = 0;
};

}  // namespace fluidbed::coupling
