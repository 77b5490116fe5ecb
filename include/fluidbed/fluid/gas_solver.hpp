// The compressible, isothermal, volume-averaged gas of model A (SPEC §3.1; the paper's eqs. 4-5
// with eq. 5 corrected, SPEC §0 item 1), solved by finite volumes on a structured grid:
//   d(eps rho)/dt   + div(eps rho u)     = 0
//   d(eps rho u)/dt + div(eps rho u u)   = -eps grad p + eps rho g + div(eps tau) + f_ext
//   p = a^2 rho (eos.hpp); f_ext = external_force_density() [N m^-3] (the coupling writes the drag
//   reaction -S there; positive pushes the gas along +axis); g = Params::gravity.
// Conserved block: one contiguous ArrayX of 4 C values, (eps rho) for the C interior cells
// (Grid::linear order) followed by the x, y and z momentum blocks, so AdamsBashforth<3> advances
// it in one call. eps is a per-cell field the caller may overwrite before each compute_rates();
// rho = (eps rho)/eps, so gas mass is conserved exactly when eps changes.
// Well-balanced discretisation: the pressure and gravity force of axis a in cell i is
//   eps_i [ p_i (H_a - 1/H_a) - (P_+ - P_-) ] / dx_a,   H_a = exp(g_a dx_a / (2 a^2)),
// with P_+- the face pressures of the numerical flux (flux.hpp, whose eps_f P term is taken back
// out of the momentum flux) and p_i (H - 1/H)/dx gravity on the cell's hydrostatic profile
// p_i exp(g.(x - x_i)/a^2); density is reconstructed on the same profile, so at rest the face
// pressures are p_i H^+-1 and a gas at rest with any eps(x) and gravity is steady to round-off
// (SPEC §3.1 check); a uniform p gives no force for any eps(x). The mass and advective fluxes
// use the face voidage eps_f = (eps_L + eps_R)/2.
// Pressure partition (model A): the particles in cell i feel -(1 - eps_i)(P_+ - P_-)/dx per unit
// volume (pressure_gradient(), sampled by coupling/interphase_forces.hpp), so gas and particles
// together feel -(P_+ - P_-)/dx, which telescopes to the boundary pressures: gas + particle
// momentum is conserved to round-off, and each cell's pressure force is shared eps_i : 1 - eps_i
// (tests/physics/pressure_partition_test.cpp). The earlier conservative form (flux eps_f P_f,
// source p_i grad eps with face eps) did not telescope with any per-cell solid force.
// On a collapsed axis (one cell) there is no flux and gravity acts as eps rho g_a.
// Checks: tests/physics/gas_*_test.cpp and tests/unit/fluid/*_test.cpp; docs/gas-solver.md.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/boundary.hpp>
#include <fluidbed/fluid/eos.hpp>
#include <fluidbed/fluid/face_sweep.hpp>
#include <fluidbed/fluid/flux.hpp>
#include <fluidbed/fluid/gas_fields.hpp>
#include <fluidbed/fluid/ghost_cells.hpp>
#include <fluidbed/fluid/grid.hpp>
#include <fluidbed/fluid/padded_layout.hpp>
#include <fluidbed/fluid/reconstruction.hpp>
#include <fluidbed/fluid/time_step_limit.hpp>
#include <fluidbed/fluid/viscous.hpp>
#include <fluidbed/integrate/adams_bashforth.hpp>
#include <fluidbed/integrate/history_checkpoint.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

namespace fluidbed::fluid {

template <class Flux = Rusanov, class Reconstruction = Muscl<VanLeer>, class Viscosity = NewtonianViscosity,
          class Eos = IsothermalIdealGas>
class GasSolver {
 public:
  struct Params {
    typename Eos::Params eos{};
    typename Viscosity::Params viscosity{};
    Vec3 gravity = Vec3(0.0, -standard_gravity, 0.0);  // g [m s^-2]
    TimeScheme time_scheme = TimeScheme::adams_bashforth3;
    // step(dt) takes this many integration steps of dt/substeps (eps and the external force held):
    // lets the gas follow a particle dt above its own limit (e.g. the paper's 3.25e-7 s in 2-D).
    int substeps = 1;
    void validate() const {
      eos.validate();
      viscosity.validate();
      require_in_range("substeps", substeps, 1, 1000);
      for (int a = 0; a < 3; ++a) require_finite(std::string("gravity.") + "xyz"[a], gravity[a]);
    }
  };

