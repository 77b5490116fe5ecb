// The interphase force kernel of model A, written once for every drag law (SPEC §3.1, §4, §0 #5, #6).
// For each particle p with transfer weights w_pc (voidage/transfer_weights.hpp):
//   gas at the particle:  eps_p = 1 - sum_c w_pc (1 - eps_c),  rho_p, u_p, grad p_p = sum_c w_pc (.)_c
//   Re_p     = rho_p d eps_p |u_p - v_p| / mu                        (superficial, drag/reynolds.hpp)
//   f_drag   = V_p beta (u_p - v_p)/(1 - eps_p) = 3 pi mu d eps_p F(eps_p, Re_p) (u_p - v_p)   [N]
//   f_press  = -V_p grad p_p                                           [N]  (model A buoyancy)
//   particle_force(:, p)      += f_drag + f_press
//   cell_force_density(:, c)  += -w_pc f_drag / V_cell                 [N m^-3]
// cell_force_density is the force per unit volume the particles exert on the gas: add it to the
// gas momentum rate (it is -S of SPEC eq. 5, S = (1/V_cell) sum f_drag). Because the reaction uses
// the same weights as the sampling, sum_p f_drag + V_cell sum_c cell_force_density = 0 to round-off.
// Writing f_drag through F (not beta/(1-eps)) keeps it finite at eps -> 1 (an isolated particle).
// The gas solver adds the -eps_c grad p_c of model A itself, with grad p_c its face-pressure
// gradient (fluid/gas_solver.hpp); the particles of cell c, sampling the same grad p_c with the
// weights, receive -(1 - eps_c) V_cell grad p_c in all, shared by volume. Gas + particles so feel
// -grad p, which telescopes: momentum is conserved to round-off (scene/coupled_scene.hpp,
// tests/physics/pressure_partition_test.cpp). The pressure force is not put into the gas.
// Tested in tests/unit/coupling/interphase_forces_test.cpp (momentum balance, sampling, parts) and
// tests/physics/{terminal_velocity,minimum_fluidization,pressure_partition}_test.cpp (settling, force partition).
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/coupling/block_reaction.hpp>
#include <fluidbed/drag/reynolds.hpp>
#include <fluidbed/voidage/transfer_weights.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <type_traits>
#include <utility>

namespace fluidbed::coupling {

// Views of the gas state, one entry per grid cell (the gas solver's arrays; not owned).
struct GasAtCells {
  const ArrayX* voidage = nullptr;              // eps [-], in (0, 1]
  const ArrayX* density = nullptr;              // rho_g [kg m^-3]
  const Matrix3X* velocity = nullptr;           // interstitial u [m s^-1]
  const Matrix3X* pressure_gradient = nullptr;  // grad p [Pa m^-1] the solid feels (GasSolver::pressure_gradient())
  real viscosity = 1.8e-5;                      // mu [Pa s]
  real cell_volume = 0.0;                       // V_cell [m^3]

  Index cell_count() const { return voidage ? voidage->size() : 0; }
  void validate() const {
    if (!voidage || !density || !velocity || !pressure_gradient)
      throw InvalidParameter("GasAtCells field pointer", 0.0, "non-null voidage, density, velocity, pressure_gradient");
    const Index cells = voidage->size();
    auto same = [&](const char* name, Index n) {
      if (n != cells) throw InvalidParameter(name, static_cast<double>(n), "the cell count " + std::to_string(cells));
    };
    same("GasAtCells.density size", density->size());
    same("GasAtCells.velocity columns", velocity->cols());
    same("GasAtCells.pressure_gradient columns", pressure_gradient->cols());
    require_positive("GasAtCells.viscosity", viscosity);
    require_positive("GasAtCells.cell_volume", cell_volume);
  }
};

// Per-particle parts of the coupling force, for tests and diagnostics (filled when requested).
struct ParticleCouplingParts {
  Matrix3X drag;               // f_drag [N]
  Matrix3X pressure_gradient;  // -V_p grad p [N]
  ArrayX voidage;              // eps at the particle [-]
  ArrayX reynolds;             // superficial Re [-]
  ArrayX drag_coefficient;     // K = V_p beta/(1 - eps) [kg s^-1], f_drag = K (u - v)
  Matrix3X gas_velocity;       // u at the particle [m s^-1]

