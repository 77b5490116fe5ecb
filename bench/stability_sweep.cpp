// Largest stable time steps, measured, beside the theoretical limits (docs/stability.md):
//   1. one normal contact (sphere on a rigid wall, paper's particle; LSD and Hertz/Tsuji,
//      e = 1 and 0.986) per integrator (AB2, AB3, AB4, velocity Verlet, explicit Euler):
//      (a) an impact at 0.1716 m/s. "Stable": for 4 contact-onset phases the sphere separates,
//          stays finite and rebounds with 0 < e_num <= 1.05 e. Reported as steps per contact
//          t_c/dt (elastic Hertz t_c, damped LSD t_c) and as omega_peak dt, omega_peak the
//          linear frequency at the peak overlap (Hertz: omega_peak t_c = 4.0302, LSD: pi);
//      (b) a resting contact (gravity, equilibrium overlap, velocity kick of 1 % of omega
//          delta_eq). "Stable": the largest |delta - delta_eq| over the last quarter of 40000
//          steps is <= 1.02 x that over the first quarter and the contact never opens
//          (deviation < delta_eq / 2). Theory: the frozen-coefficient
//          oscillator lambda = omega(-zeta +- i sqrt(1 - zeta^2)) with zeta of the linearised
//          dashpot (LSD: zeta(e), SPEC §5.3; Hertz/Tsuji: alpha(e)/(2 sqrt(1.5))): AB-k by a
//          root test of its characteristic polynomial, Verlet by the spectral radius of its
//          (x, v, a) map (forces at x_{n+1}, v_{n+1/2}, as the engine), Euler omega dt <= 2 zeta.
//   2. the gas acoustics per flux x reconstruction x time scheme: grid-scale noise (1e-6
//      relative density) in a closed 16 x 16 box of the paper's cells; "stable": max |u| after
//      1500 steps <= 1e-2 m/s, above the a sqrt(sum (drho/rho)^2) = 2.7e-3 m/s that the
//      noise's acoustic energy allows in any cell, so only a growing mode crosses it. Beside the
//      stated limit of time_step_limit.hpp.
//   3. the drag relaxation of one cell (paper's gas and particles, Beetstra) at eps 0.36/0.40/0.45:
//      explicit AB3 and Euler (beta frozen, and beta from the law each step) against (6/11)/lambda
//      and 2/lambda (SPEC §6.1, §6.3); the exponential and backward-Euler steps of
//      coupling/drag_relaxation.hpp up to 1e4 x the AB3 limit. "Stable": slip error after
//      4000 steps below its initial value w_ss and never above 10 w_ss.
//   4. a small coupled bed (CoupledScene, SoundWaveRecipe, settled, gas through it at 0.5 U_mf):
//      largest dt with no RunAborted over 2 ms and max particle speed <= 0.05 m/s, max gas
//      speed <= 1 m/s; gas sub-stepped automatically, and with one gas step per particle step.
//      Beside it: the contact (resting Hertz, AB3), drag (coupled_guards.hpp) and gas CFL limits.
// The sweeps go up geometrically from a stable dt to the first failure, then bisect. They
// report that first failure: a scheme stable again above it would not be seen.
// Usage: bench_stability_sweep [--quick]   (tables, then a final JSON line; CPU seconds printed)
#include <fluidbed/contact/collision.hpp>
#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/contact/wall.hpp>
#include <fluidbed/coupling/drag_relaxation.hpp>
#include <fluidbed/coupling/minimum_fluidization.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/fluid/gas_solver.hpp>
#include <fluidbed/io/progress.hpp>
#include <fluidbed/scene/coupled_guards.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace fluidbed;
using cplx = std::complex<double>;

