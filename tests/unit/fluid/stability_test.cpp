// Stability limits of the gas scheme (reconstruction.hpp, time_step_limit.hpp):
// (1) the constants are recomputed here by an independent linear analysis: the Fourier symbol
//     of the Rusanov/upwind scheme for advection (first order, Fromm kappa = 0 and fully upwind
//     kappa = -1 slopes) must lie inside the AB3 / SSP-RK3 stability region for all wave numbers;
// (2) the solver itself: grid-scale noise in a 2-D box decays just below the AB3 limit and
//     grows just above it, so the dt guard protects against a real instability.
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <complex>
#include <random>

using namespace fluidbed;
using namespace fluidbed::fluid;
using cplx = std::complex<double>;

namespace {

// Largest |root| of r^3 + c2 r^2 + c1 r + c0 (Durand-Kerner iteration).
double largest_root(cplx c2, cplx c1, cplx c0) {
  std::array<cplx, 3> z{cplx(1.0, 0.0), cplx(0.4, 0.9), cplx(-0.65, 0.72)};
  for (int it = 0; it < 500; ++it)
    for (int i = 0; i < 3; ++i) {
      cplx den = 1.0;
      for (int j = 0; j < 3; ++j)
        if (j != i) den *= z[i] - z[j];
      z[i] -= (((z[i] + c2) * z[i] + c1) * z[i] + c0) / den;
    }
  return std::max({std::abs(z[0]), std::abs(z[1]), std::abs(z[2])});
}
// AB3 on y' = lambda y, z = lambda dt: r^3 - r^2 - z (23 r^2 - 16 r + 5)/12 = 0.
bool ab3_stable(cplx z) { return largest_root(-1.0 - 23.0 * z / 12.0, 16.0 * z / 12.0, -5.0 * z / 12.0) <= 1.0 + 1e-9; }
bool rk3_stable(cplx z) { return std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0) <= 1.0 + 1e-12; }

// Symbol (times dt/dx... per unit Courant number) of the upwind flux on a kappa-scheme slope.
cplx symbol(double theta, double kappa, bool first_order) {
  const cplx e = std::exp(cplx(0.0, theta));
  const cplx face = first_order ? cplx(1.0) : 1.0 + 0.25 * ((1.0 - kappa) * (1.0 - 1.0 / e) + (1.0 + kappa) * (e - 1.0));
  return -(face - face / e);
}

template <class Stable>
double courant_limit(Stable stable, double kappa, bool first_order) {
  double lo = 0.0, hi = 3.0;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    bool ok = true;
    for (int k = 0; k <= 360 && ok; ++k) ok = stable(mid * symbol(pi * k / 360.0, kappa, first_order));
    (ok ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEST_CASE("stability constants agree with the linear analysis", "[fluid][stability]") {
  // The constants are rounded down to 4 digits; 1e-3 covers the rounding and the bisection.
  CHECK(FirstOrder::ab3_cfl_limit == Approx(courant_limit(ab3_stable, 0.0, true)).margin(1e-3));
  CHECK(FirstOrder::ab3_cfl_limit <= courant_limit(ab3_stable, 0.0, true));
  CHECK(Muscl<VanLeer>::ab3_cfl_limit == Approx(courant_limit(ab3_stable, 0.0, false)).margin(1e-3));
  CHECK(Muscl<Minmod>::ab3_cfl_limit == Approx(courant_limit(ab3_stable, -1.0, false)).margin(1e-3));
  CHECK(FirstOrder::ssp_rk3_cfl_limit == Approx(courant_limit(rk3_stable, 0.0, true)).margin(1e-3));
  CHECK(Muscl<VanLeer>::ssp_rk3_cfl_limit == Approx(courant_limit(rk3_stable, 0.0, false)).margin(1e-3));
  CHECK(Muscl<Minmod>::ssp_rk3_cfl_limit == Approx(courant_limit(rk3_stable, -1.0, false)).margin(1e-3));
  // AB3 on the negative real axis: 6/11 (SPEC §6.1); first-order upwind reaches it at theta = pi.
  CHECK(ab3_stable(cplx(-6.0 / 11.0 + 1e-6, 0.0)));
  CHECK_FALSE(ab3_stable(cplx(-6.0 / 11.0 - 1e-3, 0.0)));
}

namespace {
// Max |u| after `steps` AB3 steps at Courant number C from a gas at rest with 1e-6 relative
// density noise, in a closed 2-D box of the paper's cells. The test advances the conserved
// block with its own AB3 (the coupling's path), which bypasses the solver's dt guard.
template <class Recon>
double noise_after(double courant, int steps) {
  Grid grid;
  grid.cells = {24, 24, 1};
  grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  using Gas = GasSolver<Rusanov, Recon, Inviscid>;
  typename Gas::Params params;
  params.gravity.setZero();
  Gas gas(grid, all_faces(FreeSlipWall{}), params);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1e-6, 1e-6);
  ArrayX rho(grid.cell_count());
  for (Index c = 0; c < rho.size(); ++c) rho[c] = 1.13 * (1.0 + noise(rng));
  gas.set_primitive(rho, Matrix3X::Zero(3, grid.cell_count()));
  const double dt = courant / (gas.eos().sound_speed() * (1.0 / 0.45e-3 + 1.0 / 0.6e-3));
  integrate::AdamsBashforth<3> ab3(gas.conserved().size());
  try {
    for (int n = 0; n < steps; ++n) {
      gas.compute_rates();
      ab3.advance(gas.conserved().data(), gas.rates().data(), dt);
    }
    gas.compute_rates();
  } catch (const RunAborted&) {
    return std::numeric_limits<double>::infinity();
  }
  double umax = 0.0;
  for (Index c = 0; c < grid.cell_count(); ++c) umax = std::max(umax, gas.velocity(c).norm());
  return umax;
}
}  // namespace

TEMPLATE_TEST_CASE("grid-scale noise decays below the AB3 limit and grows above it", "[fluid][stability]",
                   FirstOrder, Muscl<VanLeer>) {
  // The 1e-6 density noise turns into sound of |u| up to ~1e-6 a = 3e-4 m/s. Below the limit the
  // upwind dissipation damps its grid-scale part (measured max |u| 1e-6 to 3e-5 m/s after 2000
  // steps); at 1.25 C_max the checkerboard mode's AB3 root has |r| > 1 and grows without bound.
  const double limit = TestType::ab3_cfl_limit;
  const double below = noise_after<TestType>(0.95 * limit, 2000);
  const double above = noise_after<TestType>(1.25 * limit, 2000);
  INFO("max |u| below " << below << ", above " << above);
  CHECK(below < 1e-3);
  CHECK(above > 1e3 * below);
}
