// VerletList and LinkedCells against brute_force_pairs (as sets of unordered pairs) on random
// polydisperse sets: bounded, periodic, mixed and thin domains, particles on and beyond walls,
// after a cell_order permutation; then the Verlet rebuild rule (skin/2).
#include <fluidbed/search/linked_cells.hpp>
#include <fluidbed/search/verlet_list.hpp>

#include "pair_check.hpp"

#include <catch2/catch.hpp>

#include <set>

using fluidbed::Index;
using fluidbed::Matrix3X;
using fluidbed::real;
using fluidbed::Vec3;
using fluidbed::search::Domain;
using fluidbed::search::LinkedCells;
using fluidbed::search::Stencil;
using fluidbed::search::VerletList;
using pair_check::mean_diameter;

namespace {

template <class List, Stencil S, int SkinPercent>
struct Case {
  using list_type = List;
  static real skin() { return SkinPercent * 0.01 * mean_diameter; }
  static List make() {
    typename List::Params params;
    params.skin = skin();
    params.stencil = S;
    return List(params);
  }
};

using VerletHalf10 = Case<VerletList, Stencil::half, 10>;
using VerletFull30 = Case<VerletList, Stencil::full, 30>;
using VerletHalf0 = Case<VerletList, Stencil::half, 0>;
using CellsHalf = Case<LinkedCells, Stencil::half, 0>;
using CellsFull = Case<LinkedCells, Stencil::full, 0>;

Domain make_domain(const Vec3& size, std::array<bool, 3> periodic = {false, false, false}) {
  Domain d;
  d.lower = Vec3(-0.3e-3, 1.0e-3, 0.2e-3);  // an offset box: nothing may assume lower = 0
  d.upper = d.lower + size;
  d.periodic = periodic;
  return d;
}

}  // namespace