namespace {

double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

bool quick = false;
std::string json_contact, json_gas, json_drag, json_coupled;
void append(std::string& list, const std::string& entry) { list += (list.empty() ? "" : ",") + entry; }

// Largest x in [x0, ...) with stable(x): up by `factor` to the first failure, then `bisections`
// geometric bisections. Returns 0 if x0 itself fails, x_max if nothing fails below x_max.
double sweep_up(const std::function<bool(double)>& stable, double x0, double factor, int bisections, double x_max) {
  if (!stable(x0)) return 0.0;
  double lo = x0, hi = x0 * factor;
  while (stable(hi)) {
    lo = hi;
    hi *= factor;
    if (hi > x_max) return x_max;
  }
  for (int k = 0; k < bisections; ++k) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

// ---- theory: damped oscillator limits ---------------------------------------------------
// AB-k coefficients b_j of f_{n-j}.
std::vector<double> ab_coefficients(int k) {
  if (k == 1) return {1.0};
  if (k == 2) return {1.5, -0.5};
  if (k == 3) return {23.0 / 12, -16.0 / 12, 5.0 / 12};
  return {55.0 / 24, -59.0 / 24, 37.0 / 24, -9.0 / 24};
}
// Root condition of r^k - r^(k-1) - z sum_j b_j r^(k-1-j) (largest |root| <= 1).
bool ab_stable(int k, cplx z) {
  const std::vector<double> b = ab_coefficients(k);
  // Monic polynomial r^k + c_{k-1} r^{k-1} + ... + c_0, companion matrix.
  std::vector<cplx> c(static_cast<std::size_t>(k), 0.0);  // c[i] multiplies r^i
  c[static_cast<std::size_t>(k - 1)] = -1.0 - z * b[0];
  for (int j = 1; j < k; ++j) c[static_cast<std::size_t>(k - 1 - j)] = -z * b[static_cast<std::size_t>(j)];
  Eigen::MatrixXcd m = Eigen::MatrixXcd::Zero(k, k);
  for (int i = 1; i < k; ++i) m(i, i - 1) = 1.0;
  for (int i = 0; i < k; ++i) m(i, k - 1) = -c[static_cast<std::size_t>(i)];
  const Eigen::VectorXcd r = Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(m).eigenvalues();
  return r.cwiseAbs().maxCoeff() <= 1.0 + 1e-10;
}
// Velocity Verlet (kick-drift-kick, forces at x_{n+1} and v_{n+1/2}) on x'' = -w^2 x - 2 zeta w x'.
bool verlet_stable(double wdt, double zeta) {
  const double w = 1.0, dt = wdt;
  Eigen::Matrix3d map;
  for (int col = 0; col < 3; ++col) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    s[col] = 1.0;  // (x, v, a)
    const double vh = s[1] + 0.5 * dt * s[2];
    const double x1 = s[0] + dt * vh;
    const double a1 = -w * w * x1 - 2 * zeta * w * vh;
    map.col(col) = Eigen::Vector3d(x1, vh + 0.5 * dt * a1, a1);
  }
  return Eigen::EigenSolver<Eigen::Matrix3d>(map).eigenvalues().cwiseAbs().maxCoeff() <= 1.0 + 1e-9;
}
// Largest omega dt of the damped oscillator for integrator `name` (0: none).
double theory_limit(const std::string& name, double zeta) {
  std::function<bool(double)> ok;
  if (name == "explicit-Euler") return zeta > 0 ? 2 * zeta : 0.0;
  if (name == "AB2" && zeta == 0.0) return 0.0;  // |r| = 1 + (omega dt)^4/4 > 1 for every dt
  if (name == "velocity-Verlet")
    ok = [&](double x) { return verlet_stable(x, zeta); };
  else {
    const int k = name == "AB2" ? 2 : (name == "AB3" ? 3 : 4);
    const cplx l(-zeta, std::sqrt(1 - zeta * zeta));
    ok = [=](double x) { return ab_stable(k, x * l) && ab_stable(k, x * std::conj(l)); };
  }
  return sweep_up(ok, 1e-3, 1.05, 30, 10.0);
}

// ---- 1. single contact ------------------------------------------------------------------
constexpr double radius = 75e-6, impact_speed = 0.1716, lsd_stiffness = 700.0;
double particle_mass() { return particles::paper_material().density * sphere_volume(radius); }

template <class Model>
Model make_model() {
  typename Model::Params p;
  if constexpr (std::is_same_v<typename Model::NormalRole, contact::NormalHooke>) p.normal.stiffness = lsd_stiffness;
  return Model(p);
}
template <class Model>
constexpr bool is_lsd() {
  return std::is_same_v<typename Model::NormalRole, contact::NormalHooke>;
}

template <class Model>
typename Model::Coefficients wall_coefficients(const Model& model, double e) {
  particles::PairMaterial pair = particles::mix_with_rigid_wall(particles::paper_material());
  pair.restitution = e;
  return model.coefficients(pair);
}

template <class Model, class Motion>
bool impact_stable(const Model& model, const typename Model::Coefficients& c, double e, double dt) {
  for (int p = 0; p < 4; ++p) {
    contact::CollisionSetup s;
    s.with_wall = true;
    s.dt = dt;
    s.max_steps = 100000;
    s.first.radius = radius;
    s.first.mass = particle_mass();
    s.first.position = Vec3(0.0, 0.0, radius + impact_speed * dt * (3.0 + 0.25 * p));
    s.first.velocity = Vec3(0.0, 0.0, -impact_speed);
    try {
      const contact::CollisionResult r = contact::simulate_collision<Model, Motion>(model, c, s);
      if (!r.separated || !(r.restitution > 0.0 && r.restitution <= 1.05 * e)) return false;
    } catch (const RunAborted&) {
      return false;
    }
  }
  return true;
}

// Resting contact on the wall z = 0 under gravity -z; returns max|delta - delta_eq| over the
// last quarter / over the first quarter (steps after the kick).
template <class Model, class Motion>
double resting_growth(const Model& model, const typename Model::Coefficients& c, double delta_eq, double omega, double dt,
                      int steps) {
  const double m = particle_mass(), g = standard_gravity;
  const contact::PlaneWall wall{Vec3::Zero(), Vec3(0, 0, 1)};
  const double kick = 0.01 * delta_eq;  // amplitude of the kicked oscillation
  std::array<double, 3> x{0, 0, radius - delta_eq}, v{0, 0, omega * kick}, a{};
  auto force = [&]() {
    contact::PairGeometry geo;
    a = {0, 0, -g};
    if (contact::wall_contact(wall, Vec3(x[0], x[1], x[2]), Vec3(v[0], v[1], v[2]), Vec3::Zero(), radius, m, geo)) {
      const contact::ContactForce f = model.evaluate(geo, c, nullptr, dt);
      for (int k = 0; k < 3; ++k) a[static_cast<std::size_t>(k)] += f.force[k] / m;
    }
  };
  Motion motion;
  motion.resize(3);
  force();
  double first = 0.0, last = 0.0;
  for (int n = 0; n < steps; ++n) {
    motion.before_forces(x.data(), v.data(), a.data(), 3, dt);
    force();
    motion.after_forces(x.data(), v.data(), a.data(), 3, dt);
    const double dev = std::fabs(radius - x[2] - delta_eq);
    if (!std::isfinite(dev)) return 1e300;
    if (n < steps / 4) first = std::max(first, dev);
    if (n >= 3 * steps / 4) last = std::max(last, dev);
  }
  // A contact that opened (|delta - delta_eq| >= delta_eq / 2 = 50 x the kick) counts as unstable:
  // bouncing would otherwise cap the growth.
  if (std::max(first, last) >= 50.0 * kick) return 1e300;
  return last / first;
}

template <class Model, class Motion>
void contact_row(const char* model_name, double e) {
  const Model model = make_model<Model>();
  const auto c = wall_coefficients(model, e);
  const double m = particle_mass();
  // Impact: reference contact time and the peak-overlap frequency.
  double tc, omega_peak;
  if constexpr (is_lsd<Model>()) {
    tc = contact::linear_contact_time(lsd_stiffness, m, e);
    omega_peak = std::sqrt(lsd_stiffness / m);
  } else {
    tc = model.contact_time(c, radius, m, impact_speed);
    omega_peak = 4.0302 / model.contact_time(c, radius, m, impact_speed);  // sqrt(1.875) x 2.94328
  }
  const double dt_impact = sweep_up([&](double dt) { return impact_stable<Model, Motion>(model, c, e, dt); }, tc / 400.0,
                                    1.15, quick ? 5 : 9, tc * 4);
  // Resting contact: equilibrium overlap and linearised frequency and damping ratio.
  const double zeta_lsd = std::fabs(contact::damping_ratio_from_restitution(e));  // +0 at e = 1
  double delta_eq, omega, zeta;
  if constexpr (is_lsd<Model>()) {
    delta_eq = m * standard_gravity / lsd_stiffness;
    omega = std::sqrt(lsd_stiffness / m);
    zeta = zeta_lsd;
  } else {
    const particles::PairMaterial pair = particles::mix_with_rigid_wall(particles::paper_material());
    const double k = contact::hertz_stiffness(pair.effective_young_modulus, radius);
    delta_eq = std::pow(m * standard_gravity / k, 2.0 / 3.0);
    omega = std::sqrt(1.5 * k * std::sqrt(delta_eq) / m);
    zeta = std::sqrt(5.0) * zeta_lsd / (2.0 * std::sqrt(1.5));  // alpha/(2 sqrt 1.5), alpha = sqrt(5) zeta_lsd
  }
  const int steps = quick ? 8000 : 40000;
  const double wdt_rest =
      sweep_up([&](double wdt) { return resting_growth<Model, Motion>(model, c, delta_eq, omega, wdt / omega, steps) <= 1.02; },
               0.004, 1.2, quick ? 6 : 12, 4.0);
  const double theory = theory_limit(Motion::name, zeta);
  std::printf("%-5s %-5.3f %-16s | %9.2f %8.4f %8.2f | %8.5f %8.5f %8.5f %8.3f\n", model_name, e, Motion::name,
              dt_impact > 0 ? tc / dt_impact : 0.0, omega_peak * dt_impact, theory > 0 ? omega_peak * tc / theory : 0.0, zeta, wdt_rest, theory, theory > 0 ? wdt_rest / theory : 0.0);
  char entry[512];
  std::snprintf(entry, sizeof entry,
                "{\"model\":\"%s\",\"e\":%.3f,\"integrator\":\"%s\",\"impact_min_steps_per_contact\":%.4g,"
                "\"impact_omega_peak_dt\":%.4g,\"zeta\":%.5g,\"resting_omega_dt\":%.5g,\"theory_omega_dt\":%.5g}",
                model_name, e, Motion::name, dt_impact > 0 ? tc / dt_impact : 0.0, omega_peak * dt_impact, zeta, wdt_rest,
                theory);
  append(json_contact, entry);
}

template <class Model>
void contact_rows(const char* name, double e) {
  contact_row<Model, integrate::MultistepMotion<2>>(name, e);
  contact_row<Model, integrate::MultistepMotion<3>>(name, e);
  contact_row<Model, integrate::MultistepMotion<4>>(name, e);
  contact_row<Model, integrate::VelocityVerletMotion>(name, e);
  contact_row<Model, integrate::ExplicitEulerMotion>(name, e);
}

// ---- 2. gas acoustics -------------------------------------------------------------------
template <class Flux, class Recon>
double gas_noise(double courant, fluid::TimeScheme scheme, int steps) {
  fluid::Grid grid;
  grid.cells = {16, 16, 1};
  grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  using Gas = fluid::GasSolver<Flux, Recon, fluid::Inviscid>;
  typename Gas::Params params;
  params.gravity.setZero();
  Gas gas(grid, fluid::all_faces(fluid::FreeSlipWall{}), params);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1e-6, 1e-6);
  ArrayX rho(grid.cell_count());
  for (Index c = 0; c < rho.size(); ++c) rho[c] = 1.13 * (1.0 + noise(rng));
  gas.set_primitive(rho, Matrix3X::Zero(3, grid.cell_count()));
  const double dt = courant / (gas.eos().sound_speed() * (1.0 / 0.45e-3 + 1.0 / 0.6e-3));
  // Advanced here (not by step(), whose dt guard would refuse the unstable side).
  integrate::AdamsBashforth<3> ab3(gas.conserved().size());
  try {
    for (int n = 0; n < steps; ++n) {
      if (scheme == fluid::TimeScheme::adams_bashforth3) {
        gas.compute_rates();
        ab3.advance(gas.conserved().data(), gas.rates().data(), dt);
      } else {
        const ArrayX q0 = gas.conserved();
        gas.compute_rates();
        gas.conserved() += dt * gas.rates();
        gas.compute_rates();
        gas.conserved() = 0.75 * q0 + 0.25 * (gas.conserved() + dt * gas.rates());
        gas.compute_rates();
        gas.conserved() = (1.0 / 3.0) * q0 + (2.0 / 3.0) * (gas.conserved() + dt * gas.rates());
      }
    }
    gas.compute_rates();
  } catch (const RunAborted&) {
    return 1e300;
  }
  double umax = 0.0;
  for (Index c = 0; c < grid.cell_count(); ++c) umax = std::max(umax, gas.velocity(c).norm());
  return std::isfinite(umax) ? umax : 1e300;
}

