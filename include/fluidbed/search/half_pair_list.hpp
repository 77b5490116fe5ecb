// The cell-grid broad phase shared by VerletList and LinkedCells: a half list of candidate pairs
// (|minimum_image(x_j - x_i)| < r_i + r_j + skin, each unordered pair once) in CSR form,
// built from a stable counting sort of the particles into cells of width >= 2 r_max + skin.
// Tested against brute_force_pairs in tests/unit/search/verlet_list_test.cpp and
// tests/unit/search/linked_cells_test.cpp.
//
// Determinism: the list (offsets and the order of neighbours) depends only on the positions,
// radii, domain, skin and stencil, never on the number of OpenMP threads: each particle's
// neighbours are found by that particle alone, in a fixed cell order, and per-thread pieces of
// contiguous particle ranges are joined in particle order. With the half stencil a pair is
// listed under the particle in the cell of smaller index (the smaller index within one cell);
// with the full stencil under the smaller particle index. Neighbours of one particle come in
// cell order, and by increasing index within a cell.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/search/cell_grid.hpp>
#include <fluidbed/search/domain.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fluidbed::search {

// Which neighbour cells a particle scans. half: its own cell (later particles only) and the
// neighbour cells of larger index (13 in the interior); full: all 27 cells, keeping j > i.
// Both give the same set of pairs; they differ in which particle of a pair lists it and in speed
// (bench/micro/contact_search.cpp).
enum class Stencil { half, full };

struct PairSearchParams {
  real skin = 0.0;                 // [m] extra cutoff beyond r_i + r_j
  Stencil stencil = Stencil::half;
  int max_threads = 0;             // OpenMP threads for a build; 0: omp_get_max_threads()
  Index parallel_threshold = 20000;  // fewer particles than this: one thread

  void validate() const {
    require_non_negative("skin", skin);
    require_non_negative("max_threads", max_threads);
    require_non_negative("parallel_threshold", static_cast<double>(parallel_threshold));
  }
};

namespace detail {

inline int search_threads(const PairSearchParams& params, Index n) {
#ifdef _OPENMP
  if (n < params.parallel_threshold) return 1;
  return params.max_threads > 0 ? params.max_threads : omp_get_max_threads();
#else
  (void)params;
  (void)n;
  return 1;
#endif
}

// Checks the inputs of a build and returns the largest radius.
inline real check_search_input(const Matrix3X& position, const ArrayX& radius, const Domain& domain) {
  domain.validate();
  const Index n = position.cols();
  if (radius.size() != n)
    throw InvalidParameter("radius.size()", static_cast<double>(radius.size()),
                           "equal to position.cols() = " + std::to_string(n));
  if (n >= std::numeric_limits<std::int32_t>::max())
    throw InvalidParameter("particle count", static_cast<double>(n), "below 2^31 - 1 (32-bit neighbour indices)");
  real r_max = 0.0;
  for (Index i = 0; i < n; ++i) {
    const real r = radius(i);
    if (!(r > 0.0) || !std::isfinite(r)) throw InvalidParameter("radius(" + std::to_string(i) + ")", r, "(0, inf)");
    r_max = std::max(r_max, r);
  }
  for (int a = 0; a < 3; ++a) {
    // Thinner than two diameters, a pair could touch through two images at once, which one
    // half-list entry per pair cannot express.
    if (domain.periodic[static_cast<std::size_t>(a)] && n > 0 && domain.length()(a) < 4.0 * r_max)
      throw InvalidParameter("domain length on periodic axis " + std::to_string(a), domain.length()(a),
                             "[4 r_max = " + std::to_string(4.0 * r_max) + ", inf)");
  }
  return r_max;
}

}  // namespace detail