  void resize(Index n) {
    drag.resize(3, n);
    pressure_gradient.resize(3, n);
    voidage.resize(n);
    reynolds.resize(n);
    drag_coefficient.resize(n);
    gas_velocity.resize(3, n);
  }
};

// Whether a drag law evaluates F over arrays (normalized_drag_batch(eps, Re, out, n)).
template <class Law, class = void>
struct HasBatchDrag : std::false_type {};
template <class Law>
struct HasBatchDrag<Law, std::void_t<decltype(std::declval<const Law&>().normalized_drag_batch(
                             std::declval<const real*>(), std::declval<const real*>(), std::declval<real*>(), Index()))>>
    : std::true_type {};

template <class DragLaw>
class InterphaseForces {
 public:
  using drag_law = DragLaw;

  InterphaseForces() = default;
  explicit InterphaseForces(const DragLaw& law) : law_(law) {}
  const DragLaw& law() const { return law_; }

  // Adds the drag and pressure-gradient forces to particle_force (3 x N, N particles) and the
  // drag reaction to cell_force_density (3 x C, C cells); both must be sized and are not zeroed.
  // Three passes over the particles on up to `threads` OpenMP threads: eps_p and Re_p from the
  // gather; the drag law, K_p = 3 pi mu d eps_p F(eps_p, Re_p); then apply_held()'s pass with
  // those K_p. The law has its own loop because its log and exps are calls, each a long chain
  // of dependent operations: inside the gather's loop they left no independent work to overlap
  // (2 threads, case 1: the one loop took 5.1 ms). A law with normalized_drag_batch (Beetstra)
  // is called on runs of batch_run particles, and vectorises. The force pass sums the reaction in blocks
  // of particles of a fixed count, added to the cells in block order (coupling/block_reaction.hpp,
  // which plans the blocks' cell ranges from the weights here), so every sum, and the result, is
  // the same bit for bit whatever the thread count, and the same as apply_held() with these K_p.
  // `same_weights`: the caller vouches that the weights are unchanged since the last call (e.g.
  // CoupledScene between two voidage updates), so their plan is kept; by default it is made again.
  void apply(const voidage::TransferWeights& weights, const GasAtCells& gas, const Matrix3X& particle_velocity,
             const ArrayX& radius, Matrix3X& particle_force, Matrix3X& cell_force_density,
             ParticleCouplingParts* parts = nullptr, int threads = 1, bool same_weights = false) const {
    const ForcePass pass = begin_apply(weights, gas, particle_velocity, radius, particle_force, cell_force_density,
                                       threads, same_weights, parts);
    run_force_pass(pass);
    end_force_pass(cell_force_density);
    if (parts) {
      parts->voidage = voidage_;
      parts->reynolds = reynolds_;
      parts->drag_coefficient = coefficient_;
      const Index n = weights.particle_count();
      for (Index p = 0; p < n; ++p) {  // the force pass's f_pressure again (diagnostics only)
        Vec3 grad_p = Vec3::Zero();
        for (Index k = weights.begin(p); k < weights.end(p); ++k) grad_p += weights.weight(k) * gas.pressure_gradient->col(weights.cell(k));
        const real d = 2.0 * radius(p);
        parts->pressure_gradient.col(p) = -((pi / 6.0) * d * d * d) * grad_p;
      }
    }
  }

  // The force pass's inputs and outputs (views; see force_block()).
  struct ForcePass {
    const voidage::WeightIndex* offset = nullptr;
    const voidage::WeightIndex* cell = nullptr;
    const real* weight = nullptr;
    const real* u_c = nullptr;
    const real* grad_p_c = nullptr;
    const real* v = nullptr;
    const real* r = nullptr;
    const real* coefficient = nullptr;
    real* force = nullptr;
    real* drag = nullptr;  // f_drag per particle (diagnostics) when not null
    real inv_cell_volume = 0.0;
    int team = 1;
  };