template <class Flux, class Recon>
void gas_row(fluid::TimeScheme scheme) {
  const double stated = fluid::acoustic_cfl_limit<Recon>(scheme);
  const int steps = quick ? 300 : 1500;
  const double found = sweep_up([&](double c) { return gas_noise<Flux, Recon>(c, scheme, steps) <= 1e-2; }, 0.6 * stated,
                                1.1, quick ? 3 : 6, 6.0);
  std::printf("%-8s %-18s %-18s | %8.4f %8.4f %8.3f\n", Flux::name, Recon::name, fluid::time_scheme_name(scheme), stated,
              found, found / stated);
  char entry[300];
  std::snprintf(entry, sizeof entry,
                "{\"flux\":\"%s\",\"reconstruction\":\"%s\",\"time\":\"%s\",\"stated_cfl\":%.4g,\"measured_cfl\":%.4g}",
                Flux::name, Recon::name, fluid::time_scheme_name(scheme), stated, found);
  append(json_gas, entry);
}

template <class Flux>
void gas_rows() {
  for (auto scheme : {fluid::TimeScheme::adams_bashforth3, fluid::TimeScheme::ssp_rk3}) {
    gas_row<Flux, fluid::FirstOrder>(scheme);
    gas_row<Flux, fluid::Muscl<fluid::VanLeer>>(scheme);
    if (quick) continue;
    gas_row<Flux, fluid::Muscl<fluid::Minmod>>(scheme);
    gas_row<Flux, fluid::Muscl<fluid::Unlimited>>(scheme);
  }
}