  GasSolver(const Grid& grid, const Boundaries& boundaries, const Params& params = Params{})
      : grid_(grid), params_(validated(params)), eos_(params.eos), viscosity_(params.viscosity) {
    grid_.validate();
    layout_ = PaddedLayout(grid_, 2);
    a2_ = eos_.sound_speed_squared();
    a_ = eos_.sound_speed();
    ghosts_ = GhostCells(layout_, grid_, boundaries, a2_, params_.gravity);
    const Index C = grid_.cell_count();
    fields_.resize(layout_.size());
    conserved_.setZero(4 * C);
    rates_.setZero(4 * C);
    voidage_.setOnes(C);
    external_.setZero(3, C);
    gradient_.setZero(3, C);
    history_.resize(4 * C);
    aux_.setZero(ghosts_.aux_size());
    aux_rate_.setZero(ghosts_.aux_size());
    aux_history_.resize(ghosts_.aux_size());
    ghosts_.initial_aux(aux_.data());
    for (int a = 0; a < 3; ++a) {
      inv_dx_[a] = 1.0 / grid_.spacing[a];
      if (layout_.active[a]) {
        sum_inv_dx_ += inv_dx_[a];
        sum_inv_dx2_ += inv_dx_[a] * inv_dx_[a];
      }
    }
    sweep_ = FaceSweep<Flux, Reconstruction, Viscosity>(layout_, grid_, a2_, params_.gravity, viscosity_);
    face_slot_.fill(-1);
    const auto& faces = ghosts_.faces();
    for (std::size_t n = 0; n < faces.size(); ++n) {
      face_slot_[static_cast<int>(faces[n].face)] = static_cast<int>(n);
      boundary_pressure_.push_back(ArrayX::Zero(faces[n].face_cells));
      boundary_mass_flux_.push_back(ArrayX::Zero(faces[n].face_cells));
    }
  }

  // ---- state -------------------------------------------------------------------------------
  // Uniform density [kg m^-3] and velocity [m s^-1] on the current voidage.
  void set_uniform(real density, const Vec3& velocity = Vec3::Zero()) {
    require_positive("density", density);
    for (int d = 0; d < 3; ++d) require_finite(std::string("velocity.") + "xyz"[d], velocity[d]);
    set_from([&](Index) { return density; }, [&](Index) { return velocity; });
  }
  // Gas at rest in hydrostatic balance: p(x) = p_ref exp(g.(x - x_ref)/a^2) [Pa], on the
  // current voidage.
  void set_hydrostatic(real reference_pressure, const Vec3& reference_point) {
    require_positive("reference_pressure", reference_pressure);
    set_from(
        [&](Index c) {
          const auto t = grid_.triple(c);
          const Vec3 x = grid_.cell_centre(t[0], t[1], t[2]);
          return eos_.density(reference_pressure) * std::exp(params_.gravity.dot(x - reference_point) / a2_);
        },
        [](Index) { return Vec3::Zero(); });
  }
  // Per-cell density (C values) and velocity (3 x C).
  void set_primitive(const ArrayX& density, const Matrix3X& velocity) {
    const Index C = grid_.cell_count();
    if (density.size() != C) throw InvalidParameter("density size", double(density.size()), std::to_string(C));
    if (velocity.cols() != C) throw InvalidParameter("velocity columns", double(velocity.cols()), std::to_string(C));
    for (Index c = 0; c < C; ++c) require_positive("density", density[c]);
    set_from([&](Index c) { return density[c]; }, [&](Index c) { return Vec3(velocity.col(c)); });
  }
  // eps per interior cell, in (0, 1]; checked by every compute_rates().
  void set_voidage(const ArrayX& eps) {
    if (eps.size() != grid_.cell_count())
      throw InvalidParameter("voidage size", double(eps.size()), std::to_string(grid_.cell_count()));
    for (Index c = 0; c < eps.size(); ++c) require_in_range("voidage", eps[c], 0.0, 1.0, true, false);
    voidage_ = eps;
  }
  ArrayX& voidage() { return voidage_; }
  const ArrayX& voidage() const { return voidage_; }
  Matrix3X& external_force_density() { return external_; }
  const Matrix3X& external_force_density() const { return external_; }