class HalfPairList {
 public:
  void build(const Matrix3X& position, const ArrayX& radius, const Domain& domain, const PairSearchParams& params) {
    params.validate();
    const real r_max = detail::check_search_input(position, radius, domain);
    const Index n = position.cols();
    skin_ = params.skin;
    const real cutoff = n > 0 ? 2.0 * r_max + params.skin : 1.0;
    prepare_grid(domain, cutoff, n);
    const int threads = detail::search_threads(params, n);
    bin_particles(position, threads);
    fill_sorted(position, radius, threads);

    offsets_.assign(static_cast<std::size_t>(n + 1), 0);
    const bool periodic = domain.any_periodic();
    const bool half = params.stencil == Stencil::half;
#ifdef _OPENMP
#pragma omp parallel num_threads(threads) if (threads > 1)
#endif
    {
      int team = 1;
      int t = 0;
#ifdef _OPENMP
      team = omp_get_num_threads();
      t = omp_get_thread_num();
#pragma omp single
#endif
      {
        if (buffers_.size() < static_cast<std::size_t>(team)) buffers_.resize(static_cast<std::size_t>(team));
        chunk_begin_.assign(static_cast<std::size_t>(team + 1), 0);
        for (int q = 0; q <= team; ++q) chunk_begin_[static_cast<std::size_t>(q)] = n * q / team;
      }
      const Index i0 = chunk_begin_[static_cast<std::size_t>(t)];
      const Index i1 = chunk_begin_[static_cast<std::size_t>(t + 1)];
      IndexBuffer& out = buffers_[static_cast<std::size_t>(t)];
      out.size = 0;
      if (periodic && half) scan<true, true>(i0, i1, out);
      else if (periodic) scan<true, false>(i0, i1, out);
      else if (half) scan<false, true>(i0, i1, out);
      else scan<false, false>(i0, i1, out);
#ifdef _OPENMP
#pragma omp barrier
#pragma omp single
#endif
      {
        for (Index i = 0; i < n; ++i)
          offsets_[static_cast<std::size_t>(i + 1)] += offsets_[static_cast<std::size_t>(i)];
        chunks_ = team;
        neighbors_.resize(static_cast<std::size_t>(offsets_[static_cast<std::size_t>(n)]));
      }
      if (out.size > 0)
        std::memcpy(neighbors_.data() + offsets_[static_cast<std::size_t>(i0)], out.data.get(),
                    out.size * sizeof(std::int32_t));
    }
  }

  // new_to_old order of the particles sorted by the cell they would occupy in a build with this
  // params (stable: within a cell, by increasing index).
  std::vector<Index> cell_order(const Matrix3X& position, const ArrayX& radius, const Domain& domain,
                                const PairSearchParams& params) const {
    params.validate();
    const real r_max = detail::check_search_input(position, radius, domain);
    const Index n = position.cols();
    const CellGrid grid(domain, n > 0 ? 2.0 * r_max + params.skin : 1.0, max_cells(n));
    CellBins bins;
    bins.cell.resize(static_cast<std::size_t>(n));
    for (Index i = 0; i < n; ++i) {
      require_finite_position(position, i);
      bins.cell[static_cast<std::size_t>(i)] = grid.cell_of(position(0, i), position(1, i), position(2, i));
    }
    bins.sort(grid.cell_count());
    return std::vector<Index>(bins.particle_of.begin(), bins.particle_of.end());
  }

  const std::vector<Index>& offsets() const { return offsets_; }
  const std::vector<std::int32_t>& neighbors() const { return neighbors_; }
  Index pair_count() const { return offsets_.empty() ? 0 : offsets_.back(); }
  const CellGrid& grid() const { return grid_; }
  const CellBins& bins() const { return bins_; }
  int chunks_last_build() const { return chunks_; }

  std::size_t memory_bytes() const {
    std::size_t bytes = bins_.memory_bytes() + sizeof(Index) * (offsets_.capacity() + chunk_begin_.capacity()) +
                        sizeof(std::int32_t) * neighbors_.capacity() + sizeof(SortedParticle) * sorted_.capacity();
    for (const auto& b : buffers_) bytes += sizeof(std::int32_t) * b.capacity;
    return bytes;
  }

  // Frees what only a build uses (the cell bins, the cell-sorted copy of the particles and the
  // per-thread scan buffers, about 67 B per particle at 4.5 candidates per particle); the
  // list itself (offsets, neighbours) stays. The next build allocates them again. VerletList
  // calls it after each build, since it rebuilds rarely (docs/performance.md, memory).
  void release_scratch() {
    bins_ = CellBins{};
    std::vector<SortedParticle>().swap(sorted_);
    std::vector<IndexBuffer>().swap(buffers_);
  }