// ---- 3. drag relaxation ----------------------------------------------------------------
struct DragCell {
  double eps, rho_g = 1.13, mu = 1.8e-5, rho_p = 1000.0, d = 150e-6, g = standard_gravity;
  double a_g() const { return eps * rho_g; }
  double a_s() const { return (1 - eps) * rho_p; }
  // Other forces: the mixture's pressure gradient -dp/dy = rho_m g on both phases, and gravity.
  double source() const { return eps * (1 - eps) * (rho_p - rho_g) * g; }
  double beta_of(double w) const {
    return drag::beta(drag::Beetstra{}, eps, drag::superficial_reynolds(rho_g, d, eps, std::fabs(w), mu), mu, d);
  }
  double steady_slip() const {
    coupling::FluidizationCase fc;
    return coupling::minimum_fluidization_velocity(drag::Beetstra{}, eps, fc) / eps;
  }
};

enum class DragStep { ab3, euler, exact, backward_euler };

bool drag_stable(const DragCell& cell, DragStep method, double beta_frozen, double dt) {
  const double w_ss = beta_frozen > 0 ? cell.source() / beta_frozen : cell.steady_slip();
  const int steps = quick ? 1000 : 4000;
  integrate::AdamsBashforth<3> ab3(2);
  double y[2] = {0.0, 0.0};
  for (int n = 0; n < steps; ++n) {
    const double w = y[0] - y[1];
    const double b = beta_frozen > 0 ? beta_frozen : cell.beta_of(w);
    if (method == DragStep::ab3 || method == DragStep::euler) {
      const double rate[2] = {(-b * w + cell.source()) / cell.a_g(), (b * w - cell.source()) / cell.a_s()};
      if (method == DragStep::ab3)
        ab3.advance(y, rate, dt);
      else
        for (int k = 0; k < 2; ++k) y[k] += dt * rate[k];
    } else {
      const coupling::TwoPhaseCell tc{cell.a_g(), cell.a_s(), b};
      coupling::SlipState s;
      s.gas_velocity = Vec3(0, y[0], 0);
      s.solids_velocity = Vec3(0, y[1], 0);
      s.gas_source = Vec3(0, cell.source(), 0);
      s.solids_source = Vec3(0, -cell.source(), 0);
      const coupling::RelaxedSlip r =
          method == DragStep::exact ? coupling::relax_slip_exactly(tc, s, dt) : coupling::relax_slip_backward_euler(tc, s, dt);
      y[0] = r.gas_velocity[1];
      y[1] = r.solids_velocity[1];
    }
    if (!std::isfinite(y[0]) || std::fabs(y[0] - y[1] - w_ss) > 10 * w_ss) return false;
  }
  return std::fabs(y[0] - y[1] - w_ss) < w_ss;
}