  ArrayX& conserved() { return conserved_; }
  const ArrayX& conserved() const { return conserved_; }
  const ArrayX& rates() const { return rates_; }

  real density(Index c) const { return conserved_[c] / voidage_[c]; }
  Vec3 velocity(Index c) const {
    const Index C = grid_.cell_count();
    return Vec3(conserved_[C + c], conserved_[2 * C + c], conserved_[3 * C + c]) / conserved_[c];
  }
  real pressure(Index c) const { return eos_.pressure(density(c)); }
  void fill_density(ArrayX& out) const { out = conserved_.head(grid_.cell_count()) / voidage_; }
  void fill_pressure(ArrayX& out) const { out = a2_ * conserved_.head(grid_.cell_count()) / voidage_; }
  void fill_velocity(Matrix3X& out) const {
    const Index C = grid_.cell_count();
    out.resize(3, C);
    for (int d = 0; d < 3; ++d) out.row(d) = (conserved_.segment((d + 1) * C, C) / conserved_.head(C)).matrix().transpose();
  }
  // grad p at cell centres [Pa m^-1] from the face pressures of the last compute_rates():
  // (P_{i+1/2} - P_{i-1/2})/dx per active axis (0 on a collapsed one). The gas's pressure force
  // is -eps_i times it, the particles' -(1 - eps_i) times it: together -grad p (see above).
  const Matrix3X& pressure_gradient() const { return gradient_; }
  // Gas mass in the domain [kg].
  real total_mass() const {
    real sum = 0.0;
    for (Index c = 0; c < grid_.cell_count(); ++c) sum += conserved_[c];
    return sum * grid_.cell_volume();
  }

  // Face pressures [Pa] and outward mass flow [kg s^-1] of a boundary face (last compute_rates()).
  const ArrayX& boundary_pressure(Face face) const { return boundary_pressure_[slot(face)]; }
  real boundary_mass_flow(Face face) const {
    const std::size_t n = slot(face);
    const int a = face_axis(face);
    const real area = grid_.cell_volume() * inv_dx_[a];
    return (face_is_upper(face) ? 1.0 : -1.0) * boundary_mass_flux_[n].sum() * area;
  }

  // ---- time stepping -----------------------------------------------------------------------
  void compute_rates() { compute_rates_at(time_); }

  // OpenMP threads of the face sweeps (fluid/face_sweep.hpp: bands of y rows) on grids of at
  // least `min_cells` interior cells; smaller grids stay on one thread. The rates are the same
  // bits for any count. The default is where two threads began to pay on the 2-core VM of
  // docs/gas-solver.md "Threads" (a 3-D grid of 32^3 cells was about 40 % slower on two, 48^3
  // 10-25 % faster): waking the second thread and the viscous bands' two barriers cost about
  // 50 us per rate evaluation there, more than the whole evaluation of case 1's 2,496 cells.
  static constexpr Index default_parallel_cells = 100000;
  void set_threads(int threads, Index min_cells = default_parallel_cells) {
    require_in_range("threads", threads, 1, 1024);
    require_non_negative("min_cells", double(min_cells));
    threads_ = threads;
    parallel_cells_ = min_cells;
  }
  int threads() const { return threads_; }

