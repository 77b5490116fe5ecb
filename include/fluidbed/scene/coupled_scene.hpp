// The CFD-DEM scene of model A (SPEC §3.1): a DemEngine and a GasSolver advanced together with
// the same dt and the same AB3 integrator, joined by a voidage scheme and a drag law. One step:
//   1. particles: integrator pre-force phase, list rebuild, forces := m g       (DemEngine)
//   2. transfer weights from the particles at t_n (every `voidage_every` steps); eps_n -> gas
//   3. gas rates at t_n with no particle force: this gives grad p at t_n
//   4. contact forces, then drag + pressure-gradient forces on the particles and the equal and
//      opposite drag reaction on the cells, through the same weights (momentum conserved)
//   5. gas: rates again with the reaction, AB3 advance in `gas_substeps` equal sub-steps (the
//      gas's own CFL limit may be below the particles' dt; the reaction is held over them);
//      particles: AB3 advance  (t_{n+1})
// Step 3 costs one extra gas-rate evaluation; the gas has ~10^3 cells against ~10^5 particles.
// The recipe adds to a DEM recipe: `gas_solver`, `drag_law`, `voidage_scheme`.
// Tested in tests/physics/coupled_*_test.cpp.
#pragma once

#include <fluidbed/coupling/interphase_forces.hpp>
#include <fluidbed/fluid/gas_solver.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <cmath>
#include <string>

namespace fluidbed::scene {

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
    int voidage_every = 1;               // rebuild weights and eps every k steps
    int gas_substeps = 0;                // gas sub-steps per particle step (0: the fewest within
                                         // gas_cfl_fraction of the gas's stability limit, fixed at the first step)
    real gas_cfl_fraction = 0.9;         // of the gas scheme's CFL limit
    real gas_speed_margin = 1.6;         // sub-steps sized for |u| + a up to this x the state's at
                                         // the first step (a lift or a burst accelerates the gas)
    voidage::VoidageFieldParams voidage{};  // floor of eps (over-packing is counted)
    void validate() const {
      dem.validate();
      gas.validate();
      require_positive("viscosity", viscosity);
      require_in_range("voidage_every", voidage_every, 1, 1000);
      require_in_range("gas_substeps", gas_substeps, 0, 1000);
      require_in_range("gas_cfl_fraction", gas_cfl_fraction, 0.0, 1.0, true, false);
      require_in_range("gas_speed_margin", gas_speed_margin, 1.0, 100.0);
      voidage.validate();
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
    const Index cells = grid.cell_count();
    cell_force_.setZero(3, cells);
    update_voidage();
  }

  void step() {
    const real dt = params_.dem.dt;
    dem_.begin_step();
    if (dem_.step_count() % params_.voidage_every == 0 || weights_.particle_count() != dem_.particles().size() ||
        dem_.list_rebuilds() != rebuilds_at_weights_)
      update_voidage();
    gas_.external_force_density().setZero();
    gas_.compute_rates();
    dem_.compute_contact_forces();
    gas_.fill_density(density_);
    gas_.fill_velocity(velocity_);
    coupling::GasAtCells at_cells;
    at_cells.voidage = &gas_.voidage();
    at_cells.density = &density_;
    at_cells.velocity = &velocity_;
    at_cells.pressure_gradient = &gas_.pressure_gradient();
    at_cells.viscosity = params_.viscosity;
    at_cells.cell_volume = gas_.grid().cell_volume();
    cell_force_.setZero();
    auto& p = dem_.particles();
    forces_.apply(weights_, at_cells, p.velocity, p.radius, p.force, cell_force_);
    gas_.external_force_density() = cell_force_;
    if (substeps_ == 0) choose_substeps();
    const real gas_dt = dt / real(substeps_);
    for (int k = 0; k < substeps_; ++k) gas_.step(gas_dt);
    dem_.finish_step();
  }

  int gas_substeps() const { return substeps_; }

  // Rebuilds weights and eps from the particles now (e.g. after moving them by hand).
  void update_voidage() {
    const auto& p = dem_.particles();
    scheme_.build(gas_.grid(), p.position, p.radius, weights_);
    volume_.resize(p.size());
    for (Index i = 0; i < p.size(); ++i) volume_(i) = sphere_volume(p.radius(i));
    report_ = voidage::voidage_field(gas_.grid(), weights_, volume_, eps_, params_.voidage);
    gas_.set_voidage(eps_);
    rebuilds_at_weights_ = dem_.list_rebuilds();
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
  const Params& params() const { return params_; }

 private:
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

  Params params_;
  Dem dem_;
  Gas gas_;
  VoidageScheme scheme_;
  coupling::InterphaseForces<DragLaw> forces_{};
  voidage::TransferWeights weights_;
  voidage::VoidageReport report_;
  ArrayX volume_, eps_, density_;
  Matrix3X velocity_, cell_force_;
  Index rebuilds_at_weights_ = -1;
  int substeps_ = 0;
};

}  // namespace fluidbed::scene