TEMPLATE_TEST_CASE("broad phase equals brute force", "[search]", VerletHalf10, VerletFull30, VerletHalf0,
                   CellsHalf, CellsFull) {
  const real skin = TestType::skin();
  auto list = TestType::make();
  const Index n = 3000;

  SECTION("bounded box") {
    const Domain domain = make_domain(pair_check::box_for(n, 6.0, skin, Vec3(1.0, 2.0, 0.5)));
    const auto set = pair_check::random_set(n, domain, 11);
    list.build(set.position, set.radius, domain);
    pair_check::require_equals_brute_force(list, set, domain, skin);
  }
  SECTION("periodic on all axes, some positions a period or more outside") {
    const Domain domain = make_domain(pair_check::box_for(n, 6.0, skin, Vec3(1.0, 1.5, 0.7)), {true, true, true});
    auto set = pair_check::random_set(n, domain, 12);
    for (Index i = 0; i < n; i += 7) set.position(0, i) += 2.0 * domain.length()(0);
    for (Index i = 3; i < n; i += 11) set.position(1, i) -= domain.length()(1);
    list.build(set.position, set.radius, domain);
    pair_check::require_equals_brute_force(list, set, domain, skin);
  }
  SECTION("periodic x and z, walls in y (the paper's box with periodic sides)") {
    const Domain domain = make_domain(pair_check::box_for(n, 6.0, skin, Vec3(4.3, 5.0, 1.0)), {true, false, true});
    const auto set = pair_check::random_set(n, domain, 13);
    list.build(set.position, set.radius, domain);
    pair_check::require_equals_brute_force(list, set, domain, skin);
  }
  SECTION("particles overlapping walls and far outside bounded axes") {
    const Domain domain = make_domain(pair_check::box_for(n, 6.0, skin, Vec3(1.0, 1.0, 1.0)));
    // Up to half a diameter outside each wall, plus a few far away (clamped into edge cells).
    auto set = pair_check::random_set(n, domain, 14, 0.5 * mean_diameter);
    set.position(0, 5) = domain.upper(0) + 3.0e-3;
    set.position(0, 6) = domain.upper(0) + 3.0e-3 + 0.5 * mean_diameter;  // touching 5
    set.position.col(6).tail<2>() = set.position.col(5).tail<2>();
    set.position(1, 7) = domain.lower(1) - 1.0;
    list.build(set.position, set.radius, domain);
    pair_check::require_equals_brute_force(list, set, domain, skin);
  }
  SECTION("thin bounded depth: one and two cells") {
    for (real cells : {0.9, 2.5}) {
      const real cut = 2.0 * (0.5 * mean_diameter + 0.5 * pair_check::diameter_half_width) + skin;
      const Vec3 size(60.0 * mean_diameter, 40.0 * mean_diameter, cells * cut);
      const Domain domain = make_domain(size);
      const auto set = pair_check::random_set(n, domain, 15);
      list.build(set.position, set.radius, domain);
      REQUIRE(list.list().grid().counts()[2] == std::max(1, static_cast<int>(cells)));
      pair_check::require_equals_brute_force(list, set, domain, skin);
    }
  }
  SECTION("thin periodic depth: one and two cells (the same neighbour cell both ways)") {
    const real r_max = 0.5 * (mean_diameter + pair_check::diameter_half_width);
    const real cut = 2.0 * r_max + skin;
    for (real depth : {4.05 * r_max, 2.5 * cut, 3.5 * cut}) {
      const Vec3 size(30.0 * mean_diameter, 20.0 * mean_diameter, depth);
      const Domain domain = make_domain(size, {false, true, true});
      const auto set = pair_check::random_set(1500, domain, 16);
      list.build(set.position, set.radius, domain);
      REQUIRE(list.list().grid().counts()[2] == static_cast<int>(depth / cut));
      pair_check::require_equals_brute_force(list, set, domain, skin);
    }
  }
  SECTION("after a cell_order permutation and rebuild") {
    const Domain domain = make_domain(pair_check::box_for(n, 6.0, skin, Vec3(1.0, 3.0, 1.0)), {true, false, false});
    const auto set = pair_check::random_set(n, domain, 17);
    list.build(set.position, set.radius, domain);
    const auto before = pair_check::pairs_of(list, n);
    const std::vector<Index> new_to_old = list.cell_order(set.position, set.radius, domain);
    REQUIRE(static_cast<Index>(new_to_old.size()) == n);
    REQUIRE(std::set<Index>(new_to_old.begin(), new_to_old.end()).size() == static_cast<std::size_t>(n));
    pair_check::ParticleSet sorted;
    sorted.position.resize(3, n);
    sorted.radius.resize(n);
    for (Index k = 0; k < n; ++k) {
      sorted.position.col(k) = set.position.col(new_to_old[static_cast<std::size_t>(k)]);
      sorted.radius(k) = set.radius(new_to_old[static_cast<std::size_t>(k)]);
    }
    list.build(sorted.position, sorted.radius, domain);
    pair_check::require_equals_brute_force(list, sorted, domain, skin);
    // The same physical pairs as before the permutation.
    pair_check::PairVector mapped;
    for (const auto& pr : pair_check::pairs_of(list, n)) {
      const Index a = new_to_old[static_cast<std::size_t>(pr.first)];
      const Index b = new_to_old[static_cast<std::size_t>(pr.second)];
      mapped.emplace_back(std::min(a, b), std::max(a, b));
    }
    std::sort(mapped.begin(), mapped.end());
    CHECK(mapped == before);
  }
}

TEST_CASE("cell_order sorts particles by cell", "[search]") {
  const Domain domain = make_domain(Vec3(3e-3, 3e-3, 1e-3));
  const auto set = pair_check::random_set(2000, domain, 21);
  VerletList list({0.1 * mean_diameter});
  list.build(set.position, set.radius, domain);
  const auto order = list.cell_order(set.position, set.radius, domain);
  const auto& grid = list.list().grid();
  // Cells non-decreasing along the new order; within a cell, old indices increasing (stable).
  bool sorted = true;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto& a = set.position.col(order[k - 1]);
    const auto& b = set.position.col(order[k]);
    const auto ca = grid.cell_of(a(0), a(1), a(2));
    const auto cb = grid.cell_of(b(0), b(1), b(2));
    sorted = sorted && (ca < cb || (ca == cb && order[k - 1] < order[k]));
  }
  CHECK(sorted);
}