  // apply() and apply_held() with the force pass left to the caller, to run block by block in a
  // pass of its own (CoupledScene runs each block just before the integrator advances it, while
  // the block's forces and velocities are in cache). begin_*() does everything before the force
  // pass; then force_block(pass, b) runs once for each b < reaction_blocks().blocks(), in any
  // order, on any thread; then end_force_pass() adds the reaction to cell_force_density. The
  // same bits as apply() / apply_held(). The arrays must stay as they are until the end.
  ForcePass begin_apply(const voidage::TransferWeights& weights, const GasAtCells& gas,
                        const Matrix3X& particle_velocity, const ArrayX& radius, Matrix3X& particle_force,
                        Matrix3X& cell_force_density, int threads = 1, bool same_weights = false,
                        ParticleCouplingParts* parts = nullptr) const {
    check_inputs(weights, gas, particle_velocity, radius, particle_force, cell_force_density);
    const Index n = weights.particle_count();
    if (parts) parts->resize(n);
    const voidage::WeightIndex* __restrict offset = weights.offsets.data();
    const voidage::WeightIndex* __restrict cell = weights.cells.data();
    const real* __restrict weight = weights.weights.data();
    const real* __restrict eps_c = gas.voidage->data();
    const real* __restrict rho_c = gas.density->data();
    const real* __restrict u_c = gas.velocity->data();
    const real* __restrict v = particle_velocity.data();
    const real* __restrict r = radius.data();
    const real mu = gas.viscosity;
    voidage_.resize(n);
    reynolds_.resize(n);
    coefficient_.resize(n);
    real* __restrict eps_p = voidage_.data();
    real* __restrict re_p = reynolds_.data();
    const bool parallel = threads > 1 && n >= parallel_threshold;
    (void)parallel;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (parallel)
#endif
    for (Index p = 0; p < n; ++p) {
      real solids = 0, rho = 0, ux = 0, uy = 0, uz = 0;
      for (Index k = offset[p]; k < offset[p + 1]; ++k) {
        const Index c = cell[k];
        const real w = weight[k];
        solids += w * (1.0 - eps_c[c]);
        rho += w * rho_c[c];
        ux += w * u_c[3 * c];
        uy += w * u_c[3 * c + 1];
        uz += w * u_c[3 * c + 2];
      }
      const real sx = ux - v[3 * p], sy = uy - v[3 * p + 1], sz = uz - v[3 * p + 2];
      const real eps = 1.0 - solids;
      eps_p[p] = eps;
      re_p[p] = drag::superficial_reynolds(rho, 2.0 * r[p], eps, std::sqrt(sx * sx + sy * sy + sz * sz), mu);
      if (parts) parts->gas_velocity.col(p) = Vec3(ux, uy, uz);
    }
    Index failed = n;
    std::exception_ptr failure;
    // An exception must not leave an OpenMP region: the first particle's is rethrown below.
    auto record = [&](Index p) {
#ifdef _OPENMP
#pragma omp critical(fluidbed_interphase_failure)
#endif
      if (p < failed) {
        failed = p;
        failure = std::current_exception();
      }
    };
    real* __restrict coefficient = coefficient_.data();
    if constexpr (HasBatchDrag<DragLaw>::value) {
      // F for runs of particles in one vectorised call each (drag/beetstra.hpp); a run that
      // throws names its first invalid particle, and the runs are in particle order.
      const Index runs = (n + batch_run - 1) / batch_run;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (parallel)
#endif
      for (Index b = 0; b < runs; ++b) {
        const Index p0 = b * batch_run, count = std::min(batch_run, n - p0);
        try {
          law_.normalized_drag_batch(eps_p + p0, re_p + p0, coefficient + p0, count);
        } catch (...) {
          record(p0);
        }
      }
      if (failure) std::rethrow_exception(failure);
      for (Index p = 0; p < n; ++p) coefficient[p] *= 3.0 * pi * mu * (2.0 * r[p]) * eps_p[p];
    } else {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (parallel)
#endif
      for (Index p = 0; p < n; ++p) {
        real normalized = 0.0;
        try {
          normalized = law_.normalized_drag(eps_p[p], re_p[p]);
        } catch (...) {
          record(p);
        }
        coefficient[p] = 3.0 * pi * mu * (2.0 * r[p]) * eps_p[p] * normalized;
      }
      if (failure) std::rethrow_exception(failure);
    }
    const int team = parallel ? threads : 1;
    if (!same_weights || !reaction_.plans(weights, gas.cell_count())) reaction_.plan(weights, gas.cell_count(), team);
    return force_pass(weights, gas, particle_velocity, radius, particle_force, team, parts ? &parts->drag : nullptr);
  }

