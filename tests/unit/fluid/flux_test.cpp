// Numerical fluxes: consistency with the exact flux, the face-voidage factor, zero mass flux
// through a wall (mirrored state), and Rusanov = HLL at rest (both are a central flux plus
// a |jump| dissipation there).
#include <fluidbed/fluid/flux.hpp>

#include <catch2/catch.hpp>

using namespace fluidbed::fluid;

namespace {
constexpr double a2 = 287.0 * 298.15;
const double a = std::sqrt(a2);

template <class Flux, int Axis>
void check_consistency() {
  const FaceState s{1.2, {3.0, -4.0, 5.0}};
  const double eps = 0.45;
  const FaceFlux f = Flux{}.template flux<Axis>(eps, s, s, a2, a);
  // Exact: eps rho u_n and eps (rho u_n u + p n).
  CHECK(f.mass == Approx(eps * s.density * s.velocity[Axis]).epsilon(1e-14));
  for (int d = 0; d < 3; ++d) {
    const double exact = eps * (s.density * s.velocity[Axis] * s.velocity[d] + (d == Axis ? a2 * s.density : 0.0));
    CHECK(f.momentum[d] == Approx(exact).epsilon(1e-14));
  }
  CHECK(f.pressure == Approx(a2 * s.density).epsilon(1e-14));
}
}  // namespace

TEMPLATE_TEST_CASE("flux of equal states is the exact flux", "[fluid][flux]", Rusanov, Hll) {
  check_consistency<TestType, 0>();
  check_consistency<TestType, 1>();
  check_consistency<TestType, 2>();
}

TEMPLATE_TEST_CASE("a mirrored state gives zero mass and tangential momentum flux", "[fluid][flux]", Rusanov, Hll) {
  // Free-slip wall on a y face: the ghost has the normal velocity reversed.
  const FaceState in{1.1, {0.7, 2.0, -0.3}};
  const FaceState ghost{1.1, {0.7, -2.0, -0.3}};
  const FaceFlux f = TestType{}.template flux<1>(0.6, in, ghost, a2, a);
  CHECK(f.mass == Approx(0.0).margin(1e-14));
  CHECK(f.momentum[0] == Approx(0.0).margin(1e-12));
  CHECK(f.momentum[2] == Approx(0.0).margin(1e-12));
  // The normal momentum flux is the wall pressure force eps p plus the impact term.
  CHECK(f.momentum[1] > 0.6 * a2 * 1.1);
}

TEST_CASE("Rusanov and HLL agree for a gas at rest with a density jump", "[fluid][flux]") {
  const FaceState l{1.0, {0.0, 0.0, 0.0}}, r{1.2, {0.0, 0.0, 0.0}};
  const FaceFlux fr = Rusanov{}.flux<0>(1.0, l, r, a2, a), fh = Hll{}.flux<0>(1.0, l, r, a2, a);
  // s_L = -a, s_R = a: HLL = (F_L + F_R)/2 - a (U_R - U_L)/2 = Rusanov with s = a.
  CHECK(fh.mass == Approx(fr.mass).epsilon(1e-14));
  CHECK(fh.mass == Approx(-0.5 * a * 0.2).epsilon(1e-14));
  CHECK(fh.momentum[0] == Approx(fr.momentum[0]).epsilon(1e-14));
}

TEST_CASE("HLL is fully upwind in supersonic flow", "[fluid][flux]") {
  const FaceState l{1.0, {2.0 * a, 0.0, 0.0}}, r{0.5, {1.5 * a, 0.0, 0.0}};
  const FaceFlux f = Hll{}.flux<0>(1.0, l, r, a2, a);
  CHECK(f.mass == Approx(2.0 * a).epsilon(1e-14));
  CHECK(f.momentum[0] == Approx(4.0 * a2 + a2).epsilon(1e-14));
}