  // Largest stable C = s dt sum(1/dx) of this scheme and integrator (time_step_limit.hpp).
  real cfl_limit() const { return acoustic_cfl_limit<Reconstruction>(params_.time_scheme); }
  // One integration step's dt (a step(dt) may be Params::substeps of them) from the acoustic
  // CFL number `cfl` <= cfl_limit() for the current state, reduced for viscosity.
  real max_stable_dt(real cfl) const {
    require_in_range("cfl", cfl, 0.0, cfl_limit(), true, false);
    real speed2 = 0.0, rho_min = std::numeric_limits<real>::infinity();
    for (Index c = 0; c < grid_.cell_count(); ++c) {
      speed2 = std::max(speed2, velocity(c).squaredNorm());
      rho_min = std::min(rho_min, density(c));
    }
    return dt_for(cfl, std::sqrt(speed2) + a_, rho_min);
  }
  // Checks one integration step of dt against the stability limit for the state of the last
  // compute_rates(). Before the first step a violation is bad input (InvalidParameter on dt); once
  // running, it means the gas sped up beyond what dt resolves (RunAborted naming the fastest cell).
  void check_time_step(real dt) const {
    require_positive("dt", dt);
    const real limit = dt_for(cfl_limit(), max_speed_, min_density_);
    if (dt <= limit) return;
    std::ostringstream why;
    why.precision(6);
    why << "the " << time_scheme_name(params_.time_scheme) << " stability limit of " << Flux::name << " with "
        << Reconstruction::name << ": (|u|+a) dt sum(1/dx) <= " << cfl_limit() << " at max(|u|+a) = " << max_speed_
        << " m/s";
    std::ostringstream bound;
    bound.precision(6);
    bound << limit;
    if (step_ == 0)
      throw InvalidParameter("dt", dt, "(0, " + bound.str() + "] s, " + why.str() + " (a larger dt needs Params::substeps or SSP-RK3)");
    Index fastest = 0;
    for (Index c = 1; c < grid_.cell_count(); ++c)
      if (velocity(c).squaredNorm() > velocity(fastest).squaredNorm()) fastest = c;
    std::ostringstream detail;
    detail.precision(6);
    detail << "dt = " << dt << " s exceeds " << limit << " s, " << why.str();
    throw RunAborted(step_, cell_name(fastest), "gas speed [m/s]", velocity(fastest).norm(), detail.str());
  }
  // One step of dt: Params::substeps integration steps of rates, dt check, AB3 (or SSP-RK3,
  // Params::time_scheme) advance, boundary states and state checks. step_count() counts the
  // integration steps.
  void step(real dt) {
    require_positive("dt", dt);
    const real h = dt / params_.substeps;
    for (int s = 0; s < params_.substeps; ++s) {
      if (params_.time_scheme == TimeScheme::ssp_rk3) {
        step_ssp_rk3(h);
        continue;
      }
      compute_rates();
      ab3_advance(h);
    }
  }
  // step(dt) whose first integration step reuses the rates of the last compute_rates() with the
  // external force density as it is now: one rate evaluation fewer, the same bits as step(dt).
  // For a caller that computed the rates at t_n with no external force to read the pressure
  // gradient, then set the force (CoupledScene, steps 3 and 5). The caller vouches that the
  // state and voidage are those of that call; the clock and the zero force are checked, and
  // without them (or with SSP-RK3) this is step(dt).
  void step_reusing_rates(real dt) {
    require_positive("dt", dt);
    if (!(rates_without_force_ && rates_step_ == step_ && rates_time_ == time_) ||
        params_.time_scheme != TimeScheme::adams_bashforth3) {
      step(dt);
      return;
    }
    const real h = dt / params_.substeps;
    add_external_to_rates();
    ab3_advance(h);
    for (int s = 1; s < params_.substeps; ++s) {
      compute_rates();
      ab3_advance(h);
    }
  }
  // For a caller that advances conserved() itself from rates() (e.g. with the particles' AB3):
  // advances the boundary states (LODI invariants) and the clock, checks the new state.
  void end_step(real dt) {
    check_time_step(dt);
    advance_boundaries_and_finish(dt);
  }
  // Forgets the AB3 history (call after changing dt).
  void reset_history() {
    history_.reset();
    aux_history_.reset();
  }
  // Everything the next step reads, for a bit-identical restart (scene/scene_checkpoint.hpp,
  // tests/physics/restart_test.cpp): conserved state, voidage, external force, boundary
  // (LODI) states, both AB3 histories and the clock, which also sets the inlet ramp U(t).
  // The last rates, pressure gradient and boundary face values come too, so diagnostics read
  // after a load match. Load into a solver of the same grid, boundaries and Params.
  template <class Writer>
  void save_state(Writer& out) const {
    out.write_value("gas.cells", static_cast<long long>(grid_.cell_count()));
    state_blocks(*this, [&](const std::string& name, const auto& block) {
      out.write("gas." + name, block.data(), static_cast<std::size_t>(block.size()));
    });
    integrate::save_history(out, "gas.history", history_);
    integrate::save_history(out, "gas.aux_history", aux_history_);
    const real clock[3] = {time_, max_speed_, min_density_};
    out.write("gas.clock", clock, 3);
    out.write_value("gas.step", step_);
  }
  template <class Reader>
  void load_state(Reader& in) {
    const long long cells = in.template read_value<long long>("gas.cells");
    if (cells != grid_.cell_count())
      throw InvalidParameter("checkpoint gas.cells", double(cells), "this solver's " + std::to_string(grid_.cell_count()));
    state_blocks(*this, [&](const std::string& name, auto& block) {
      in.read("gas." + name, block.data(), static_cast<std::size_t>(block.size()));
    });
    integrate::load_history(in, "gas.history", history_);
    integrate::load_history(in, "gas.aux_history", aux_history_);
    real clock[3];
    in.read("gas.clock", clock, 3);
    time_ = clock[0];
    max_speed_ = clock[1];
    min_density_ = clock[2];
    step_ = in.template read_value<long long>("gas.step");
    for (Index c = 0; c < voidage_.size(); ++c)
      if (!(voidage_[c] > 0.0 && voidage_[c] <= 1.0)) throw InvalidParameter("checkpoint voidage of " + cell_name(c), voidage_[c], "(0, 1]");
    check_state();
  }
  real time() const { return time_; }
  long long step_count() const { return step_; }
  const Grid& grid() const { return grid_; }
  const PaddedLayout& layout() const { return layout_; }
  const Eos& eos() const { return eos_; }
  const Params& params() const { return params_; }

