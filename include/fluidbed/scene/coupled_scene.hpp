// The CFD-DEM scene of model A (SPEC §3.1): a DemEngine and a GasSolver advanced together with
// the same dt and the same AB3 integrator, joined by a voidage scheme and a drag law. One step:
//   1. particles: integrator pre-force phase, list rebuild, forces := m g       (DemEngine)
//   2. transfer weights from the particles at t_n (every `voidage_every` steps); eps_n -> gas
//   3. gas rates at t_n with no particle force: this gives the face-pressure gradient G at t_n;
//      the gas's pressure force in cell c is -eps_c G_c (fluid/gas_solver.hpp)
//   4. contact forces, then drag + pressure forces (-V_p sum_c w G_c: each cell's solid share
//      -(1 - eps_c) G_c V_cell spread by volume) on the particles and the equal and opposite drag
//      reaction on the cells, through the same weights: gas + particle momentum is conserved to
//      round-off (tests/physics/pressure_partition_test.cpp)
//   5. gas: rates again with the reaction, AB3 advance in `gas_substeps` equal sub-steps (the
//      gas's own CFL limit may be below the particles' dt; the reaction is held over them);
//      particles: AB3 advance  (t_{n+1})
// Step 5's first rates are step 3's with the reaction added (GasSolver::step_reusing_rates: the
// same bits as evaluating them again), so step 3 costs no extra gas-rate evaluation.
// Step 4's force pass runs block by block inside step 5's particle advance (Params::
// fused_force_pass; DemEngine::finish_step_blocks), each block just before it is advanced, and
// the gas then advances with the reaction: the same bits, one pass over the particles fewer.
// The recipe adds to a DEM recipe: `gas_solver`, `drag_law`, `voidage_scheme`.
// set_timer() turns on a time breakdown of the step, CPU or wall (bench/coupled_step.cpp).
// Tested in tests/physics/{pressure_partition,fluidization_curve,sound_wave_pipeline}_test.cpp.
#pragma once

#include <fluidbed/coupling/interphase_forces.hpp>
#include <fluidbed/fluid/gas_solver.hpp>
#include <fluidbed/scene/coupled_guards.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/voidage/threaded_build.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <chrono>
#include <cmath>
#include <ctime>
#include <string>
#include <vector>

namespace fluidbed::scene {

// Time [s] spent in each part of CoupledScene::step(): process CPU time (std::clock, all threads)
// by default, wall time with `wall_clock` (what a part costs a multi-threaded step: a serial part's
// CPU and wall time are equal, a parallel part's CPU time is up to threads x its wall time).
struct CoupledStepTimes {
  bool wall_clock = false;         // the clock: process CPU time (false) or wall time (true)
  double begin = 0.0;              // integrator pre-force phase, forces := m g (no list rebuild)
  double begin_rebuild = 0.0;      // the same on steps that rebuilt the neighbour list
  double voidage = 0.0;            // transfer weights + eps (steps that update them)
  double gas_rates = 0.0;          // gas rates at t_n (pressure gradient for the particles)
  double contacts = 0.0;           // particle-particle and wall contacts
  double interphase_forces = 0.0;  // drag + pressure forces, drag reaction (fused: all but the force pass)
  double gas_advance = 0.0;        // the gas sub-steps (rates + AB3 each; fused: + the run guard)
  double finish = 0.0;             // particle accelerations, AB3, wrap, checks (fused: + the force pass)
  long long steps = 0;
  double total() const {
    return begin + begin_rebuild + voidage + gas_rates + contacts + interphase_forces + gas_advance + finish;
  }
  double now() const {
    if (wall_clock) return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  }
};

template <class Recipe>
class CoupledScene {
 public:
  using Dem = DemEngine<Recipe>;
  using Gas = typename Recipe::gas_solver;
  using DragLaw = typename Recipe::drag_law;
  using VoidageScheme = typename Recipe::voidage_scheme;

