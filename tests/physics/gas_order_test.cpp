// Order of accuracy and dissipation of each reconstruction on a smooth acoustic wave:
// a right-going linear simple wave p' = A sin(2 pi x/L), u' = p'/(rho a) in a periodic tube
// returns to its initial state after t = L/a. The L1 error of p' at 3 resolutions gives the
// observed order; the fundamental Fourier mode gives the amplitude loss (dissipation) and the
// phase error (dispersion) per period. Run with -s to print the numbers (docs/gas-solver.md).
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <sstream>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {

struct WaveError {
  double l1;         // mean |p' - p'_exact| / A
  double amplitude;  // |fundamental mode| / A after one period (1 = no dissipation)
  double phase;      // phase lag of the fundamental after one period [rad]
};

template <class Recon>
WaveError travelling_wave(int cells, TimeScheme scheme, double courant_fraction) {
  Grid grid;
  grid.cells = {cells, 1, 1};
  grid.spacing = Vec3(1.0 / cells, 1e-3, 1e-3);
  grid.periodic[0] = true;
  using Gas = GasSolver<Rusanov, Recon, Inviscid>;
  typename Gas::Params params;
  params.gravity.setZero();
  params.time_scheme = scheme;
  Boundaries ends;
  ends.set_axis(0, Periodic{});
  Gas gas(grid, ends, params);
  const double p0 = 1.0e5, amplitude = 1e-6 * p0, a = gas.eos().sound_speed(), rho0 = gas.eos().density(p0);
  ArrayX rho(cells);
  Matrix3X u = Matrix3X::Zero(3, cells);
  for (int i = 0; i < cells; ++i) {
    // Cell averages of the exact wave (the solution is a cell-average field).
    const double mean = amplitude * (std::cos(2 * pi * i / cells) - std::cos(2 * pi * (i + 1) / cells)) * cells / (2 * pi);
    rho[i] = (p0 + mean) / (a * a);
    u(0, i) = mean / (rho0 * a);
  }
  gas.set_primitive(rho, u);
  const double period = 1.0 / a;
  const int steps = int(std::ceil(period / gas.max_stable_dt(courant_fraction * gas.cfl_limit())));
  const double dt = period / steps;
  for (int n = 0; n < steps; ++n) gas.step(dt);
  WaveError e{0.0, 0.0, 0.0};
  std::complex<double> mode = 0.0;
  for (int i = 0; i < cells; ++i) {
    const double x = (i + 0.5) / cells;
    const double mean = amplitude * (std::cos(2 * pi * i / cells) - std::cos(2 * pi * (i + 1) / cells)) * cells / (2 * pi);
    const double dp = gas.pressure(i) - p0;
    e.l1 += std::abs(dp - mean) / amplitude / cells;
    mode += dp * std::exp(std::complex<double>(0.0, -2 * pi * x));
  }
  // Exact cell averages have fundamental amplitude A sinc(pi/N): divide it out.
  const double cell_average_factor = std::sin(pi / cells) / (pi / cells);
  mode *= 2.0 / cells / (amplitude * cell_average_factor);
  e.amplitude = std::abs(mode);
  e.phase = std::arg(mode * std::complex<double>(0.0, 1.0));  // sin -> -i/2 e^{ikx} convention
  return e;
}

template <class Recon>
void measure(const char* name, double min_order, double max_order, TimeScheme scheme = TimeScheme::adams_bashforth3) {
  const int resolutions[3] = {32, 64, 128};
  WaveError e[3];
  for (int r = 0; r < 3; ++r) e[r] = travelling_wave<Recon>(resolutions[r], scheme, 0.8);
  const double order_coarse = std::log2(e[0].l1 / e[1].l1), order_fine = std::log2(e[1].l1 / e[2].l1);
  std::ostringstream report;
  for (int r = 0; r < 3; ++r)
    report << name << " N=" << resolutions[r] << ": L1 error " << e[r].l1 << ", amplitude after one period "
           << e[r].amplitude << ", phase error " << e[r].phase << " rad\n";
  report << name << ": observed order " << order_coarse << " (32->64), " << order_fine << " (64->128)";
  INFO(report.str());
  CHECK(order_fine > min_order);
  CHECK(order_fine < max_order);
  // Dissipative schemes lose amplitude, and lose less at higher resolution.
  CHECK(e[2].amplitude < 1.0 + 1e-6);
  CHECK(1.0 - e[2].amplitude < 1.0 - e[1].amplitude);
}

}  // namespace

TEST_CASE("first-order Rusanov converges at order 1", "[fluid][physics][order]") {
  // Truncation error (a dx/2) u_xx: order 1 once the wave is resolved (N >= 64).
  measure<FirstOrder>("first order", 0.8, 1.2);
}

TEST_CASE("MUSCL converges at order 2 (unlimited), close to 2 with limiters", "[fluid][physics][order]") {
  // Fromm's scheme is linear and second order: 2 +- 0.2.
  measure<Muscl<Unlimited>>("MUSCL unlimited (Fromm)", 1.8, 2.2);
  // The limiters clip the slope at the two extrema of each wavelength, where the scheme is
  // locally first order on a region shrinking with dx: L1 orders between 1.5 and 2.3 are what
  // TVD limiters give on a sine wave (Sweby 1984; minmod is the most clipped).
  measure<Muscl<VanLeer>>("MUSCL van Leer", 1.5, 2.3);
  measure<Muscl<Minmod>>("MUSCL minmod", 1.4, 2.3);
}

TEST_CASE("MUSCL van Leer with SSP-RK3 converges at order 2", "[fluid][physics][order]") {
  measure<Muscl<VanLeer>>("MUSCL van Leer, SSP-RK3", 1.5, 2.3, TimeScheme::ssp_rk3);
}