 private:
  // The per-cell blocks of a checkpoint, in a fixed order (Self: GasSolver or const GasSolver).
  template <class Self, class Visit>
  static void state_blocks(Self& self, Visit&& visit) {
    visit("conserved", self.conserved_);
    visit("rates", self.rates_);
    visit("voidage", self.voidage_);
    visit("external_force", self.external_);
    visit("pressure_gradient", self.gradient_);
    visit("aux", self.aux_);
    visit("aux_rate", self.aux_rate_);
    for (std::size_t n = 0; n < self.boundary_pressure_.size(); ++n) {
      visit("boundary_pressure." + std::to_string(n), self.boundary_pressure_[n]);
      visit("boundary_mass_flux." + std::to_string(n), self.boundary_mass_flux_[n]);
    }
  }

  static const Params& validated(const Params& p) {
    p.validate();
    return p;
  }

  std::size_t slot(Face face) const {
    const int s = face_slot_[static_cast<int>(face)];
    if (s < 0) throw InvalidParameter(std::string("face ") + face_name(face), 0.0, "a face of an active axis");
    return static_cast<std::size_t>(s);
  }

  template <class DensityOf, class VelocityOf>
  void set_from(DensityOf&& density_of, VelocityOf&& velocity_of) {
    const Index C = grid_.cell_count();
    for (Index c = 0; c < C; ++c) {
      const real m = voidage_[c] * density_of(c);
      const Vec3 u = velocity_of(c);
      conserved_[c] = m;
      for (int d = 0; d < 3; ++d) conserved_[(d + 1) * C + c] = m * u[d];
    }
  }