  struct Params {
    typename Dem::Params dem{};
    typename Gas::Params gas{};
    real viscosity = 1.8e-5;             // gas viscosity used by the drag law [Pa s]
    int voidage_every = 1;               // rebuild weights and eps every k steps (and when the DEM
                                         // reorders the particles, which makes them stale)
    int drag_every = 1;                  // evaluate the drag law every k steps and on voidage updates;
                                         // between, the drag coefficients K_p are held (the slip is new)
    int gas_substeps = 0;                // gas sub-steps per particle step (0: the fewest within
                                         // gas_cfl_fraction of the gas's stability limit, fixed at the first step)
    real gas_cfl_fraction = 0.9;         // of the gas scheme's CFL limit
    real gas_speed_margin = 1.6;         // sub-steps sized for |u| + a up to this x the state's at
                                         // the first step (a lift or a burst accelerates the gas)
    voidage::VoidageFieldParams voidage{};  // floor of eps (over-packing is counted)
    bool fused_force_pass = true;        // run step 4's force pass block by block inside step 5's
                                         // particle advance (the same bits; false: two passes)
    DragDtGuard drag_dt_guard{};         // first step: dt against the explicit drag relaxation limit
    CoupledRunGuard run_guard{};         // every few steps: NaN, gas density, eps bounds, speeds
    void validate() const {
      dem.validate();
      gas.validate();
      require_positive("viscosity", viscosity);
      require_in_range("voidage_every", voidage_every, 1, 1000);
      require_in_range("drag_every", drag_every, 1, 1000);
      require_in_range("gas_substeps", gas_substeps, 0, 1000);
      require_in_range("gas_cfl_fraction", gas_cfl_fraction, 0.0, 1.0, true, false);
      require_in_range("gas_speed_margin", gas_speed_margin, 1.0, 100.0);
      voidage.validate();
      drag_dt_guard.validate();
      run_guard.validate();
    }
  };

  CoupledScene(particles::ParticleStore store, particles::MaterialTable materials, const search::Domain& domain,
               const fluid::Grid& grid, const fluid::Boundaries& boundaries, const Params& params,
               typename Recipe::contact_model model = {}, VoidageScheme scheme = {})
      : params_((params.validate(), params)),
        dem_(std::move(store), std::move(materials), domain, params.dem, std::move(model)),
        gas_(grid, boundaries, params.gas),
        scheme_(std::move(scheme)) {
    check_alignment(domain, grid);
    gas_.set_threads(dem_.threads());  // the gas's face sweeps on the DEM's threads (same bits)
    const Index cells = grid.cell_count();
    cell_force_.setZero(3, cells);
    update_voidage();
  }

  void step() {
    const real dt = params_.dem.dt;
    StepClock clock(timer_);
    const Index rebuilds_before = dem_.list_rebuilds();
    dem_.begin_step();
    clock.lap(dem_.list_rebuilds() != rebuilds_before ? &CoupledStepTimes::begin_rebuild : &CoupledStepTimes::begin);
    const bool new_weights = dem_.step_count() % params_.voidage_every == 0 ||
                             weights_.particle_count() != dem_.particles().size() ||
                             dem_.particle_reorders() != reorders_at_weights_;
    if (new_weights) update_voidage();
    clock.lap(&CoupledStepTimes::voidage);
    gas_.external_force_density().setZero();
    gas_.compute_rates();
    const Matrix3X& pressure_gradient = particle_pressure_gradient();
    clock.lap(&CoupledStepTimes::gas_rates);
    dem_.compute_contact_forces();
    clock.lap(&CoupledStepTimes::contacts);
    gas_.fill_density(density_);
    gas_.fill_velocity(velocity_);
    coupling::GasAtCells at_cells;
    at_cells.voidage = &gas_.voidage();
    at_cells.density = &density_;
    at_cells.velocity = &velocity_;
    at_cells.pressure_gradient = &pressure_gradient;
    at_cells.viscosity = params_.viscosity;
    at_cells.cell_volume = gas_.grid().cell_volume();
    cell_force_.setZero();
    auto& p = dem_.particles();
    const bool evaluate_drag = new_weights || dem_.step_count() % params_.drag_every == 0;
    if (params_.fused_force_pass && substeps_ != 0) {
      // The force pass block by block just before the integrator advances each block, while
      // its forces and velocities are in cache; then the gas, which reads only the reaction.
      const auto pass = evaluate_drag ? forces_.begin_apply(weights_, at_cells, p.velocity, p.radius, p.force,
                                                            cell_force_, dem_.force_threads(), !new_weights)
                                      : forces_.begin_apply_held(weights_, at_cells, p.velocity, p.radius, p.force,
                                                                 cell_force_, dem_.force_threads());
      clock.lap(&CoupledStepTimes::interphase_forces);
      dem_.finish_step_blocks(forces_.reaction_blocks(), [&](Index b) { forces_.force_block(pass, b); });
      forces_.end_force_pass(cell_force_);
      gas_.external_force_density() = cell_force_;
      clock.lap(&CoupledStepTimes::finish);
      advance_gas(dt);
      guard_coupled_step(*this, params_.run_guard);
      clock.lap(&CoupledStepTimes::gas_advance);
    } else {
      if (evaluate_drag)
        forces_.apply(weights_, at_cells, p.velocity, p.radius, p.force, cell_force_, nullptr, dem_.force_threads(),
                      !new_weights);
      else
        forces_.apply_held(weights_, at_cells, p.velocity, p.radius, p.force, cell_force_, dem_.force_threads());
      gas_.external_force_density() = cell_force_;
      clock.lap(&CoupledStepTimes::interphase_forces);
      if (substeps_ == 0) {  // first step: the caller has set the gas state by now
        choose_substeps();
        check_coupled_dt(*this, params_.drag_dt_guard);
      }
      advance_gas(dt);
      clock.lap(&CoupledStepTimes::gas_advance);
      dem_.finish_step();
      guard_coupled_step(*this, params_.run_guard);
      clock.lap(&CoupledStepTimes::finish);
    }
    if (timer_) ++timer_->steps;
  }

