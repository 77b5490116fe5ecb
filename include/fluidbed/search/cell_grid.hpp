// A uniform grid of cells over a Domain, each cell at least `cutoff` wide, with the cell of a
// point (clamped on bounded axes, wrapped on periodic ones), the distinct neighbour cells of a
// cell, and a stable counting sort of particles into cells (Cabana-style linked cells).
// Tested in tests/unit/search/cell_grid_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/search/domain.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace fluidbed::search {

class CellGrid {
 public:
  // Rounding in the cell of a point must never put two points closer than the cutoff two cells
  // apart, so every cell is a relative 1e-9 wider than the cutoff.
  static constexpr real width_margin = 1e-9;

  CellGrid() = default;

  // Cells at least `cutoff` wide; if that gives more than max_cells cells (a huge, sparse box)
  // the cells are widened until it does not, which keeps the search correct, only slower.
  CellGrid(const Domain& domain, real cutoff, Index max_cells) : domain_(domain), cutoff_(cutoff) {
    domain.validate();
    require_positive("cell grid cutoff", cutoff);
    require_positive("cell grid max_cells", static_cast<double>(max_cells));
    const Vec3 length = domain.length();
    real width = cutoff * (1.0 + width_margin);
    for (int attempt = 0;; ++attempt) {
      double total = 1.0;
      for (int a = 0; a < 3; ++a) {
        // Capped before the cast; a grid that large is widened below anyway.
        const double n = std::max(1.0, std::min(std::floor(length(a) / width), 1.0e9));
        counts_[static_cast<std::size_t>(a)] = static_cast<int>(n);
        total *= n;
      }
      if (total <= static_cast<double>(max_cells)) break;
      width *= std::max(1.01, std::cbrt(total / static_cast<double>(max_cells)));
      if (attempt > 10000) throw InvalidParameter("cell grid max_cells", static_cast<double>(max_cells), "larger");
    }
    for (int a = 0; a < 3; ++a) {
      size_(a) = length(a) / counts_[static_cast<std::size_t>(a)];
      inverse_size_(a) = counts_[static_cast<std::size_t>(a)] / length(a);
    }
    // The axis with the most cells varies slowest, so a sweep over the cells in index order
    // keeps the neighbouring slabs (the product of the two smaller counts) in cache.
    std::array<int, 3> order{0, 1, 2};  // fastest to slowest
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return counts_[a] > counts_[b]; });
    order = {order[1], order[2], order[0]};
    axis_order_ = order;
    Index stride = 1;
    for (int a : order) {
      strides_[static_cast<std::size_t>(a)] = static_cast<std::int32_t>(stride);
      stride *= counts_[static_cast<std::size_t>(a)];
    }
    build_neighbour_tables();
  }

  const Domain& domain() const { return domain_; }
  real cutoff() const { return cutoff_; }
  const std::array<int, 3>& counts() const { return counts_; }
  const std::array<std::int32_t, 3>& strides() const { return strides_; }
  // Axes from the fastest varying (stride 1) to the slowest.
  const std::array<int, 3>& axis_order() const { return axis_order_; }
  const Vec3& cell_size() const { return size_; }
  Index cell_count() const {
    return static_cast<Index>(counts_[0]) * counts_[1] * counts_[2];
  }

  // Cell coordinate of x along axis a. Bounded axes clamp (a particle overlapping a wall, or
  // outside the box, sits in the boundary cell: distances only grow, so no pair is lost);
  // periodic axes wrap. x must be finite.
  int coordinate(real x, int a) const {
    const int n = counts_[static_cast<std::size_t>(a)];
    const real scaled = std::floor((x - domain_.lower(a)) * inverse_size_(a));
    if (domain_.periodic[static_cast<std::size_t>(a)]) {
      if (scaled >= 0.0 && scaled < n) return static_cast<int>(scaled);
      const real wrapped = scaled - n * std::floor(scaled / n);
      const int c = static_cast<int>(wrapped);
      return c >= n ? 0 : c;
    }
    if (scaled <= 0.0) return 0;
    if (scaled >= n - 1) return n - 1;
    return static_cast<int>(scaled);
  }

  std::int32_t cell_of(real x, real y, real z) const {
    return coordinate(x, 0) * strides_[0] + coordinate(y, 1) * strides_[1] + coordinate(z, 2) * strides_[2];
  }

  // Coordinate of cell `cell` along axis a.
  int coordinate_of_cell(std::int32_t cell, int a) const {
    return (cell / strides_[static_cast<std::size_t>(a)]) % counts_[static_cast<std::size_t>(a)];
  }

  // The distinct cell coordinates within one step of c along axis a (c itself included), in a
  // fixed order; 1 to 3 of them. With one or two cells on a periodic axis the
  // steps -1 and +1 reach the same cell, which is listed once, so no pair is found twice.
  int neighbour_coordinates(int c, int a, const int*& out) const {
    const auto& table = neighbour_table_[static_cast<std::size_t>(a)];
    out = &table[static_cast<std::size_t>(3 * c)];
    return neighbour_count_[static_cast<std::size_t>(a)][static_cast<std::size_t>(c)];
  }

  // The neighbour coordinates along the fastest axis as runs of consecutive coordinates, each
  // [lo, hi] a contiguous block of cells (and of sorted particles): 1 or 2 runs (2 where a
  // periodic axis wraps), written as lo0, hi0, lo1, hi1.
  int fast_runs(int c, const int*& out) const {
    out = &fast_runs_[static_cast<std::size_t>(4 * c)];
    return fast_run_count_[static_cast<std::size_t>(c)];
  }

  // The distinct neighbour cells of `cell` (itself included), at most 27, in a fixed order.
  int neighbour_cells(std::int32_t cell, std::int32_t* out) const {
    const int* nx;
    const int* ny;
    const int* nz;
    const int kx = neighbour_coordinates(coordinate_of_cell(cell, 0), 0, nx);
    const int ky = neighbour_coordinates(coordinate_of_cell(cell, 1), 1, ny);
    const int kz = neighbour_coordinates(coordinate_of_cell(cell, 2), 2, nz);
    int count = 0;
    for (int a = 0; a < kx; ++a)
      for (int b = 0; b < ky; ++b)
        for (int c = 0; c < kz; ++c)
          out[count++] = nx[a] * strides_[0] + ny[b] * strides_[1] + nz[c] * strides_[2];
    return count;
  }

 private:
  void build_neighbour_tables() {
    for (int a = 0; a < 3; ++a) {
      const int n = counts_[static_cast<std::size_t>(a)];
      const bool periodic = domain_.periodic[static_cast<std::size_t>(a)];
      auto& table = neighbour_table_[static_cast<std::size_t>(a)];
      auto& count = neighbour_count_[static_cast<std::size_t>(a)];
      table.assign(static_cast<std::size_t>(3 * n), 0);
      count.assign(static_cast<std::size_t>(n), 0);
      for (int c = 0; c < n; ++c) {
        int k = 0;
        int* row = &table[static_cast<std::size_t>(3 * c)];
        for (int step = -1; step <= 1; ++step) {
          int m = c + step;
          if (periodic) m = (m + n) % n;
          else if (m < 0 || m >= n) continue;
          bool seen = false;
          for (int q = 0; q < k; ++q) seen = seen || row[q] == m;
          if (!seen) row[k++] = m;
        }
        count[static_cast<std::size_t>(c)] = k;
      }
    }
    const int fast = axis_order_[0];
    const int n = counts_[static_cast<std::size_t>(fast)];
    fast_runs_.assign(static_cast<std::size_t>(4 * n), 0);
    fast_run_count_.assign(static_cast<std::size_t>(n), 0);
    for (int c = 0; c < n; ++c) {
      const int* coords;
      const int k = neighbour_coordinates(c, fast, coords);
      int sorted[3] = {coords[0], k > 1 ? coords[1] : 0, k > 2 ? coords[2] : 0};
      for (int a = 1; a < k; ++a)  // insertion sort of at most 3
        for (int b = a; b > 0 && sorted[b - 1] > sorted[b]; --b) std::swap(sorted[b - 1], sorted[b]);
      int runs = 0;
      int* row = &fast_runs_[static_cast<std::size_t>(4 * c)];
      for (int q = 0; q < k; ++q) {
        if (runs > 0 && sorted[q] == row[2 * runs - 1] + 1) {
          row[2 * runs - 1] = sorted[q];
        } else {
          row[2 * runs] = sorted[q];
          row[2 * runs + 1] = sorted[q];
          ++runs;
        }
      }
      fast_run_count_[static_cast<std::size_t>(c)] = runs;
    }
  }

  Domain domain_;
  real cutoff_ = 0.0;
  std::array<int, 3> counts_{1, 1, 1};
  std::array<std::int32_t, 3> strides_{1, 1, 1};
  std::array<int, 3> axis_order_{0, 1, 2};
  Vec3 size_ = Vec3::Ones();
  Vec3 inverse_size_ = Vec3::Ones();
  std::array<std::vector<int>, 3> neighbour_table_;
  std::array<std::vector<int>, 3> neighbour_count_;
  std::vector<int> fast_runs_;
  std::vector<int> fast_run_count_;
};