  // The same forces with the drag coefficients K_p = 3 pi mu d eps_p F(eps_p, Re_p) of the last
  // apply() held (the particles' slip u - v and the pressure gradient are new): the drag law,
  // eps_p and rho_p are not evaluated. Between two voidage updates eps_p does not change, so
  // holding K_p for k steps lags only its Re dependence by at most k - 1 steps (what it costs:
  // docs/performance.md, session 5). Without coefficients held for n particles it is apply().
  // The weights must be those of the last apply() (as the coefficients are), or changed since
  // with weights_changed() called: their plan is then made again.
  void apply_held(const voidage::TransferWeights& weights, const GasAtCells& gas, const Matrix3X& particle_velocity,
                  const ArrayX& radius, Matrix3X& particle_force, Matrix3X& cell_force_density, int threads = 1) const {
    run_force_pass(begin_apply_held(weights, gas, particle_velocity, radius, particle_force, cell_force_density, threads));
    end_force_pass(cell_force_density);
  }
  ForcePass begin_apply_held(const voidage::TransferWeights& weights, const GasAtCells& gas,
                             const Matrix3X& particle_velocity, const ArrayX& radius, Matrix3X& particle_force,
                             Matrix3X& cell_force_density, int threads = 1) const {
    const Index n = weights.particle_count();
    if (coefficient_.size() != n || n == 0)
      return begin_apply(weights, gas, particle_velocity, radius, particle_force, cell_force_density, threads);
    // Weights the reaction plan was made from were checked then, and are unchanged (whoever
    // changes them calls weights_changed()): their cells are not scanned again every step.
    const bool planned = reaction_.plans(weights, gas.cell_count());
    check_inputs(weights, gas, particle_velocity, radius, particle_force, cell_force_density, !planned);
    const int team = threads > 1 && n >= parallel_threshold ? threads : 1;
    if (!planned) reaction_.plan(weights, gas.cell_count(), team);
    return force_pass(weights, gas, particle_velocity, radius, particle_force, team);
  }
  // Block b of the force pass: f_drag = K_p (u_p - v_p) and f_pressure = -V_p grad p_p from the
  // gather, added to particle_force as one sum, and -w_pc f_drag / V_cell summed in particle
  // order into the block's own buffer. Raw pointers, the written ones __restrict, and the sums in
  // named scalars: through the Eigen objects the data pointers were reloaded after every store
  // (0.93 -> 0.81 ms at 109,000 particles, bench/micro/voidage_schemes.cpp BM_InterphaseForces_Held).
  void force_block(const ForcePass& pass, Index b) const {
    const voidage::WeightIndex* __restrict offset = pass.offset;
    const voidage::WeightIndex* __restrict cell = pass.cell;
    const real* __restrict weight = pass.weight;
    const real* __restrict u_c = pass.u_c;
    const real* __restrict grad_p_c = pass.grad_p_c;
    const real* __restrict v = pass.v;
    const real* __restrict r = pass.r;
    const real* __restrict coefficient = pass.coefficient;
    real* __restrict force = pass.force;
    real* __restrict drag_out = pass.drag;
    const real inv_cell_volume = pass.inv_cell_volume;
    real* __restrict sum = reaction_.zeroed_buffer(b);  // 3 per cell from cell `low` on
    const Index low = reaction_.low_cell(b);
    for (Index p = reaction_.begin(b); p < reaction_.end(b); ++p) {
      real ux = 0, uy = 0, uz = 0, gx = 0, gy = 0, gz = 0;  // u and grad p at the particle
      for (Index k = offset[p]; k < offset[p + 1]; ++k) {
        const real* u = u_c + 3 * cell[k];
        const real* g = grad_p_c + 3 * cell[k];
        const real w = weight[k];
        ux += w * u[0];
        uy += w * u[1];
        uz += w * u[2];
        gx += w * g[0];
        gy += w * g[1];
        gz += w * g[2];
      }
      const real d = 2.0 * r[p];
      const real volume = (pi / 6.0) * d * d * d;
      const real* vp = v + 3 * p;
      const real fx = coefficient[p] * (ux - vp[0]), fy = coefficient[p] * (uy - vp[1]), fz = coefficient[p] * (uz - vp[2]);
      force[3 * p] += fx + -volume * gx;
      force[3 * p + 1] += fy + -volume * gy;
      force[3 * p + 2] += fz + -volume * gz;
      for (Index k = offset[p]; k < offset[p + 1]; ++k) {
        const real share = weight[k] * inv_cell_volume;
        real* s = sum + 3 * (cell[k] - low);
        s[0] -= share * fx;
        s[1] -= share * fy;
        s[2] -= share * fz;
      }
      if (drag_out) {
        drag_out[3 * p] = fx;
        drag_out[3 * p + 1] = fy;
        drag_out[3 * p + 2] = fz;
      }
    }
  }
  // The blocks' reaction sums into cell_force_density, in block order.
  void end_force_pass(Matrix3X& cell_force_density) const { reaction_.add_to(cell_force_density.data()); }

