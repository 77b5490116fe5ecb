// How DemEngine's threaded pair loop cuts the rows of a half pair list (row i: the candidates
// listed under particle i) so that no two threads add into the same particle's force, with no
// atomics and no per-thread force buffers:
// - the rows are cut into `chunks` contiguous chunks of about equal work: rows + candidates +
//   contact_weight x contacts, when the caller counts each row's contacts (a contact costs the
//   contact law and the sums on top of the candidate test: about 3 candidates' worth in the
//   engine's profile, docs/performance.md "Session 9"; without that term the chunk holding the
//   bed's compressed bottom took 24 % longer than the one holding its surface);
// - chunk t's interior rows [inner_begin[t], inner_end[t]) write only to particles of the chunk
//   itself, so the threads run their interiors at once, straight into the shared arrays;
// - the rows left between two interiors (a seam: rows whose pairs cross a chunk boundary) run
//   afterwards. With cell-sorted particles a seam is a layer of cells, a few hundred rows of
//   10^5, and the seams of different boundaries touch disjoint windows, so they too run at once.
// Each particle's sum has one fixed order for a given chunk count, whichever thread runs what
// (DemEngine gives each thread a run of consecutive chunks, Params::chunks_per_thread).
// Tested in tests/unit/scene/chunk_partition_test.cpp; used by scene/dem_engine.hpp.
#pragma once

#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace fluidbed::scene {

struct ChunkPartition {
  // Rows [first, last) around one chunk boundary; their pairs write to particles [lo, hi).
  struct Seam {
    Index first = 0, last = 0, lo = 0, hi = 0;
  };
  std::vector<Index> begin{0, 0};  // chunk t: rows [begin[t], begin[t + 1])
  std::vector<Index> inner_begin{0}, inner_end{0};
  std::vector<Seam> seams;         // seams[t]: between chunks t and t + 1
  bool seams_disjoint = true;      // no two seams write the same particle: they may run at once

  int chunks() const { return static_cast<int>(begin.size()) - 1; }
  Index seam_rows() const {
    Index rows = 0;
    for (const Seam& s : seams) rows += s.last - s.first;
    return rows;
  }

  static constexpr Index contact_weight = 3;  // a contact's work, in candidates

  // `offsets` (n + 1 entries) and `neighbors`: the half list's rows; `chunk_total` >= 1;
  // `row_contacts`: null, or each row's candidates in contact now (n entries).
  void build(const std::vector<Index>& offsets, const std::vector<std::int32_t>& neighbors, Index n, int chunk_total,
             const std::int32_t* row_contacts = nullptr) {
    chunk_total = std::max(1, chunk_total);
    begin.assign(static_cast<std::size_t>(chunk_total + 1), n);
    begin[0] = 0;
    // Work before row i: i + offsets[i] + contact_weight x (contacts of the rows before i).
    Index contacts_total = 0;
    if (row_contacts && chunk_total > 1)
      for (Index r = 0; r < n; ++r) contacts_total += row_contacts[r];
    const Index work = offsets[static_cast<std::size_t>(n)] + n + contact_weight * contacts_total;
    Index i = 0, contacts_before = 0;
    for (int t = 1; t < chunk_total; ++t) {
      const Index target = work * t / chunk_total;
      while (i < n && offsets[static_cast<std::size_t>(i)] + i + contact_weight * contacts_before < target) {
        if (row_contacts) contacts_before += row_contacts[i];
        ++i;
      }
      begin[static_cast<std::size_t>(t)] = i;
    }
    // Rows that write below or above their chunk (a particle's row also writes itself), found
    // on the flat neighbour array in blocks whose test vectorises: a settled, sorted bed has
    // almost no such rows, so every row of a chunk is tested (1 ms at 107,800 particles as a
    // row-by-row search; docs/performance.md, "Session 9").
    const std::int32_t* nb = neighbors.data();
    auto row_of = [&](Index k) {  // the row holding candidate k
      return static_cast<Index>(std::upper_bound(offsets.begin(), offsets.begin() + n + 1, k) - offsets.begin()) - 1;
    };
    constexpr Index stride = 256;
    // The last row in [r0, r1) with a candidate below `bound`, or -1.
    auto last_row_below = [&](Index r0, Index r1, Index bound) {
      const Index k0 = offsets[static_cast<std::size_t>(r0)];
      for (Index k = offsets[static_cast<std::size_t>(r1)]; k > k0;) {
        const Index lo = std::max(k0, k - stride);
        int any = 0;
        for (Index q = lo; q < k; ++q) any |= nb[q] < bound;
        if (any)
          for (Index q = k - 1; q >= lo; --q)
            if (nb[q] < bound) return row_of(q);
        k = lo;
      }
      return Index(-1);
    };
    // The first row in [r0, r1) with a candidate at or above `bound`, or r1.
    auto first_row_above = [&](Index r0, Index r1, Index bound) {
      const Index k1 = offsets[static_cast<std::size_t>(r1)];
      for (Index k = offsets[static_cast<std::size_t>(r0)]; k < k1;) {
        const Index hi = std::min(k1, k + stride);
        int any = 0;
        for (Index q = k; q < hi; ++q) any |= nb[q] >= bound;
        if (any)
          for (Index q = k; q < hi; ++q)
            if (nb[q] >= bound) return row_of(q);
        k = hi;
      }
      return r1;
    };
    inner_begin.assign(static_cast<std::size_t>(chunk_total), 0);
    inner_end.assign(static_cast<std::size_t>(chunk_total), n);
    for (int t = 0; t < chunk_total; ++t) {
      const Index b0 = begin[static_cast<std::size_t>(t)], b1 = begin[static_cast<std::size_t>(t + 1)];
      // The interior starts after the chunk's last row that writes below it ...
      Index a = b0;
      if (t > 0 && b1 > b0) a = std::max(b0, last_row_below(b0, b1, b0) + 1);
      // ... and ends at its first row after that which writes above it.
      Index z = b1;
      if (t + 1 < chunk_total && b1 > a) z = first_row_above(a, b1, b1);
      inner_begin[static_cast<std::size_t>(t)] = a;
      inner_end[static_cast<std::size_t>(t)] = std::max(a, z);
    }
    seams.assign(static_cast<std::size_t>(chunk_total - 1), Seam{});
    seams_disjoint = true;
    Index written = 0;  // end of the highest window so far
    for (int t = 0; t + 1 < chunk_total; ++t) {
      Seam& s = seams[static_cast<std::size_t>(t)];
      s.first = inner_end[static_cast<std::size_t>(t)];
      s.last = inner_begin[static_cast<std::size_t>(t + 1)];
      s.lo = s.first;
      s.hi = s.last;
      for (Index k = offsets[static_cast<std::size_t>(s.first)]; k < offsets[static_cast<std::size_t>(s.last)]; ++k) {
        const Index j = neighbors[static_cast<std::size_t>(k)];
        s.lo = std::min(s.lo, j);
        s.hi = std::max(s.hi, j + 1);
      }
      if (s.first == s.last) continue;
      if (s.lo < written) seams_disjoint = false;
      written = std::max(written, s.hi);
    }
  }
};

}  // namespace fluidbed::scene
