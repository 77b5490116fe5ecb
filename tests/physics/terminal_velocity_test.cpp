// A single sphere settling in still gas reaches its terminal velocity (SPEC §11): the particle ODE
// m dv/dt = f_drag - V_p grad p + m g is integrated with AB3, the forces coming from the library's
// InterphaseForces on a one-cell grid of 1 m^3 (eps = 1 - 2e-12, so Wen–Yu is Schiller–Naumann).
#include <fluidbed/coupling/interphase_forces.hpp>
#include <fluidbed/coupling/minimum_fluidization.hpp>
#include <fluidbed/drag/drag_law.hpp>
#include <fluidbed/integrate/adams_bashforth.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;

namespace {

struct Settling {
  double terminal_velocity;  // [m s^-1], positive downwards
  double reynolds;           // at the end
  double velocity_at_T;      // at t = T = v_t/g
};

bool within_print(double value, double printed, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::fabs(printed))) - (digits - 1));
  return std::fabs(value - printed) <= 0.5 * unit + 1e-12 * std::fabs(printed);
}

// Integrates from rest to t_end = 40 T with dt = T/400 (AB3: error ~ (dt/T)^3, far below 1e-6).
template <class Law>
Settling settle(double d, double rho_p, double T) {
  const double rho_g = 1.13, mu = 1.8e-5, g = 9.81;
  fluid::Grid grid;  // one 1 m^3 cell around the particle
  grid.origin = Vec3(-0.5, -0.5, -0.5);
  Matrix3X x = Matrix3X::Zero(3, 1), v = Matrix3X::Zero(3, 1);
  const ArrayX r = ArrayX::Constant(1, d / 2);
  voidage::TransferWeights w;
  voidage::ExactOverlap{}.build(grid, x, r, w);
  ArrayX eps, rho = ArrayX::Constant(1, rho_g);
  voidage::voidage_field(grid, w, voidage::sphere_volumes(r), eps);
  Matrix3X u = Matrix3X::Zero(3, 1), grad_p(3, 1);
  grad_p.col(0) = Vec3(0, -rho_g * g, 0);  // gas at rest: hydrostatic, g along -y
  const coupling::GasAtCells gas{&eps, &rho, &u, &grad_p, mu, grid.cell_volume()};
  const coupling::InterphaseForces<Law> kernel;
  const double m = rho_p * M_PI * d * d * d / 6;
  integrate::AdamsBashforth<3> stepper(3);
  const double dt = T / 400;
  Settling out{};
  const int steps = 16000;
  for (int n = 0; n < steps; ++n) {
    Matrix3X f = Matrix3X::Zero(3, 1), cell_f = Matrix3X::Zero(3, 1);
    kernel.apply(w, gas, v, r, f, cell_f);
    Vec3 a = f.col(0) / m + Vec3(0, -g, 0);
    stepper.advance(v.data(), a.data(), dt);
    if (n + 1 == 400) out.velocity_at_T = -v(1, 0);
  }
  out.terminal_velocity = -v(1, 0);
  out.reynolds = rho_g * d * out.terminal_velocity / mu;
  return out;
}

// Independent RK4 of the scalar Schiller–Naumann ODE, dv/dt = (1 - rho_g/rho_p) g - 18 mu
// (1 + 0.15 Re^0.687) v/(rho_p d^2), to t (buoyancy included, as in model A at rest).
double schiller_naumann_rk4(double d, double rho_p, double t) {
  const double rho_g = 1.13, mu = 1.8e-5, g = 9.81;
  auto rate = [&](double vel) {
    const double re = rho_g * d * vel / mu;
    return (1 - rho_g / rho_p) * g - 18 * mu * (1 + 0.15 * std::pow(re, 0.687)) * vel / (rho_p * d * d);
  };
  double vel = 0;
  const int n = 20000;
  const double h = t / n;
  for (int i = 0; i < n; ++i) {
    const double k1 = rate(vel), k2 = rate(vel + h / 2 * k1), k3 = rate(vel + h / 2 * k2), k4 = rate(vel + h * k3);
    vel += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return vel;
}

}  // namespace

