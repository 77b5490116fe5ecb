// HistorySnapshot: history keyed by particle ids survives a reorder and a new list layout.
#include <fluidbed/scene/contact_history.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

using fluidbed::Index;
using fluidbed::real;
using fluidbed::scene::HistorySnapshot;

TEST_CASE("history follows particle ids across a reorder and a rebuilt list", "[scene]") {
  // Old layout: particles at indices 0,1,2 have ids 10,11,12; pairs (0,1) and (1,2) with history.
  const std::vector<Index> ids_old{10, 11, 12};
  const std::vector<Index> offsets_old{0, 1, 2, 2};
  const std::vector<std::int32_t> neighbors_old{1, 2};
  const std::vector<real> history_old{1, 2, 3, 4, 5, 6};
  HistorySnapshot<3> snap;
  snap.capture(offsets_old, neighbors_old, history_old, ids_old);
  CHECK(snap.size() == 2);
  real out[3];
  // Pair (ids 11, 10) in the other order finds the history of (10, 11).
  snap.restore(11, 10, out);
  CHECK(out[0] == 1);
  CHECK(out[2] == 3);
  snap.restore(12, 11, out);
  CHECK(out[1] == 5);
  // A pair that never touched gets zeros.
  snap.restore(10, 12, out);
  CHECK(out[0] == 0);
  CHECK(out[1] == 0);
  CHECK(out[2] == 0);
}

TEST_CASE("zero history is not stored, and wall keys are not read as particles", "[scene]") {
  const std::vector<Index> ids{5, 7};
  const std::vector<Index> offsets{0, 2, 3};
  const std::vector<std::int32_t> walls{0, 3, 3};  // particle 5 near walls 0 and 3, particle 7 near wall 3
  const std::vector<real> history{0, 0, 0, 1, 1, 1, 2, 2, 2};
  HistorySnapshot<3> snap;
  snap.capture(offsets, walls, history, ids, false);
  CHECK(snap.size() == 2);  // the all-zero entry (5, wall 0) is dropped
  real out[3];
  snap.restore(5, 3, out, false);
  CHECK(out[0] == 1);
  snap.restore(7, 3, out, false);
  CHECK(out[0] == 2);
  snap.restore(3, 7, out, false);  // directed: (wall 3, particle 7) is not (7, wall 3) reversed
  CHECK(out[0] == 0);
}

TEST_CASE("a snapshot taken on 2 threads restores what one thread's does", "[scene]") {
  // The capture's fill has no branch on activity (inactive entries go to a per-thread spare
  // slot) and its passes are cut into thread ranges: every pair must come back with its own
  // values, the dropped (all-zero) ones as zeros, whatever the thread count. 3000 particles
  // with 0-6 candidates each, a third of them inactive, ids a permutation of the indices.
  const Index n = 3000;
  std::vector<Index> ids(static_cast<std::size_t>(n)), offsets{0};
  std::vector<std::int32_t> neighbors;
  std::vector<float> history;
  for (Index i = 0; i < n; ++i) ids[static_cast<std::size_t>(i)] = (7 * i + 3) % n;  // 7 and 3000 coprime
  for (Index i = 0; i < n; ++i) {
    for (Index c = 0; c < i % 7; ++c) {
      const Index j = (i + 1 + 13 * c) % n;
      neighbors.push_back(static_cast<std::int32_t>(j));
      const bool inactive = (i + c) % 3 == 0;
      for (int a = 0; a < 3; ++a) history.push_back(inactive ? 0.0f : static_cast<float>(i + 0.25 * c + 0.01 * a));
    }
    offsets.push_back(static_cast<Index>(neighbors.size()));
  }
  HistorySnapshot<3, float> one, two;
  one.capture(offsets, neighbors, history, ids, true, 1);
  two.capture(offsets, neighbors, history, ids, true, 2);
  REQUIRE(one.size() == two.size());
  Index active = 0, mismatches = 0;
  for (Index i = 0; i < n; ++i)
    for (Index k = offsets[static_cast<std::size_t>(i)]; k < offsets[static_cast<std::size_t>(i + 1)]; ++k) {
      const Index a = ids[static_cast<std::size_t>(i)], b = ids[static_cast<std::size_t>(neighbors[static_cast<std::size_t>(k)])];
      float x[3], y[3];
      one.restore(a, b, x);
      two.restore(b, a, y);  // either order
      for (int c = 0; c < 3; ++c) {
        const float expected = history[static_cast<std::size_t>(3 * k + c)];
        mismatches += (x[c] != expected) + (y[c] != expected);
      }
      active += history[static_cast<std::size_t>(3 * k)] != 0.0f;
    }
  CHECK(one.size() == active);
  CHECK(mismatches == 0);
}

TEST_CASE("a snapshot keyed by index restores by the capture-time indices", "[scene]") {
  // The engine's rebuild: capture keyed by index, reorder (new index e was old index order[e]),
  // restore with order[e]. The same histories as a capture keyed by ids, found in either order.
  const std::vector<Index> offsets{0, 2, 3, 3};
  const std::vector<std::int32_t> neighbors{1, 2, 2};  // pairs (0,1), (0,2), (1,2)
  const std::vector<real> history{1, 2, 3, 0, 0, 0, 7, 8, 9};
  HistorySnapshot<3> snap;
  snap.capture_by_index(offsets, neighbors, history, 3);
  CHECK(snap.size() == 2);  // (0,2) never touched
  const std::vector<Index> order{2, 0, 1};  // new 0 = old 2, new 1 = old 0, new 2 = old 1
  real out[3];
  snap.restore(order[2], order[1], out);  // new pair (2, 1) = old (1, 0)
  CHECK(out[0] == 1);
  CHECK(out[2] == 3);
  snap.restore(order[0], order[2], out);  // new pair (0, 2) = old (2, 1)
  CHECK(out[1] == 8);
  snap.restore(order[0], order[1], out);  // new pair (0, 1) = old (2, 0): no history
  CHECK(out[0] == 0);
  CHECK(out[2] == 0);
}