  // Optional time breakdown of step() (CoupledStepTimes::wall_clock picks the clock;
  // bench/coupled_step.cpp); null (the default) costs one pointer test per part. The caller owns
  // the struct and zeroes it when it likes.
  void set_timer(CoupledStepTimes* timer) { timer_ = timer; }
  // The pressure gradient the particles saw in the last step [Pa m^-1]: the gas's, scaled by
  // (1 - eps_gas)/phi_particles in cells raised to the voidage floor.
  const Matrix3X& particle_pressure_gradient_field() const {
    return report_.cells_below_floor == 0 ? gas_.pressure_gradient() : floored_gradient_;
  }

  int gas_substeps() const { return substeps_; }

  // Rebuilds weights and eps from the particles now (e.g. after moving them by hand).
  void update_voidage() {
    const auto& p = dem_.particles();
    weight_builder_.build(scheme_, gas_.grid(), p.position, p.radius, weights_, dem_.force_threads());
    volume_.resize(p.size());
    for (Index i = 0; i < p.size(); ++i) volume_(i) = sphere_volume(p.radius(i));
    report_ = voidage::voidage_field(gas_.grid(), weights_, volume_, eps_, params_.voidage);
    gas_.set_voidage(eps_);
    reorders_at_weights_ = dem_.particle_reorders();
    forces_.weights_changed();
    ++voidage_updates_;
  }
  // update_voidage() calls since construction (a diagnostic; not in checkpoints).
  Index voidage_updates() const { return voidage_updates_; }