TEST_CASE("terminal settling velocity with Wen-Yu at eps -> 1 (Schiller-Naumann), SPEC §11", "[physics]") {
  struct Case {
    double d, rho_p, v_t;
    int digits;
    double re;
    int re_digits;
  } cases[] = {{150e-6, 1000, 0.47855, 5, 4.506, 4},  // the paper's particle
               {1.2e-3, 1000, 4.640, 4, 349.6, 4},    // Müller / case B particle
               {50e-6, 2500, 0.17222, 5, 0, 0}};      // 50 um glass
  for (const auto& c : cases) {
    INFO("d = " << c.d << ", rho_p = " << c.rho_p);
    const double T = c.v_t / 9.81;
    const Settling s = settle<drag::WenYu>(c.d, c.rho_p, T);
    // The task's target is 1 %; the ODE's end state is the root of the force balance to ~1e-12,
    // so it must also match SPEC's printed digits (half a unit of the last one).
    CHECK(s.terminal_velocity == Approx(c.v_t).epsilon(0.01));
    CHECK(within_print(s.terminal_velocity, c.v_t, c.digits));
    if (c.re_digits) CHECK(within_print(s.reynolds, c.re, c.re_digits));
    // The root finder of coupling/minimum_fluidization.hpp (eps = 1 exactly) gives the same number;
    // the cell's eps = 1 - V_p/V_cell raises Wen-Yu's F by 3.65 V_p/V_cell (3.3e-9 at 1.2 mm).
    coupling::FluidizationCase fc;
    fc.diameter = c.d;
    fc.particle_density = c.rho_p;
    CHECK(coupling::terminal_velocity(drag::WenYu{}, fc) == Approx(s.terminal_velocity).epsilon(1e-8));
    // The transient: v(T) against an independent RK4 of the scalar ODE (AB3 with T/400: ~1e-7).
    CHECK(s.velocity_at_T == Approx(schiller_naumann_rk4(c.d, c.rho_p, T)).epsilon(1e-5));
  }
}

TEST_CASE("terminal velocity in the Stokes limit, SPEC §11 Stokes column", "[physics]") {
  // Stokes drag f = 3 pi mu d (u - v): v_t = (rho_p - rho_g) g d^2/(18 mu).
  const Settling a = settle<drag::Stokes>(150e-6, 1000, 0.07);
  CHECK(a.terminal_velocity == Approx((1000 - 1.13) * 9.81 * 150e-6 * 150e-6 / (18 * 1.8e-5)).epsilon(1e-9));
  CHECK(within_print(a.terminal_velocity, 0.6805, 4));
  const Settling b = settle<drag::Stokes>(50e-6, 2500, 0.02);
  CHECK(within_print(b.terminal_velocity, 0.18915, 5));
  // Beetstra also holds the isolated Stokes sphere (F -> 1): at Re 0.6 (50 um glass) its inertial
  // term adds ~5 % (v_t = 0.1807), so it settles between Stokes and Schiller-Naumann's 0.17222.
  const Settling c = settle<drag::Beetstra>(50e-6, 2500, 0.02);
  CHECK(c.terminal_velocity < b.terminal_velocity);
  CHECK(c.terminal_velocity > 0.17222);
  coupling::FluidizationCase glass;
  glass.diameter = 50e-6;
  glass.particle_density = 2500;
  // The root is at eps = 1; the cell's phi = V_p/V_cell = 6.5e-14 enters Beetstra's F through
  // 1.5 sqrt(phi) = 3.8e-7, hence 1e-6.
  CHECK(coupling::terminal_velocity(drag::Beetstra{}, glass) == Approx(c.terminal_velocity).epsilon(1e-6));
}