void drag_rows() {
  const char* names[4] = {"explicit AB3", "explicit Euler", "exponential", "backward Euler"};
  for (double eps : {0.36, 0.40, 0.45}) {
    DragCell cell;
    cell.eps = eps;
    const double w_ss = cell.steady_slip(), beta = cell.beta_of(w_ss);
    const double lambda = beta * (1 / cell.a_g() + 1 / cell.a_s());
    for (int m = 0; m < 4; ++m) {
      const DragStep method = static_cast<DragStep>(m);
      const double theory = m == 0 ? (6.0 / 11.0) / lambda : (m == 1 ? 2.0 / lambda : 1e300);
      const double top = 1e4 * (6.0 / 11.0) / lambda;
      const double frozen =
          sweep_up([&](double dt) { return drag_stable(cell, method, beta, dt); }, 0.05 / lambda, 1.2, quick ? 5 : 12, top);
      const double law =
          sweep_up([&](double dt) { return drag_stable(cell, method, 0.0, dt); }, 0.05 / lambda, 1.2, quick ? 5 : 12, top);
      char theory_text[32];
      if (m < 2)
        std::snprintf(theory_text, sizeof theory_text, "%.4e", theory);
      else
        std::snprintf(theory_text, sizeof theory_text, "none");
      std::printf("%.2f  %-15s | %.4e %.4e | %.4e  %-11s %s\n", eps, names[m], beta, lambda, frozen, theory_text,
                  law >= top ? ">= 1e4 x AB3 limit" : "");
      if (m < 2) std::printf("%*s law-beta dt %.4e (lambda dt %.4f)\n", 24, "", law, law * lambda);
      char entry[300];
      std::snprintf(entry, sizeof entry,
                    "{\"eps\":%.2f,\"method\":\"%s\",\"beta\":%.5g,\"lambda\":%.5g,\"dt_frozen_beta\":%.5g,"
                    "\"dt_law_beta\":%.5g,\"theory_dt\":%.5g}",
                    eps, names[m], beta, lambda, frozen, law, m < 2 ? theory : -1.0);
      append(json_drag, entry);
    }
  }
}

