// Viscous stress div(eps tau_f) (viscous.hpp) against the linear decay rates of a periodic gas
// of kinematic viscosity nu = mu/rho:
//   shear wave u_x = U sin(k y):              |u| ~ exp(-nu k^2 t)
//   travelling acoustic wave (isothermal):    |p'| ~ exp(-(2/3) nu k^2 t)  ((4/3) nu k^2 / 2)
// The scheme's own dissipation is removed by running the same case inviscid and subtracting
// the two decay rates (the Fromm reconstruction is linear, so the rates add).
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {

constexpr double length = 1e-3, rho0 = 1.13;
constexpr int cells = 64;

enum class Wave { shear, acoustic };

// Decay rate [1/s] of the fundamental mode of u_x (shear) or p' (acoustic) over `duration`.
template <class Viscosity>
double decay_rate(Wave wave, double duration) {
  Grid grid;
  grid.cells = {1, cells, 1};
  grid.spacing = Vec3(1e-3, length / cells, 1e-3);
  grid.periodic[1] = true;
  using Gas = GasSolver<Rusanov, Muscl<Unlimited>, Viscosity>;
  typename Gas::Params params;
  params.gravity.setZero();
  Boundaries b;
  b.set_axis(1, Periodic{});
  Gas gas(grid, b, params);
  const double a = gas.eos().sound_speed(), k = 2 * pi / length, amplitude = 1e-3;
  ArrayX rho = ArrayX::Constant(cells, rho0);
  Matrix3X u = Matrix3X::Zero(3, cells);
  for (int j = 0; j < cells; ++j) {
    const double s = std::sin(k * (j + 0.5) * grid.spacing[1]);
    if (wave == Wave::shear) {
      u(0, j) = amplitude * s;
    } else {
      rho[j] = rho0 * (1.0 + 1e-6 * s);
      u(1, j) = 1e-6 * s * a;
    }
  }
  gas.set_primitive(rho, u);
  auto mode = [&]() {
    std::complex<double> m = 0.0;
    for (int j = 0; j < cells; ++j) {
      const double value = wave == Wave::shear ? gas.velocity(j)[0] : gas.pressure(j) - a * a * rho0;
      m += value * std::exp(std::complex<double>(0.0, -k * (j + 0.5) * grid.spacing[1]));
    }
    return std::abs(m);
  };
  const double m0 = mode();
  const double dt = gas.max_stable_dt(0.25);
  while (gas.time() < duration) gas.step(dt);
  return std::log(m0 / mode()) / gas.time();
}

}  // namespace

TEST_CASE("a shear wave decays at nu k^2", "[fluid][physics][viscous]") {
  const double nu = 1.8e-5 / rho0, k = 2 * pi / length;
  const double rate = decay_rate<NewtonianViscosity>(Wave::shear, 1e-3) - decay_rate<Inviscid>(Wave::shear, 1e-3);
  INFO("decay rate " << rate << " 1/s, nu k^2 = " << nu * k * k << " 1/s");
  // 2 %: the second-order viscous operator at 64 cells per wavelength has a relative error
  // (k dx)^2/12 = 8e-4; the density (hence nu) changes by < 1e-6.
  CHECK(rate == Approx(nu * k * k).epsilon(0.02));
}

TEST_CASE("an acoustic wave decays at (2/3) nu k^2", "[fluid][physics][viscous]") {
  const double nu = 1.8e-5 / rho0, k = 2 * pi / length;
  const double viscous = decay_rate<NewtonianViscosity>(Wave::acoustic, 1e-3);
  const double inviscid = decay_rate<Inviscid>(Wave::acoustic, 1e-3);
  INFO("decay rate viscous " << viscous << ", inviscid (numerical) " << inviscid << ", difference " << viscous - inviscid
                             << " 1/s; (2/3) nu k^2 = " << 2.0 / 3.0 * nu * k * k << " 1/s");
  // 5 %: the scheme's own dissipation (the inviscid rate) is subtracted; what is left is the
  // viscous rate plus cross terms of relative order (numerical rate / acoustic frequency).
  CHECK(viscous - inviscid == Approx(2.0 / 3.0 * nu * k * k).epsilon(0.05));
}

namespace {
// Oblique waves on a periodic 2-D square, k = (k, k): the cross derivatives d u_x/d y and
// d u_y/d x of tau_xy and the -(2/3) div u of the normal stresses take part.
template <class Viscosity>
double oblique_decay_rate(bool longitudinal, double duration) {
  const int n = 24;
  Grid grid;
  grid.cells = {n, n, 1};
  grid.spacing = Vec3(length / n, length / n, 1e-3);
  grid.periodic = {true, true, false};
  using Gas = GasSolver<Rusanov, Muscl<Unlimited>, Viscosity>;
  typename Gas::Params params;
  params.gravity.setZero();
  Boundaries b;
  b.set_axis(0, Periodic{}).set_axis(1, Periodic{});
  Gas gas(grid, b, params);
  const double a = gas.eos().sound_speed(), k = 2 * pi / length;
  ArrayX rho = ArrayX::Constant(grid.cell_count(), rho0);
  Matrix3X u = Matrix3X::Zero(3, grid.cell_count());
  const Vec3 along = Vec3(1, 1, 0).normalized(), across = Vec3(1, -1, 0).normalized();
  auto phase = [&](Index c) {
    const auto t = grid.triple(c);
    const Vec3 x = grid.cell_centre(t[0], t[1], 0);
    return k * (x[0] + x[1]);
  };
  for (Index c = 0; c < grid.cell_count(); ++c) {
    const double s = std::sin(phase(c));
    if (longitudinal) {
      rho[c] = rho0 * (1.0 + 1e-6 * s);
      u.col(c) = 1e-6 * a * s * along;
    } else {
      u.col(c) = 1e-3 * s * across;
    }
  }
  gas.set_primitive(rho, u);
  auto mode = [&]() {
    std::complex<double> m = 0.0;
    for (Index c = 0; c < grid.cell_count(); ++c) {
      const double value = longitudinal ? gas.pressure(c) - a * a * rho0 : gas.velocity(c).dot(across);
      m += value * std::exp(std::complex<double>(0.0, -phase(c)));
    }
    return std::abs(m);
  };
  const double m0 = mode();
  const double dt = gas.max_stable_dt(0.25);
  while (gas.time() < duration) gas.step(dt);
  return std::log(m0 / mode()) / gas.time();
}
}  // namespace

TEST_CASE("oblique shear and acoustic waves decay at nu |k|^2 and (2/3) nu |k|^2 in 2-D", "[fluid][physics][viscous]") {
  const double nu = 1.8e-5 / rho0, k2 = 2 * std::pow(2 * pi / length, 2);
  const double shear = oblique_decay_rate<NewtonianViscosity>(false, 2e-4) - oblique_decay_rate<Inviscid>(false, 2e-4);
  const double sound = oblique_decay_rate<NewtonianViscosity>(true, 2e-4) - oblique_decay_rate<Inviscid>(true, 2e-4);
  INFO("shear " << shear << " 1/s (nu |k|^2 = " << nu * k2 << "), sound " << sound << " 1/s ((2/3) nu |k|^2 = "
                << 2.0 / 3.0 * nu * k2 << ")");
  // 24 cells per wavelength along each axis: the compact/averaged viscous stencil has a relative
  // error of order (k dx)^2/6 = 1 %; 3 % allows for it.
  CHECK(shear == Approx(nu * k2).epsilon(0.03));
  CHECK(sound == Approx(2.0 / 3.0 * nu * k2).epsilon(0.03));
}
