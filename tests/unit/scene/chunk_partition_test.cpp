// ChunkPartition (scene/chunk_partition.hpp): the threaded pair loop's cut of a half list's rows
// into chunk interiors, which must write only inside their chunk, and seams, which take every
// other row. Checked on synthetic lists: local neighbours (a sorted bed), a few far ones (a
// particle that has wandered since the last sort), and neighbours anywhere (an unsorted bed).
#include <fluidbed/scene/chunk_partition.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

using fluidbed::Index;
using fluidbed::scene::ChunkPartition;

namespace {

struct HalfList {
  std::vector<Index> offsets{0};
  std::vector<std::int32_t> neighbors;
};

// n rows, ~4 candidates each at distance <= reach (either side); `far` of them anywhere.
HalfList synthetic_list(Index n, Index reach, double far, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Index> count(0, 8), near(-reach, reach), anywhere(0, n - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  HalfList list;
  for (Index i = 0; i < n; ++i) {
    for (Index c = count(rng); c > 0; --c) {
      const Index j = u(rng) < far ? anywhere(rng) : std::clamp<Index>(i + near(rng), 0, n - 1);
      if (j != i) list.neighbors.push_back(static_cast<std::int32_t>(j));
    }
    list.offsets.push_back(static_cast<Index>(list.neighbors.size()));
  }
  return list;
}

// Every row is in one interior or one seam, in row order; interior rows write only inside their
// chunk; seam rows only inside their seam's window; a disjoint flag means disjoint windows.
void check_partition(const ChunkPartition& p, const HalfList& list, Index n, int team) {
  REQUIRE(p.chunks() == team);
  REQUIRE(p.begin.front() == 0);
  REQUIRE(p.begin.back() == n);
  Index next = 0;
  for (int t = 0; t < team; ++t) {
    const Index b0 = p.begin[t], b1 = p.begin[t + 1];
    REQUIRE(p.inner_begin[t] == next);
    REQUIRE(p.inner_begin[t] <= p.inner_end[t]);
    for (Index i = p.inner_begin[t]; i < p.inner_end[t]; ++i) {
      INFO("chunk " << t << " interior row " << i);
      REQUIRE((i >= b0 && i < b1));
      for (Index k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
        REQUIRE((list.neighbors[k] >= b0 && list.neighbors[k] < b1));
    }
    next = p.inner_end[t];
    if (t + 1 < team) {
      const ChunkPartition::Seam& s = p.seams[t];
      REQUIRE(s.first == next);
      for (Index i = s.first; i < s.last; ++i) {
        REQUIRE((i >= s.lo && i < s.hi));
        for (Index k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
          REQUIRE((list.neighbors[k] >= s.lo && list.neighbors[k] < s.hi));
      }
      next = s.last;
    }
  }
  REQUIRE(next == n);
  if (p.seams_disjoint)
    for (std::size_t a = 0; a < p.seams.size(); ++a)
      for (std::size_t b = a + 1; b < p.seams.size(); ++b) {
        const auto &x = p.seams[a], &y = p.seams[b];
        if (x.first == x.last || y.first == y.last) continue;
        CHECK((x.hi <= y.lo || y.hi <= x.lo));
      }
}

}  // namespace

TEST_CASE("chunk partition of a sorted bed: thin seams that may run at once", "[scene][threads]") {
  const Index n = 20000, reach = 60;
  const HalfList list = synthetic_list(n, reach, 0.0, 3);
  for (int team : {1, 2, 3, 4}) {
    ChunkPartition p;
    p.build(list.offsets, list.neighbors, n, team);
    INFO("team " << team);
    check_partition(p, list, n, team);
    // A seam is at most the rows within `reach` of a boundary on either side.
    CHECK(p.seam_rows() <= Index(2 * reach * (team - 1)));
    CHECK(p.seams_disjoint);
    // The chunks share the work (candidates + rows) to within one row's worth.
    const double work = double(list.offsets[n] + n) / team;
    for (int t = 0; t < team; ++t) {
      const double w = double(list.offsets[p.begin[t + 1]] - list.offsets[p.begin[t]] + p.begin[t + 1] - p.begin[t]);
      CHECK(w == Approx(work).margin(10.0));
    }
  }
}

TEST_CASE("chunk partition with far neighbours: correct, with larger seams", "[scene][threads]") {
  const Index n = 6000;
  for (double far : {0.001, 0.05, 1.0}) {
    const HalfList list = synthetic_list(n, 40, far, 5);
    for (int team : {2, 3, 4}) {
      ChunkPartition p;
      p.build(list.offsets, list.neighbors, n, team);
      INFO("far " << far << ", team " << team);
      check_partition(p, list, n, team);
      if (far == 1.0) CHECK(p.seam_rows() > n / 2);  // unsorted: most rows cross a boundary
      if (far == 1.0 && team > 2) CHECK_FALSE(p.seams_disjoint);
    }
  }
}

TEST_CASE("chunk partition of an empty or tiny list", "[scene][threads]") {
  HalfList empty;
  ChunkPartition p;
  p.build(empty.offsets, empty.neighbors, 0, 2);
  check_partition(p, empty, 0, 2);
  const HalfList lonely = synthetic_list(3, 1, 0.0, 1);
  p.build(lonely.offsets, lonely.neighbors, 3, 4);
  check_partition(p, lonely, 3, 4);
}

TEST_CASE("chunk partition weighs each row's contacts", "[scene][threads]") {
  // Contacts only in the first third of the rows (a compressed bottom under a loose surface):
  // each counts contact_weight more, so the first chunk gets fewer rows.
  const Index n = 20000;
  const HalfList list = synthetic_list(n, 60, 0.0, 3);
  std::vector<std::int32_t> contacts(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n / 3; ++i)
    contacts[static_cast<std::size_t>(i)] = static_cast<std::int32_t>((list.offsets[i + 1] - list.offsets[i]) / 2);
  auto work = [&](Index r0, Index r1) {
    double w = double(list.offsets[r1] - list.offsets[r0] + r1 - r0);
    for (Index i = r0; i < r1; ++i) w += double(ChunkPartition::contact_weight * contacts[static_cast<std::size_t>(i)]);
    return w;
  };
  for (int team : {2, 3}) {
    ChunkPartition plain, weighed;
    plain.build(list.offsets, list.neighbors, n, team);
    weighed.build(list.offsets, list.neighbors, n, team, contacts.data());
    INFO("team " << team);
    check_partition(weighed, list, n, team);
    CHECK(weighed.begin[1] < plain.begin[1]);
    // Equal weighted work to within one row's worth (1 + 8 candidates + 3 x 4 contacts at most).
    const double share = work(0, n) / team;
    for (int t = 0; t < team; ++t) CHECK(work(weighed.begin[t], weighed.begin[t + 1]) == Approx(share).margin(25.0));
  }
  // No contacts: the unweighted cut.
  std::fill(contacts.begin(), contacts.end(), 0);
  ChunkPartition plain, weighed;
  plain.build(list.offsets, list.neighbors, n, 2);
  weighed.build(list.offsets, list.neighbors, n, 2, contacts.data());
  CHECK(weighed.begin == plain.begin);
}