// ---- 4. coupled bed ---------------------------------------------------------------------
using Recipe = scene::SoundWaveRecipe;
using Scene = scene::CoupledScene<Recipe>;

struct BedSetup {
  scene::SoundWaveConfig config;
  particles::ParticleStore store;
};

std::unique_ptr<Scene> make_bed_scene(const BedSetup& bed, double dt, int gas_substeps) {
  const scene::SoundWaveBed<Recipe> layout(bed.config);
  particles::MaterialTable table;
  table.add(bed.config.material);
  Scene::Params params;
  params.dem.dt = dt;
  params.dem.dt_guard.enabled = false;  // the sweep goes past it on purpose
  params.dem.check_every_steps = 50;
  params.gas_substeps = gas_substeps;
  params.viscosity = bed.config.viscosity;
  params.gas.viscosity.viscosity = bed.config.viscosity;
  fluid::Boundaries bc;
  bc.set_axis(0, fluid::Periodic{});
  fluid::MassFlowInlet::Params inlet;
  inlet.target_superficial_velocity = 0.5 * bed.config.minimum_fluidization_velocity;
  inlet.initial_superficial_velocity = inlet.target_superficial_velocity;
  inlet.ramp_rate = 1.0;
  bc.set(fluid::Face::y_lower, fluid::MassFlowInlet(inlet));
  fluid::RiemannOutlet::Params outlet;
  outlet.ambient_pressure = bed.config.ambient_pressure();
  outlet.far_field_velocity = inlet.target_superficial_velocity;
  bc.set(fluid::Face::y_upper, fluid::RiemannOutlet(outlet));
  auto s = std::make_unique<Scene>(bed.store, table, layout.domain(), layout.grid(), bc, params);
  s->gas().set_hydrostatic(bed.config.ambient_pressure(), Vec3(0.0, layout.domain().upper[1], 0.0));
  return s;
}