  // Cells at most a few per particle: a huge sparse box gets wider cells, not a huge grid.
  static Index max_cells(Index n) { return 4 * n + 4096; }

 private:
  struct SortedParticle {
    real x, y, z, radius;
  };

  // A growable buffer of neighbour indices left uninitialised (it is always written before it is
  // read), one per thread. A cache line each: the threads' buffers sat in one line, and the scan
  // updated `size` after every run of cells, so two threads' builds were slower than one's
  // (docs/performance.md, "Session 9"); the scan now also keeps the count in a local.
  struct alignas(64) IndexBuffer {
    std::unique_ptr<std::int32_t[]> data;
    std::size_t size = 0;
    std::size_t capacity = 0;
    // Room for `extra` more entries after the first `used`; returns where the next one goes.
    std::int32_t* reserve(std::size_t used, std::size_t extra) {
      if (used + extra > capacity) {
        const std::size_t grown = std::max({2 * capacity, used + extra, std::size_t{4096}});
        std::unique_ptr<std::int32_t[]> bigger(new std::int32_t[grown]);
        if (used > 0) std::memcpy(bigger.get(), data.get(), used * sizeof(std::int32_t));
        data = std::move(bigger);
        capacity = grown;
      }
      return data.get() + used;
    }
  };

  static void require_finite_position(const Matrix3X& position, Index i) {
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(position(a, i)))
        throw InvalidParameter("position(" + std::to_string(a) + ", " + std::to_string(i) + ")", position(a, i),
                               "a finite number");
  }

  void prepare_grid(const Domain& domain, real cutoff, Index n) {
    const Index limit = max_cells(n);
    if (!grid_ready_ || grid_.domain() != domain || grid_.cutoff() != cutoff || grid_limit_ != limit) {
      grid_ = CellGrid(domain, cutoff, limit);
      grid_limit_ = limit;
      grid_ready_ = true;
    }
    for (int a = 0; a < 3; ++a) {
      const bool p = domain.periodic[static_cast<std::size_t>(a)];
      period_[a] = p ? domain.length()(a) : 0.0;
      half_period_[a] = p ? 0.5 * domain.length()(a) : std::numeric_limits<real>::infinity();
    }
  }

  void bin_particles(const Matrix3X& position, int threads) {
    const Index n = position.cols();
    bins_.cell.resize(static_cast<std::size_t>(n));
    Index bad = n;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1) reduction(min : bad)
#else
    (void)threads;