  real dt_for(real cfl, real speed, real rho_min) const {
    const real nu = Viscosity::enabled ? viscosity_.viscosity() / rho_min : 0.0;
    return 1.0 / (speed * sum_inv_dx_ / cfl + nu * sum_inv_dx2_ / viscous_number_limit(params_.time_scheme));
  }

  std::string cell_name(Index c) const {
    const auto t = grid_.triple(c);
    return "gas cell (" + std::to_string(t[0]) + "," + std::to_string(t[1]) + "," + std::to_string(t[2]) + ")";
  }

  // Conserved -> padded primitives, line by line (gas_fields.hpp); a bad flag looks for the culprit.
  void unpack() {
    const Index C = grid_.cell_count(), n0 = layout_.cells[0];
    const real* q = conserved_.data();
    std::int64_t speed2_bits = 0, rho_min_bits = std::numeric_limits<std::int64_t>::max();
    int bad = 0;
    for (Index k = 0; k < layout_.cells[2]; ++k)
      for (Index j = 0; j < layout_.cells[1]; ++j) {
        const Index c = n0 * (j + layout_.cells[1] * k), p = layout_.at(0, j, k);
        bad |= unpack_conserved(n0, voidage_.data() + c, q + c, q + C + c, q + 2 * C + c, q + 3 * C + c,
                           fields_.density.data() + p, fields_.velocity[0].data() + p, fields_.velocity[1].data() + p,
                           fields_.velocity[2].data() + p, fields_.voidage.data() + p, speed2_bits, rho_min_bits);
      }
    if (bad) diagnose();
    real speed2, rho_min;
    std::memcpy(&speed2, &speed2_bits, sizeof speed2);
    std::memcpy(&rho_min, &rho_min_bits, sizeof rho_min);
    max_speed_ = std::sqrt(speed2) + a_;
    min_density_ = rho_min;
  }
  // Names the first bad cell: eps outside (0, 1] is bad input, a bad state a failed run.
  void diagnose() const {
    const Index C = grid_.cell_count();
    for (Index c = 0; c < C; ++c)
      if (!(voidage_[c] > 0.0 && voidage_[c] <= 1.0)) throw InvalidParameter("voidage of " + cell_name(c), voidage_[c], "(0, 1]");
    check_state();
  }
  void check_state() const {
    const Index C = grid_.cell_count();
    for (Index c = 0; c < C; ++c) {
      if (!(conserved_[c] > 0.0) || !std::isfinite(conserved_[c]))
        throw RunAborted(step_, cell_name(c), "gas density", conserved_[c] / voidage_[c], "must be positive and finite");
      for (int d = 0; d < 3; ++d)
        if (!std::isfinite(conserved_[(d + 1) * C + c]))
          throw RunAborted(step_, cell_name(c), std::string("gas momentum ") + "xyz"[d], conserved_[(d + 1) * C + c]);
    }
  }

  // One AB3 integration step of h from the rates as they are now.
  void ab3_advance(real h) {
    check_time_step(h);
    history_.advance(conserved_.data(), rates_.data(), h);
    advance_boundaries_and_finish(h);
  }
  void advance_boundaries_and_finish(real dt) {
    if (aux_.size() > 0) aux_history_.advance(aux_.data(), aux_rate_.data(), dt);
    finish_step(dt);
  }
  void finish_step(real dt) {
    const Index C = grid_.cell_count(), n = conserved_.size();
    const real* __restrict q = conserved_.data();
    int bad = 0;
    for (Index c = 0; c < C; ++c) bad |= int(!(q[c] > 0.0));
    for (Index i = 0; i < n; ++i) bad |= int(!(q[i] - q[i] == 0.0));  // NaN or Inf
    if (bad) check_state();
    time_ += dt;
    ++step_;
  }