TEST_CASE("Verlet list keeps every contact while displacements stay below skin/2", "[search]") {
  const real skin = 0.2 * mean_diameter;
  for (bool periodic : {false, true}) {
    const Domain domain = make_domain(pair_check::box_for(3000, 6.0, skin, Vec3(1.0, 1.0, 1.0)),
                                      {periodic, periodic, periodic});
    auto set = pair_check::random_set(3000, domain, 31);
    VerletList list({skin});
    CHECK(list.update(set.position, set.radius, domain));  // first call builds
    CHECK(list.build_count() == 1);
    const auto at_build = pair_check::pairs_of(list, 3000);
    fluidbed::Random random(32);
    for (int step = 0; step < 5; ++step) {
      // Every particle moves in a random direction, cumulatively up to 0.49 skin.
      for (Index i = 0; i < set.position.cols(); ++i) {
        Vec3 dir(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
        dir.normalize();
        set.position.col(i) += (0.49 * skin / 5.0) * dir;
      }
      if (periodic) domain.wrap(set.position);
      CHECK_FALSE(list.update(set.position, set.radius, domain));
    }
    CHECK(list.build_count() == 1);
    CHECK(list.last_max_displacement() < 0.5 * skin);
    CHECK(list.last_max_displacement() > 0.3 * skin);
    // Every pair now in contact (brute force with no skin) is in the unchanged list.
    const auto listed = pair_check::pairs_of(list, 3000);
    CHECK(listed == at_build);
    auto touching = fluidbed::search::brute_force_pairs(set.position, set.radius, domain, 0.0);
    std::sort(touching.begin(), touching.end());
    REQUIRE(touching.size() > 100);
    CHECK(std::includes(listed.begin(), listed.end(), touching.begin(), touching.end()));
  }
}

TEST_CASE("Verlet list rebuilds once a displacement exceeds skin/2", "[search]") {
  const real skin = 0.2 * mean_diameter;
  const Domain domain = make_domain(pair_check::box_for(2000, 6.0, skin, Vec3(1.0, 1.0, 1.0)), {true, false, false});
  auto set = pair_check::random_set(2000, domain, 41);
  VerletList list({skin});
  list.update(set.position, set.radius, domain);
  set.position(1, 17) += 0.499 * skin;
  CHECK_FALSE(list.update(set.position, set.radius, domain));
  set.position(1, 17) += 0.002 * skin;
  CHECK(list.update(set.position, set.radius, domain));
  CHECK(list.build_count() == 2);
  pair_check::require_equals_brute_force(list, set, domain, skin);
  // A wrap across the periodic face is not a displacement.
  set.position(0, 3) = domain.upper(0) - 1e-9;
  list.build(set.position, set.radius, domain);
  set.position(0, 3) = domain.lower(0) + 1e-9;
  CHECK_FALSE(list.update(set.position, set.radius, domain));

  SECTION("count, radius or domain changed") {
    const Index builds = list.build_count();
    auto radius = set.radius;
    radius(5) *= 1.01;
    CHECK(list.update(set.position, radius, domain));
    Domain other = domain;
    other.upper(1) += 1e-4;
    CHECK(list.update(set.position, radius, other));
    const Matrix3X fewer = set.position.leftCols(1999);
    const fluidbed::ArrayX fewer_radius = radius.head(1999);
    CHECK(list.update(fewer, fewer_radius, other));
    CHECK(list.build_count() == builds + 3);
  }
  SECTION("a NaN position asks for a rebuild (whose input check then reports it)") {
    // The vectorised scan keeps NaN apart from the maximum: it must still force the rebuild.
    set.position(2, 1234) = std::numeric_limits<real>::quiet_NaN();
    CHECK(list.needs_rebuild(set.position, set.radius, domain));
    CHECK(std::isinf(list.last_max_displacement()));
    CHECK_THROWS(list.update(set.position, set.radius, domain));
  }
  SECTION("skin 0 rebuilds on any motion, not on none") {
    VerletList exact({0.0});
    exact.update(set.position, set.radius, domain);
    CHECK_FALSE(exact.update(set.position, set.radius, domain));
    set.position(2, 0) += 1e-12;
    CHECK(exact.update(set.position, set.radius, domain));
  }
}