#endif
    for (Index i = 0; i < n; ++i) {
      const real x = position(0, i), y = position(1, i), z = position(2, i);
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) bins_.cell[static_cast<std::size_t>(i)] = grid_.cell_of(x, y, z);
      else {
        bins_.cell[static_cast<std::size_t>(i)] = 0;
        bad = std::min(bad, i);
      }
    }
    if (bad < n) require_finite_position(position, bad);
    bins_.sort(grid_.cell_count());
  }

  // Positions and radii in cell order, wrapped into the box on periodic axes so that a
  // displacement needs at most one period added or removed.
  void fill_sorted(const Matrix3X& position, const ArrayX& radius, int threads) {
    const Index n = position.cols();
    sorted_.resize(static_cast<std::size_t>(n));
    const Domain& domain = grid_.domain();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#else
    (void)threads;
#endif
    for (Index k = 0; k < n; ++k) {
      const Index i = bins_.particle_of[static_cast<std::size_t>(k)];
      real c[3] = {position(0, i), position(1, i), position(2, i)};
      for (int a = 0; a < 3; ++a)
        if (domain.periodic[static_cast<std::size_t>(a)] && !(c[a] >= domain.lower(a) && c[a] < domain.upper(a)))
          c[a] = domain.wrap_coordinate(c[a], a);
      sorted_[static_cast<std::size_t>(k)] = SortedParticle{c[0], c[1], c[2], radius(i)};
    }
  }

  template <bool Periodic>
  real image(real d, int a) const {
    if constexpr (Periodic) {
      d -= d > half_period_[a] ? period_[a] : 0.0;
      d += d < -half_period_[a] ? period_[a] : 0.0;
    } else {
      (void)a;
    }
    return d;
  }

  // Neighbours of particles [i0, i1) appended to out; offsets_[i + 1] receives each count.
  // The neighbour cells of a row along the fastest axis are contiguous in the sorted arrays, so
  // each particle scans at most 9 rows x 2 runs of cells rather than 27 separate cells. Half:
  // rows of larger index whole, its own row from the particle after it (cells of larger index
  // only), so each unordered cell pair is scanned once. Full: everything, keeping j > i.
  template <bool Periodic, bool Half>
  void scan(Index i0, Index i1, IndexBuffer& out) {
    const std::int32_t* cell_start = bins_.cell_start.data();
    const std::int32_t* particle_of = bins_.particle_of.data();
    const SortedParticle* sorted = sorted_.data();
    const real skin = skin_;
    const auto& order = grid_.axis_order();
    const int mid_axis = order[1], slow_axis = order[2];
    const std::int32_t fast_count = grid_.counts()[static_cast<std::size_t>(order[0])];
    const std::int32_t mid_count = grid_.counts()[static_cast<std::size_t>(mid_axis)];
    const std::int32_t mid_stride = grid_.strides()[static_cast<std::size_t>(mid_axis)];
    const std::int32_t slow_stride = grid_.strides()[static_cast<std::size_t>(slow_axis)];
    std::size_t used = out.size;
    for (Index i = i0; i < i1; ++i) {
      const std::int32_t k = bins_.rank[static_cast<std::size_t>(i)];
      const std::int32_t own = bins_.cell[static_cast<std::size_t>(i)];
      const std::int32_t own_fast = own % fast_count;
      const std::int32_t own_row = own - own_fast;
      const std::int32_t rest = own / fast_count;
      const int* mids;
      const int* slows;
      const int* runs;
      const int mid_n = grid_.neighbour_coordinates(rest % mid_count, mid_axis, mids);
      const int slow_n = grid_.neighbour_coordinates(rest / mid_count, slow_axis, slows);
      const int run_n = grid_.fast_runs(own_fast, runs);
      const SortedParticle p = sorted[k];
      const real reach = p.radius + skin;
      const std::size_t before = used;
      for (int s = 0; s < slow_n; ++s) {
        for (int m = 0; m < mid_n; ++m) {
          const std::int32_t row = slows[s] * slow_stride + mids[m] * mid_stride;
          if (Half && row < own_row) continue;
          for (int q = 0; q < run_n; ++q) {
            const std::int32_t lo = runs[2 * q], hi = runs[2 * q + 1];
            std::int32_t begin = cell_start[row + lo];
            const std::int32_t end = cell_start[row + hi + 1];
            if (Half && row == own_row) {
              if (hi < own_fast) continue;     // cells of smaller index: they list the pair
              if (lo <= own_fast) begin = k + 1;  // own cell after this particle, then larger cells
            }
            if (begin >= end) continue;
            std::int32_t* dst = out.reserve(used, static_cast<std::size_t>(end - begin));
            std::size_t written = 0;
            for (std::int32_t b = begin; b < end; ++b) {
              const SortedParticle& o = sorted[b];
              const real dx = image<Periodic>(o.x - p.x, 0);
              const real dy = image<Periodic>(o.y - p.y, 1);
              const real dz = image<Periodic>(o.z - p.z, 2);
              const real cut = reach + o.radius;
              const std::int32_t j = particle_of[b];
              // Branch-free append: the store always happens, the count only for a candidate.
              dst[written] = j;
              const bool candidate = dx * dx + dy * dy + dz * dz < cut * cut;
              written += Half ? candidate : (candidate && j > i);
            }
            used += written;
          }
        }
      }
      offsets_[static_cast<std::size_t>(i + 1)] = static_cast<Index>(used - before);
    }
    out.size = used;
  }

  CellGrid grid_;
  bool grid_ready_ = false;
  Index grid_limit_ = 0;
  real skin_ = 0.0;
  real period_[3] = {0, 0, 0};
  real half_period_[3] = {0, 0, 0};
  CellBins bins_;
  std::vector<SortedParticle> sorted_;
  std::vector<Index> offsets_;
  std::vector<std::int32_t> neighbors_;
  std::vector<IndexBuffer> buffers_;
  std::vector<Index> chunk_begin_;
  int chunks_ = 1;
};

}  // namespace fluidbed::search
