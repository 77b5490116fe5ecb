// Standing waves of the isothermal gas (SPEC §9): a closed tube resonates at f = a/(2L) and a
// closed-open tube (pressure-release end) at f = a/(4L), a = sqrt(R T) = 292.52 m/s at 298.15 K.
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {

// Mean frequency from the upward zero crossings of a signal about its mean, linearly
// interpolated between samples: (number of periods) / (last crossing - first crossing).
double zero_crossing_frequency(const std::vector<double>& t, const std::vector<double>& p) {
  double mean = 0.0;
  for (double v : p) mean += v;
  mean /= double(p.size());
  std::vector<double> crossings;
  for (std::size_t n = 1; n < p.size(); ++n)
    if (p[n - 1] - mean < 0.0 && p[n] - mean >= 0.0) {
      const double w = (mean - p[n - 1]) / (p[n] - p[n - 1]);
      crossings.push_back(t[n - 1] + w * (t[n] - t[n - 1]));
    }
  REQUIRE(crossings.size() >= 3);
  return double(crossings.size() - 1) / (crossings.back() - crossings.front());
}

template <class Recon>
double tube_frequency(const Boundaries& ends, double length, int cells, double wavenumber, int periods_hint) {
  Grid grid;
  grid.cells = {cells, 1, 1};
  grid.spacing = Vec3(length / cells, 1e-3, 1e-3);
  typename GasSolver<Rusanov, Recon>::Params params;
  params.gravity.setZero();
  GasSolver<Rusanov, Recon> gas(grid, ends, params);
  const double p0 = 1.0e5, a = gas.eos().sound_speed();
  ArrayX rho(cells);
  for (int i = 0; i < cells; ++i) {
    const double x = (i + 0.5) * grid.spacing[0];
    rho[i] = gas.eos().density(p0 * (1.0 + 1e-4 * std::cos(wavenumber * x)));
  }
  gas.set_primitive(rho, Matrix3X::Zero(3, cells));
  const double dt = gas.max_stable_dt(0.9 * gas.cfl_limit());
  const double end = periods_hint * 2.0 * pi / (wavenumber * a);
  std::vector<double> t, p;
  while (gas.time() < end) {
    gas.step(dt);
    t.push_back(gas.time());
    p.push_back(gas.pressure(0));  // probe at the closed end
  }
  return zero_crossing_frequency(t, p);
}

Boundaries tube(const BoundaryCondition& right) {
  Boundaries b;
  b.set(Face::x_lower, FreeSlipWall{}).set(Face::x_upper, right);
  return b;
}

}  // namespace

TEMPLATE_TEST_CASE("closed tube resonates at a/(2L)", "[fluid][physics][acoustics]", Muscl<VanLeer>, Muscl<Minmod>,
                   FirstOrder) {
  const double L = 1.0, a = std::sqrt(287.0 * 298.15);
  const double f = tube_frequency<TestType>(tube(FreeSlipWall{}), L, 100, pi / L, 10);
  INFO("f = " << f << " Hz, a/(2L) = " << a / (2 * L) << " Hz, speed 2 L f = " << 2 * L * f);
  // 0.5 % (the target). The scheme's phase error at 200 cells per wavelength is far
  // smaller (docs/gas-solver.md); the crossing interpolation over 9 periods adds < 1e-4.
  CHECK(f == Approx(a / (2 * L)).epsilon(0.005));
  CHECK(2 * L * f == Approx(292.52).epsilon(0.005));
}

TEMPLATE_TEST_CASE("closed-open tube resonates at a/(4L)", "[fluid][physics][acoustics]", Muscl<VanLeer>, FirstOrder) {
  const double L = 1.0, a = std::sqrt(287.0 * 298.15);
  const double f = tube_frequency<TestType>(tube(PressureOutlet({1.0e5})), L, 100, pi / (2 * L), 10);
  INFO("f = " << f << " Hz, a/(4L) = " << a / (4 * L) << " Hz, speed 4 L f = " << 4 * L * f);
  CHECK(f == Approx(a / (4 * L)).epsilon(0.005));
  CHECK(4 * L * f == Approx(292.52).epsilon(0.005));
}