  // Everything the next step reads, for a bit-identical restart (scene/scene_checkpoint.hpp,
  // tests/physics/restart_test.cpp): the DEM engine's and the gas solver's states, the gas
  // sub-step count fixed at the first step, the transfer weights and voidage of the last
  // update (held between updates when voidage_every > 1) with the particle order they belong
  // to, and the drag coefficients (held between drag-law evaluations when drag_every > 1).
  // Call between steps; load into a scene built with the same recipe, grid, boundaries and Params.
  template <class Writer>
  void save_state(Writer& out) const {
    dem_.save_state(out);
    gas_.save_state(out);
    out.write_value("coupled.substeps", substeps_);
    out.write_value("coupled.reorders_at_weights", static_cast<long long>(reorders_at_weights_));
    // In 64 bits, as before the weights' indices were 32-bit: older checkpoints still load.
    out.write("coupled.weights.offsets", std::vector<Index>(weights_.offsets.begin(), weights_.offsets.end()));
    out.write("coupled.weights.cells", std::vector<Index>(weights_.cells.begin(), weights_.cells.end()));
    out.write("coupled.weights.weights", weights_.weights);
    out.write("coupled.voidage", eps_.data(), static_cast<std::size_t>(eps_.size()));
    out.write("coupled.particle_volume", volume_.data(), static_cast<std::size_t>(volume_.size()));
    out.write("coupled.cell_force", cell_force_.data(), static_cast<std::size_t>(cell_force_.size()));
    const real report[3] = {report_.min_voidage, report_.floor, report_.solids_volume};
    const Index counts[2] = {report_.min_cell, report_.cells_below_floor};
    out.write("coupled.voidage_report", report, 3);
    out.write("coupled.voidage_report_counts", counts, 2);
    // Held between drag-law evaluations when drag_every > 1; written always, so that a run may
    // continue with another drag_every.
    const ArrayX& k = forces_.held_coefficients();
    out.write("coupled.drag_coefficients", k.data(), static_cast<std::size_t>(k.size()));
  }
  template <class Reader>
  void load_state(Reader& in) {
    dem_.load_state(in);
    gas_.load_state(in);
    substeps_ = in.template read_value<int>("coupled.substeps");
    require_in_range("checkpoint coupled.substeps", substeps_, 0, 1000);
    reorders_at_weights_ = static_cast<Index>(in.template read_value<long long>("coupled.reorders_at_weights"));
    std::vector<Index> offsets, cell_indices;
    in.read("coupled.weights.offsets", offsets);
    forces_.weights_changed();
    in.read("coupled.weights.cells", cell_indices);
    in.read("coupled.weights.weights", weights_.weights);
    const Index cells = gas_.grid().cell_count();
    const std::size_t entries = offsets.empty() ? 0 : static_cast<std::size_t>(offsets.back());
    if (offsets.empty() || offsets[0] != 0 || cell_indices.size() != entries || weights_.weights.size() != entries)
      throw InvalidParameter("checkpoint coupled.weights size", double(cell_indices.size()), "the CSR offsets' last entry");
    voidage::check_weight_count(entries);
    for (std::size_t p = 1; p < offsets.size(); ++p)
      if (offsets[p] < offsets[p - 1])
        throw InvalidParameter("checkpoint coupled.weights.offsets", double(offsets[p]), "non-decreasing");
    for (Index c : cell_indices)
      if (c < 0 || c >= cells) throw InvalidParameter("checkpoint coupled.weights cell", double(c), "[0, " + std::to_string(cells - 1) + "]");
    weights_.offsets.assign(offsets.begin(), offsets.end());  // in range: checked above
    weights_.cells.assign(cell_indices.begin(), cell_indices.end());
    in.read("coupled.voidage", eps_.data(), static_cast<std::size_t>(eps_.size()));
    in.read("coupled.particle_volume", volume_.data(), static_cast<std::size_t>(volume_.size()));
    in.read("coupled.cell_force", cell_force_.data(), static_cast<std::size_t>(cell_force_.size()));
    real report[3];
    Index counts[2];
    in.read("coupled.voidage_report", report, 3);
    in.read("coupled.voidage_report_counts", counts, 2);
    report_.min_voidage = report[0];
    report_.floor = report[1];
    report_.solids_volume = report[2];
    report_.min_cell = counts[0];
    report_.cells_below_floor = counts[1];
    std::vector<real> k;
    in.read("coupled.drag_coefficients", k);
    if (!k.empty() && k.size() != static_cast<std::size_t>(dem_.particles().size()))
      throw InvalidParameter("checkpoint coupled.drag_coefficients size", double(k.size()),
                             "0 or the particle count " + std::to_string(dem_.particles().size()));
    forces_.set_held_coefficients(Eigen::Map<const ArrayX>(k.data(), static_cast<Index>(k.size())));
  }

  Dem& dem() { return dem_; }
  const Dem& dem() const { return dem_; }
  Gas& gas() { return gas_; }
  const Gas& gas() const { return gas_; }
  particles::ParticleStore& particles() { return dem_.particles(); }
  const particles::ParticleStore& particles() const { return dem_.particles(); }
  real time() const { return dem_.time(); }
  long long step_count() const { return dem_.step_count(); }
  const voidage::VoidageReport& voidage_report() const { return report_; }
  const voidage::TransferWeights& weights() const { return weights_; }
  const Matrix3X& cell_force_density() const { return cell_force_; }
  const coupling::InterphaseForces<DragLaw>& interphase_forces() const { return forces_; }
  const Params& params() const { return params_; }

