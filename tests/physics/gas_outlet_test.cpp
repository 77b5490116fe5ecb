// The SPEC §8 reflection test: a right-going linear pulse (or wave packet) in a 1-D tube
// [0, 1] m of 800 cells, a = 292.52 m/s, rho0 = 1.13 kg/m^3, MUSCL-van Leer + Rusanov, SSP-RK3,
// CFL 0.4 (on s dt/dx, as in SPEC). After the pulse has left through the outlet at x = 1, the
// largest |p'| left in the domain is normalised by the same quantity for a wall (which also
// cancels the scheme's own dissipation over the travel). Targets (SPEC §8): wall +1, fixed
// pressure -1, Riemann-invariant NRBC |R| < 1e-3 (SPEC measured 1.2e-8), relaxed LODI within
// +-0.03 of 1/sqrt(1 + 4 w^2/K^2) for a narrow-band packet; the mean outlet pressure is held.
#include <fluidbed/fluid/gas_solver.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {

constexpr int cells = 800;
constexpr double rho0 = 1.13;
using Gas = GasSolver<Rusanov, Muscl<VanLeer>, Inviscid>;

struct Pulse {
  double packet_wavelength = 0.0;  // 0: Gaussian pulse of width 0.05 m; else a Gaussian-envelope packet
  double envelope = 0.05;          // Gaussian width [m]
  double shape(double x) const {
    const double g = std::exp(-std::pow((x - 0.5) / envelope, 2));
    return packet_wavelength > 0.0 ? g * std::cos(2 * pi * (x - 0.5) / packet_wavelength) : g;
  }
};

struct Result {
  double signed_peak;    // p' of largest magnitude left in the domain [Pa]
  double outlet_offset;  // mean outlet face pressure - p_inf at the end [Pa]
};

Result run(const BoundaryCondition& outlet, const Pulse& pulse, TimeScheme scheme, double courant) {
  Grid grid;
  grid.cells = {cells, 1, 1};
  grid.spacing = Vec3(1.0 / cells, 1e-2, 1e-2);
  Gas::Params params;
  params.gravity.setZero();
  params.time_scheme = scheme;
  Boundaries b;
  b.set(Face::x_lower, FreeSlipWall{}).set(Face::x_upper, outlet);
  Gas gas(grid, b, params);
  const double a = gas.eos().sound_speed(), p0 = a * a * rho0, amplitude = 1e-4 * p0;
  ArrayX rho(cells);
  Matrix3X u = Matrix3X::Zero(3, cells);
  for (int i = 0; i < cells; ++i) {
    const double dp = amplitude * pulse.shape((i + 0.5) / cells);
    // Exact simple wave (J_- = u - a ln rho uniform): the linear u' = p'/(rho0 a) would carry a
    // left-going part of relative size 1e-4/4 = 2.5e-5, which would mask the NRBC's reflection.
    rho[i] = rho0 + dp / (a * a);
    u(0, i) = a * std::log(rho[i] / rho0);
  }
  gas.set_primitive(rho, u);
  const double dt = courant * grid.spacing[0] / a;  // s = |u| + a = a (1 + 3e-7): inside the limit
  const double end = 0.85 / a;                      // incident tail (3 envelopes behind) has left
  while (gas.time() < end) gas.step(dt);
  gas.compute_rates();
  Result r{0.0, gas.boundary_pressure(Face::x_upper)[0] - p0};
  for (int i = 0; i < cells; ++i) {
    const double dp = gas.pressure(i) - p0;
    if (std::abs(dp) > std::abs(r.signed_peak)) r.signed_peak = dp;
  }
  return r;
}

double p0() { return 287.0 * 298.15 * rho0; }

}  // namespace