  // The weights were changed in place since the last apply() (CoupledScene::update_voidage):
  // apply(same_weights) and apply_held() plan them again.
  void weights_changed() const { reaction_.forget(); }

  // K_p of the last apply() [kg s^-1], for checkpoints; set_held_coefficients restores them.
  const ArrayX& held_coefficients() const { return coefficient_; }
  void set_held_coefficients(const ArrayX& k) const { coefficient_ = k; }

  // The blocks of the reaction's sums for the weights of the last call (diagnostics, tests).
  const BlockReaction& reaction_blocks() const { return reaction_; }

  // Fewer particles than this: one thread (the team's start costs more than it saves).
  static constexpr Index parallel_threshold = 4000;
  // Particles per call of a batch drag law (a few kB of inputs, in the first-level cache).
  static constexpr Index batch_run = 512;

 private:
  // The force pass over the blocks of the plan (which must be current) on `team` threads.
  ForcePass force_pass(const voidage::TransferWeights& weights, const GasAtCells& gas, const Matrix3X& particle_velocity,
                       const ArrayX& radius, Matrix3X& particle_force, int team, Matrix3X* drag = nullptr) const {
    if (drag) drag->resize(3, weights.particle_count());
    ForcePass pass;
    pass.offset = weights.offsets.data();
    pass.cell = weights.cells.data();
    pass.weight = weights.weights.data();
    pass.u_c = gas.velocity->data();
    pass.grad_p_c = gas.pressure_gradient->data();
    pass.v = particle_velocity.data();
    pass.r = radius.data();
    pass.coefficient = coefficient_.data();
    pass.force = particle_force.data();
    pass.drag = drag ? drag->data() : nullptr;
    pass.inv_cell_volume = 1.0 / gas.cell_volume;
    pass.team = team;
    return pass;
  }
  void run_force_pass(const ForcePass& pass) const {
    const Index blocks = reaction_.blocks();
    const int team = pass.team;
    (void)team;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#endif
    for (Index b = 0; b < blocks; ++b) force_block(pass, b);
  }

  static void check_inputs(const voidage::TransferWeights& weights, const GasAtCells& gas, const Matrix3X& particle_velocity,
                           const ArrayX& radius, const Matrix3X& particle_force, const Matrix3X& cell_force_density,
                           bool check_cells = true) {
    gas.validate();
    const Index n = weights.particle_count();
    const Index cells = gas.cell_count();
    check_count("particle_velocity columns", particle_velocity.cols(), n);
    check_count("radius size", radius.size(), n);
    check_count("particle_force columns", particle_force.cols(), n);
    check_count("cell_force_density columns", cell_force_density.cols(), cells);
    if (!check_cells) return;
    // The range of the cell indices first (a reduction without exits, which vectorises: this runs
    // every step), then the first offender for the message.
    Index lo = 0, hi = 0;
    const voidage::WeightIndex* cell = weights.cells.data();
    const std::size_t count = weights.cells.size();
    if (count > 0) lo = hi = cell[0];
    for (std::size_t k = 0; k < count; ++k) {
      lo = std::min(lo, Index(cell[k]));
      hi = std::max(hi, Index(cell[k]));
    }
    if (lo >= 0 && hi < cells) return;
    for (const Index c : weights.cells)
      if (c < 0 || c >= cells) throw InvalidParameter("transfer weight cell", static_cast<double>(c), "[0, cell count)");
  }
  static void check_count(const char* name, Index got, Index want) {
    if (got != want) throw InvalidParameter(name, static_cast<double>(got), "exactly " + std::to_string(want));
  }
  DragLaw law_{};
  mutable ArrayX coefficient_;   // K_p of the last apply(), for apply_held()
  mutable ArrayX voidage_, reynolds_;  // eps_p and Re_p between apply()'s passes (scratch)
  mutable BlockReaction reaction_;  // the blocks of the weights of the last apply(), and their sums
};

}  // namespace fluidbed::coupling