 private:
  // Step 5's gas part: sub-steps of dt / gas_substeps, the first reusing step 3's rates.
  void advance_gas(real dt) {
    const real gas_dt = dt / real(substeps_);
    gas_.step_reusing_rates(gas_dt);  // its first rates: step 3's, with the reaction added
    for (int k = 1; k < substeps_; ++k) gas_.step(gas_dt);
  }

  void choose_substeps() {
    if (params_.gas_substeps > 0) {
      substeps_ = params_.gas_substeps;
      return;
    }
    const real limit = gas_.max_stable_dt(params_.gas_cfl_fraction * gas_.cfl_limit());
    substeps_ = std::max(1, static_cast<int>(std::ceil(params_.gas_speed_margin * params_.dem.dt / limit)));
  }

  static void check_alignment(const search::Domain& domain, const fluid::Grid& grid) {
    for (int a = 0; a < 3; ++a) {
      const real tol = 1e-9 * (domain.upper[a] - domain.lower[a]);
      if (std::abs(grid.origin[a] - domain.lower[a]) > tol || std::abs(grid.upper()[a] - domain.upper[a]) > tol)
        throw InvalidParameter(std::string("grid extent along ") + "xyz"[a], grid.upper()[a],
                               "the particle domain [" + std::to_string(domain.lower[a]) + ", " +
                                   std::to_string(domain.upper[a]) + "] m");
      if (grid.periodic[a] != domain.periodic[a])
        throw InvalidParameter(std::string("grid.periodic.") + "xyz"[a], grid.periodic[a] ? 1.0 : 0.0,
                               "the particle domain's periodicity on that axis");
    }
  }

  // In a cell raised to the voidage floor the gas leaves the solid 1 - floor of the cell's
  // pressure force, less than the particles' own volume fraction: the gradient is scaled by
  // their ratio there, so the particles receive exactly what the gas's -eps grad p leaves.
  const Matrix3X& particle_pressure_gradient() {
    if (report_.cells_below_floor == 0) return gas_.pressure_gradient();
    floored_gradient_ = gas_.pressure_gradient();
    const Index cells = gas_.grid().cell_count();
    ArrayX solids = ArrayX::Zero(cells);
    for (Index i = 0; i < weights_.particle_count(); ++i)
      for (Index k = weights_.begin(i); k < weights_.end(i); ++k) solids(weights_.cell(k)) += volume_(i) * weights_.weight(k);
    const real inv_cell_volume = 1.0 / gas_.grid().cell_volume();
    for (Index c = 0; c < cells; ++c) {
      const real particle_solids = solids(c) * inv_cell_volume;
      if (particle_solids > 1.0 - gas_.voidage()(c)) floored_gradient_.col(c) *= (1.0 - gas_.voidage()(c)) / particle_solids;
    }
    return floored_gradient_;
  }

  // Laps of the optional timer (no clock is read when it is null).
  struct StepClock {
    CoupledStepTimes* times;
    double last = 0.0;
    explicit StepClock(CoupledStepTimes* t) : times(t), last(t ? t->now() : 0.0) {}
    void lap(double CoupledStepTimes::*part) {
      if (!times) return;
      const double t = times->now();
      times->*part += t - last;
      last = t;
    }
  };

  Params params_;
  Dem dem_;
  Gas gas_;
  VoidageScheme scheme_;
  voidage::ThreadedWeightBuilder weight_builder_;  // on the DEM's threads, bit-identical
  coupling::InterphaseForces<DragLaw> forces_{};
  voidage::TransferWeights weights_;
  voidage::VoidageReport report_;
  ArrayX volume_, eps_, density_;
  Matrix3X velocity_, cell_force_, floored_gradient_;
  CoupledStepTimes* timer_ = nullptr;
  Index reorders_at_weights_ = -1;  // the DEM's particle reorders when the weights were built
  Index voidage_updates_ = 0;
  int substeps_ = 0;
};

}  // namespace fluidbed::scene