// Particles sorted by cell with a stable counting sort: the particles of cell c are
// particle_of[cell_start[c] .. cell_start[c+1]), in increasing original index.
struct CellBins {
  std::vector<std::int32_t> cell;        // cell of each particle (original order)
  std::vector<std::int32_t> cell_start;  // size cell_count + 1
  std::vector<std::int32_t> particle_of;  // sorted position -> original index
  std::vector<std::int32_t> rank;         // original index -> sorted position

  // Fills `cell` (which must already hold each particle's cell) into the other three arrays.
  void sort(Index cell_count) {
    const auto n = static_cast<std::int32_t>(cell.size());
    cell_start.assign(static_cast<std::size_t>(cell_count + 1), 0);
    for (std::int32_t i = 0; i < n; ++i) ++cell_start[static_cast<std::size_t>(cell[static_cast<std::size_t>(i)]) + 1];
    for (Index c = 0; c < cell_count; ++c)
      cell_start[static_cast<std::size_t>(c + 1)] += cell_start[static_cast<std::size_t>(c)];
    particle_of.resize(static_cast<std::size_t>(n));
    rank.resize(static_cast<std::size_t>(n));
    // cell_start[c] serves as the insertion point of cell c, which leaves it at the start of
    // cell c + 1; shifting the array by one restores the starts.
    for (std::int32_t i = 0; i < n; ++i) {
      const std::int32_t slot = cell_start[static_cast<std::size_t>(cell[static_cast<std::size_t>(i)])]++;
      particle_of[static_cast<std::size_t>(slot)] = i;
      rank[static_cast<std::size_t>(i)] = slot;
    }
    for (Index c = cell_count; c > 0; --c)
      cell_start[static_cast<std::size_t>(c)] = cell_start[static_cast<std::size_t>(c - 1)];
    cell_start[0] = 0;
  }

  std::size_t memory_bytes() const {
    return sizeof(std::int32_t) * (cell.capacity() + cell_start.capacity() + particle_of.capacity() + rank.capacity());
  }
};

}  // namespace fluidbed::search