TEST_CASE("pulse reflection: wall +1, fixed pressure -1, Riemann-invariant outlet ~0", "[fluid][physics][outlet]") {
  const Pulse pulse;
  const Result wall = run(FreeSlipWall{}, pulse, TimeScheme::ssp_rk3, 0.4);
  const Result fixed = run(PressureOutlet({p0()}), pulse, TimeScheme::ssp_rk3, 0.4);
  const Result riemann = run(RiemannOutlet({p0(), 0.0}), pulse, TimeScheme::ssp_rk3, 0.4);
  const Result riemann_ab3 = run(RiemannOutlet({p0(), 0.0}), pulse, TimeScheme::adams_bashforth3, 0.25);
  const Result wall_ab3 = run(FreeSlipWall{}, pulse, TimeScheme::adams_bashforth3, 0.25);
  const double R_fixed = fixed.signed_peak / wall.signed_peak, R_nrbc = riemann.signed_peak / wall.signed_peak;
  const double R_nrbc_ab3 = riemann_ab3.signed_peak / wall_ab3.signed_peak;
  std::ostringstream report;
  report << "wall peak " << wall.signed_peak / (1e-4 * p0()) << " of the initial amplitude; R fixed pressure "
         << R_fixed << "; R Riemann NRBC " << R_nrbc << " (RK3), " << R_nrbc_ab3 << " (AB3, C = 0.25)";
  INFO(report.str());
  // The wall returns the pulse with the scheme's dissipation only (SPEC: 0.989 raw amplitude).
  CHECK(wall.signed_peak / (1e-4 * p0()) == Approx(0.989).margin(0.01));
  CHECK(R_fixed == Approx(-1.0).margin(0.01));
  CHECK(std::abs(R_nrbc) < 1e-3);
  CHECK(std::abs(R_nrbc_ab3) < 1e-3);
  // Mean outlet pressure back at ambient once the pulse has gone (within 1e-6 of the amplitude).
  CHECK(std::abs(riemann.outlet_offset) < 1e-6 * 1e-4 * p0());
}

TEST_CASE("relaxed LODI outlet reflects a packet by 1/sqrt(1 + 4 w^2/K^2)", "[fluid][physics][outlet]") {
  Pulse packet;
  packet.packet_wavelength = 0.1;  // 2925 Hz
  packet.envelope = 0.08;          // 0.8 wavelength: narrow band (SPEC §8)
  const double a = std::sqrt(287.0 * 298.15), omega = 2 * pi * a / packet.packet_wavelength;
  const Result wall = run(FreeSlipWall{}, packet, TimeScheme::ssp_rk3, 0.4);
  for (double k_over_omega : {0.5, 2.0, 8.0}) {
    // K = sigma a (1 - M^2)/ell with ell = 1 m, M ~ 0: sigma = K/a.
    const double K = k_over_omega * omega;
    const Result lodi = run(RelaxedLodiOutlet({p0(), K / a, 1.0}), packet, TimeScheme::ssp_rk3, 0.4);
    const double R = std::abs(lodi.signed_peak / wall.signed_peak);
    const double theory = 1.0 / std::sqrt(1.0 + 4.0 / (k_over_omega * k_over_omega));
    INFO("K/omega = " << k_over_omega << ": |R| = " << R << ", theory " << theory << " (SPEC measured 0.257/0.728/0.975)");
    CHECK(R == Approx(theory).margin(0.03));
  }
}

TEST_CASE("relaxed LODI outlet holds the ambient pressure in a steady through-flow", "[fluid][physics][outlet]") {
  // Inlet U = 2 m/s at x = 0, LODI outlet at x = 0.5 m: at steady state dJ_in/dt = 0 means
  // p_b = p_inf exactly (the Riemann outlet with u_inf = 0 would sit rho a U ~ 660 Pa above it).
  Grid grid;
  grid.cells = {50, 1, 1};
  grid.spacing = Vec3(0.01, 1e-2, 1e-2);
  Gas::Params params;
  params.gravity.setZero();
  Boundaries b;
  const double p_inf = p0();
  b.set(Face::x_lower, MassFlowInlet({2.0, 2000.0, 0.0})).set(Face::x_upper, RelaxedLodiOutlet({p_inf, 0.58, 0.5}));
  Gas gas(grid, b, params);
  gas.set_uniform(rho0);
  const double dt = gas.max_stable_dt(0.25);
  while (gas.time() < 0.15) gas.step(dt);
  gas.compute_rates();
  const double offset = gas.boundary_pressure(Face::x_upper)[0] - p_inf;
  const double inflow = -gas.boundary_mass_flow(Face::x_lower), outflow = gas.boundary_mass_flow(Face::x_upper);
  INFO("outlet pressure - p_inf = " << offset << " Pa; mass flow in " << inflow << ", out " << outflow << " kg/s");
  // rho a U = 660 Pa is the scale of the error the relaxation removes; 1e-3 Pa = 1.5e-6 of it.
  CHECK(std::abs(offset) < 1e-3);
  CHECK(outflow == Approx(inflow).epsilon(1e-6));
  CHECK(inflow == Approx(2.0 * gas.density(0) * 1e-4).epsilon(1e-3));
}