  void step_ssp_rk3(real dt) {
    rk_state_ = conserved_;
    rk_aux_ = aux_;
    compute_rates_at(time_);
    check_time_step(dt);
    conserved_ += dt * rates_;
    aux_ += dt * aux_rate_;
    compute_rates_at(time_ + dt);
    conserved_ = 0.75 * rk_state_ + 0.25 * (conserved_ + dt * rates_);
    aux_ = 0.75 * rk_aux_ + 0.25 * (aux_ + dt * aux_rate_);
    compute_rates_at(time_ + 0.5 * dt);
    conserved_ = (1.0 / 3.0) * rk_state_ + (2.0 / 3.0) * (conserved_ + dt * rates_);
    aux_ = (1.0 / 3.0) * rk_aux_ + (2.0 / 3.0) * (aux_ + dt * aux_rate_);
    finish_step(dt);
  }

  void compute_rates_at(real time) {
    unpack();
    ghosts_.fill(fields_, time, aux_.data(), aux_rate_.data());
    // Gravity on collapsed axes (on active axes it is part of the well-balanced source of the
    // sweep), the sweep's fluxes, then the external source last: the rates without it are then
    // exact, and adding a force later (step_reusing_rates) gives the same bits as computing anew.
    const Index C = grid_.cell_count();
    real* __restrict rate = rates_.data();
    const real* __restrict mass = conserved_.data();
    rates_.setZero();
    for (int d = 0; d < 3; ++d)
      if (!layout_.active[d] && params_.gravity[d] != 0.0) {
        const real g = params_.gravity[d];
        for (Index c = 0; c < C; ++c) rate[(d + 1) * C + c] += g * mass[c];
      }
    sweep_.run(fields_, ghosts_, SweepOutput{rates_.data(), &gradient_, &boundary_pressure_, &boundary_mass_flux_, &face_slot_},
               grid_.cell_count() >= parallel_cells_ ? threads_ : 1);
    rates_without_force_ = add_external_to_rates();
    rates_step_ = step_;
    rates_time_ = time;
  }
  // rates += the external force density; true when it was zero throughout.
  bool add_external_to_rates() {
    const Index C = grid_.cell_count();
    real* __restrict rate = rates_.data();
    const real* __restrict external = external_.data();
    int nonzero = 0;
    for (int d = 0; d < 3; ++d)
      for (Index c = 0; c < C; ++c) {
        const real f = external[3 * c + d];
        rate[(d + 1) * C + c] += f;
        nonzero |= int(f != 0.0);
      }
    return nonzero == 0;
  }

  Grid grid_;
  Params params_;
  Eos eos_;
  Viscosity viscosity_;
  Flux flux_{};
  Reconstruction recon_{};
  PaddedLayout layout_;
  GhostCells ghosts_;
  GasFields fields_;
  real a2_ = 1.0, a_ = 1.0;
  std::array<real, 3> inv_dx_{};
  real sum_inv_dx_ = 0.0, sum_inv_dx2_ = 0.0;
  ArrayX conserved_, rates_, voidage_, aux_, aux_rate_, rk_state_, rk_aux_;
  Matrix3X external_, gradient_;
  integrate::AdamsBashforth<3> history_, aux_history_;
  FaceSweep<Flux, Reconstruction, Viscosity> sweep_;
  std::array<int, 6> face_slot_{};
  std::vector<ArrayX> boundary_pressure_, boundary_mass_flux_;
  real max_speed_ = 0.0, min_density_ = 1.0;
  // The last compute_rates(): whether its external force was zero, its step and clock.
  bool rates_without_force_ = false;
  long long rates_step_ = -1;
  real rates_time_ = 0.0;
  real time_ = 0.0;
  long long step_ = 0;
  int threads_ = 1;
  Index parallel_cells_ = default_parallel_cells;
};

}  // namespace fluidbed::fluid