// "" when stable, else what stopped it.
std::string bed_run(const BedSetup& bed, double dt, int gas_substeps) {
  try {
    auto s = make_bed_scene(bed, dt, gas_substeps);
    const long long steps = std::max<long long>(200, std::llround((quick ? 5e-4 : 2e-3) / dt));
    scene::CoupledRunGuard guard;
    guard.every_steps = 25;
    guard.max_particle_speed = 0.05;
    guard.max_gas_speed = 1.0;
    guard.abort_below_floor = false;
    for (long long n = 0; n < steps; ++n) {
      s->step();
      scene::guard_coupled_step(*s, guard);
    }
    scene::check_coupled_state(scene::coupled_state_view(*s, guard), guard);
  } catch (const RunAborted& e) {
    return std::string("RunAborted: ") + e.what();
  } catch (const InvalidParameter& e) {
    return std::string("InvalidParameter: ") + e.what();
  }
  return "";
}

void coupled_rows() {
  BedSetup bed;
  bed.config.particles = quick ? 150 : 400;
  bed.config.cells_x = 2;
  bed.config.cells_y = 10;
  io::Progress quiet(false);
  const double t0 = cpu_seconds();
  const scene::SoundWaveBed<Recipe> layout(bed.config);
  bed.store = layout.settle(quiet);
  const double settle_cpu = cpu_seconds() - t0;
  // Predicted limits: the stiffest resting pair contact (AB3), the drag guard, the gas CFL.
  auto probe = make_bed_scene(bed, 3.25e-7, 0);
  probe->step();
  const auto& p = probe->particles();
  const particles::PairMaterial pair = particles::mix(bed.config.material, bed.config.material);
  double omega_max = 0.0;
  for (Index i = 0; i < p.size(); ++i)
    for (Index j = i + 1; j < p.size(); ++j) {
      const Vec3 d = probe->dem().domain().minimum_image(p.position.col(j) - p.position.col(i));
      const double overlap = p.radius(i) + p.radius(j) - d.norm();
      if (overlap <= 0) continue;
      const double R = p.radius(i) * p.radius(j) / (p.radius(i) + p.radius(j));
      const double mstar = p.mass(i) * p.mass(j) / (p.mass(i) + p.mass(j));
      const double k = contact::hertz_stiffness(pair.effective_young_modulus, R);
      omega_max = std::max(omega_max, std::sqrt(1.5 * k * std::sqrt(overlap) / mstar));
    }
  const double dt_contact = 0.7236 / omega_max;
  ArrayX density;
  probe->gas().fill_density(density);
  scene::DragStiffnessInputs in;
  in.voidage = &probe->gas().voidage();
  in.gas_density = &density;
  scene::smallest_particle(p, in.diameter, in.particle_density);
  const scene::DragStiffness stiff = scene::stiffest_drag_cell(drag::Beetstra{}, in, 0.1);
  const double dt_drag = (6.0 / 11.0) / stiff.rate;
  const double dt_gas = probe->gas().max_stable_dt(probe->gas().cfl_limit());
  std::printf("bed: %lld particles, %lld x %lld cells, settled in %.1f s CPU; min eps %.3f (cell %lld)\n",
              static_cast<long long>(p.size()), static_cast<long long>(bed.config.cells_x),
              static_cast<long long>(bed.config.cells_y), settle_cpu, probe->voidage_report().min_voidage,
              static_cast<long long>(probe->voidage_report().min_cell));
  std::printf("predicted: contact 0.7236/omega_max = %.3e s (omega_max %.3e 1/s), drag (6/11)/lambda = %.3e s "
              "(lambda %.3e 1/s at eps %.3f), gas CFL %.3e s\n",
              dt_contact, omega_max, dt_drag, stiff.rate, stiff.voidage, dt_gas);
  for (int substeps : {0, 1}) {
    std::string why;
    const double found = sweep_up(
        [&](double dt) {
          why = bed_run(bed, dt, substeps);
          return why.empty();
        },
        1e-7, 1.4, quick ? 3 : 7, 1e-4);
    const std::string at_fail = bed_run(bed, found * 1.05, substeps);
    const double ratios[3] = {found / dt_contact, found / dt_drag, found / dt_gas};
    std::printf("gas sub-steps %-4s | largest stable dt %.3e s = %.2f x contact, %.2f x drag, %.2f x gas CFL limit\n",
                substeps == 0 ? "auto" : "1", found, ratios[0], ratios[1], ratios[2]);
    std::printf("    at 1.05 x: %s\n", at_fail.empty() ? "(stable: the failure above was not monotone)" : at_fail.substr(0, 300).c_str());
    char entry[400];
    std::snprintf(entry, sizeof entry,
                  "{\"particles\":%lld,\"gas_substeps\":\"%s\",\"dt_found\":%.4g,\"dt_contact\":%.4g,\"dt_drag\":%.4g,"
                  "\"dt_gas_cfl\":%.4g}",
                  static_cast<long long>(p.size()), substeps == 0 ? "auto" : "1", found, dt_contact, dt_drag, dt_gas);
    append(json_coupled, entry);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0)
      quick = true;
    else {
      std::fprintf(stderr, "usage: %s [--quick]\n", argv[0]);
      return 2;
    }
  }
  const double start = cpu_seconds();
  std::printf("1. One normal wall contact, paper's particle (d 150 um); impact at %.4f m/s; LSD k = %.0f N/m\n",
              impact_speed, lsd_stiffness);
  std::printf("                       | impact: min steps  omega_pk  theory   | resting contact:\n");
  std::printf("model e     integrator | per contact  x dt    steps/tc | zeta     omega dt  theory   ratio\n");
  contact_rows<contact::LinearSpringDashpot>("LSD", 1.0);
  contact_rows<contact::LinearSpringDashpot>("LSD", 0.986);
  contact_rows<contact::HertzFrictionless>("Hertz", 1.0);
  contact_rows<contact::HertzFrictionless>("Hertz", 0.986);
  const double t1 = cpu_seconds();
  std::printf("\n2. Gas acoustics, C = (|u|+a) dt (1/dx + 1/dy), 16 x 16 closed box of 0.45 x 0.6 mm cells\n");
  std::printf("flux     reconstruction     time               | stated   measured ratio\n");
  gas_rows<fluid::Rusanov>();
  gas_rows<fluid::Hll>();
  const double t2 = cpu_seconds();
  std::printf("\n3. Drag relaxation of one cell, Beetstra, paper's gas and particles, from rest to the U_mf slip\n");
  std::printf("eps   method          | beta       lambda     | dt (frozen beta) theory\n");
  drag_rows();
  const double t3 = cpu_seconds();
  std::printf("\n4. Coupled bed (SoundWaveRecipe: Hertz-Mindlin-Tsuji, AB3, Beetstra, exact overlap), gas at 0.5 U_mf\n");
  coupled_rows();
  const double t4 = cpu_seconds();
  std::printf("\nCPU seconds: contacts %.1f, gas %.1f, drag %.1f, coupled %.1f, total %.1f\n", t1 - start, t2 - t1, t3 - t2,
              t4 - t3, t4 - start);
  std::printf("{\"benchmark\":\"stability_sweep\",\"quick\":%s,\"cpu_seconds\":%.2f,\"contact\":[%s],\"gas\":[%s],"
              "\"drag\":[%s],\"coupled\":[%s]}\n",
              quick ? "true" : "false", t4 - start, json_contact.c_str(), json_gas.c_str(), json_drag.c_str(),
              json_coupled.c_str());
  return 0;
}
