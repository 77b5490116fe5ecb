// The exact restitution links of SPEC §5.2 (alpha of the Tsuji dashpot) and §5.3 (LSD zeta).
#include <catch2/catch.hpp>

#include <fluidbed/contact/restitution.hpp>

#include "spec_tolerance.hpp"

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::contact;
using fluidbed::test::matches_quoted;

TEST_CASE("alpha(e) reproduces the SPEC §5.2 table", "[contact][restitution][spec]") {
  // e, alpha quoted to 6 decimals (0.7: 5 decimals).
  const double table[][3] = {{1.0, 0.0, 1e-6},          {0.99, 0.007153, 1e-6}, {0.986, 0.010035, 1e-6},
                             {0.98, 0.014379, 1e-6},    {0.9, 0.074950, 1e-6},  {0.8, 0.158426, 1e-6},
                             {0.7, 0.25225, 1e-5},      {0.5, 0.481769, 1e-6},  {0.2, 1.019535, 1e-6}};
  for (const auto& row : table) {
    INFO("e = " << row[0]);
    CHECK(matches_quoted(tsuji_alpha(row[0]), row[1], row[2]));
  }
}

TEST_CASE("zeta(e) reproduces the SPEC §5.3 table and inverts exactly", "[contact][restitution][spec]") {
  const double table[][2] = {{0.5, 0.215454}, {0.8, 0.070850}, {0.9, 0.033518}, {0.986, 0.004488}};
  for (const auto& row : table) CHECK(matches_quoted(damping_ratio_from_restitution(row[0]), row[1], 1e-6));
  // Round trip over the whole range: both directions are closed forms, so only round-off remains.
  for (double e = 0.01; e <= 1.0; e += 0.01)
    CHECK(restitution_from_damping_ratio(damping_ratio_from_restitution(e)) == Approx(e).epsilon(1e-13));
  CHECK(damping_ratio_from_restitution(1.0) == 0.0);
  // alpha = sqrt(5) zeta and LIGGGHTS' beta = zeta (SPEC §5.2).
  CHECK(tsuji_alpha(0.7) == Approx(std::sqrt(5.0) * damping_ratio_from_restitution(0.7)).epsilon(1e-15));
  CHECK(liggghts_beta(0.7) == damping_ratio_from_restitution(0.7));
}

TEST_CASE("restitution outside 0 < e <= 1 is rejected", "[contact][restitution]") {
  for (double e : {0.0, -0.1, 1.0000001, std::nan("")}) CHECK_THROWS_AS(tsuji_alpha(e), InvalidParameter);
  CHECK_THROWS_AS(restitution_from_damping_ratio(1.0), InvalidParameter);
}
