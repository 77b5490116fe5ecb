// The DEM engine: particles, broad phase, contact model, walls and integrator assembled from
// a recipe of policies. One step is
//   begin_step()             integrator pre-force phase, list rebuild (history kept by ids), forces := m g
//   compute_contact_forces() particle–particle and particle–wall contacts
//   [a coupled scene adds gas forces to particles().force here]
//   finish_step()            accelerations, integrator post-force phase, periodic wrap, checks
// step() does all three. What a recipe leaves out costs nothing: without tangential history
// no history is stored or remapped and no rotation is integrated; without walls no wall loop
// runs; without periodic axes no minimum-image arithmetic is done (if constexpr / template
// dispatch outside the loops). Recipe::history_real (scene/recipes.hpp; float for the paper's
// recipe) is how the tangential history is stored: float saves 53 B per particle, the law
// still runs in real (tests/physics/float_storage_test.cpp bounds the difference). Tested in
// tests/unit/scene/dem_engine_test.cpp and tests/physics/dem_*_test.cpp.
//
// Threads (Params::threads, OpenMP): the particles are cut into `threads` contiguous chunks of
// equal pair work at each list rebuild (scene/chunk_partition.hpp). Each thread adds the pair
// forces of its chunk's interior rows, which touch only the chunk's own particles, straight into
// the store; the seam rows, whose pairs cross a chunk boundary, follow. No atomics and no force
// buffers, and the sums are bit-identical run to run for a fixed `threads` (one chunk: the
// serial order exactly). Measured in docs/performance.md.
//
// Pair kernels (Params::pair_kernel, same sums in the same order): single_pass evaluates
// contact by contact over the candidate list; blocked tests a block of candidates, evaluates
// the block's contacts in one loop the compiler vectorises (ContactModel::evaluate_lane on
// plain reals) and then adds the forces. Tested in tests/unit/scene/dem_pair_kernel_test.cpp.
#pragma once

#include <fluidbed/contact/wall.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>
#include <fluidbed/particles/particle_store.hpp>
#include <fluidbed/scene/chunk_partition.hpp>
#include <fluidbed/scene/contact_history.hpp>
#include <fluidbed/scene/dem_guards.hpp>
#include <fluidbed/scene/pair_kernel.hpp>
#include <fluidbed/scene/wall_kernel.hpp>
#include <fluidbed/search/verlet_list.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>  // malloc_trim
#endif

namespace fluidbed::scene {

namespace detail {
// Motion::rates_from_forces, false for a motion that does not declare it.
template <class Motion, class = void>
struct RatesFromForces : std::false_type {};
template <class Motion>
struct RatesFromForces<Motion, std::void_t<decltype(Motion::rates_from_forces)>>
    : std::bool_constant<Motion::rates_from_forces> {};
// Motion::after_forces_fused (one threaded pass for x, v and w), false where not declared. A motion
// that has it also has after_forces_blocks (the same pass over given blocks; finish_step_blocks).
template <class Motion, class = void>
struct HasFusedAdvance : std::false_type {};
template <class Motion>
struct HasFusedAdvance<Motion, std::void_t<decltype(&Motion::after_forces_fused)>> : std::true_type {};
// Recipe::history_real (scene/recipes.hpp, WithHistoryReal), `real` where not declared.
template <class Recipe, class = void>
struct HistoryRealOf {
  using type = real;
};
template <class Recipe>
struct HistoryRealOf<Recipe, std::void_t<typename Recipe::history_real>> {
  using type = typename Recipe::history_real;
};
}  // namespace detail

template <class Recipe>
class DemEngine {
 public:
  using ContactModel = typename Recipe::contact_model;
  using BroadPhase = typename Recipe::broad_phase;
  using Motion = typename Recipe::motion;
  using Coefficients = typename ContactModel::Coefficients;
  // How the tangential history is stored (the law always runs in real).
  using HistoryReal = typename detail::HistoryRealOf<Recipe>::type;
  static_assert(std::is_floating_point_v<HistoryReal>, "Recipe::history_real must be float or double");
  using Kernel = PairForceKernel<ContactModel, HistoryReal>;
  using WallKernel = WallForceKernel<ContactModel, HistoryReal>;
  static constexpr int history_size = ContactModel::history_size;
  static constexpr bool has_history = history_size > 0;
  static constexpr bool integrates_rotation = ContactModel::needs_rotation;
  static constexpr bool has_walls = Recipe::walls;
#if defined(__NO_MATH_ERRNO__)
  static constexpr PairKernel automatic_kernel = PairKernel::blocked;
#else
  static constexpr PairKernel automatic_kernel = PairKernel::single_pass;
#endif
  // The motion forms a = F/m itself: no acceleration arrays are kept (docs/performance.md).
  static constexpr bool rates_from_forces = detail::RatesFromForces<Motion>::value;

  struct Params {
    real dt = 3.25e-7;                       // time step [s]
    Vec3 gravity = Vec3(0.0, -standard_gravity, 0.0);  // [m s^-2]
    real skin = 0.0;                         // Verlet skin [m]; 0 -> 0.2 * smallest diameter
    int sort_every_rebuilds = 10;            // reorder particles by cell every k list rebuilds (0: never)
    int check_every_steps = 200;             // run-time sanity check interval (0: never)
    real max_speed = 50.0;                   // a particle faster than this aborts the run [m s^-1]
    DtGuard dt_guard{};                      // set-up check of dt against contact time scales
    int threads = 1;                         // OpenMP threads of the force loops (0: omp_get_max_threads())
    // Chunks of the pair loop per thread (with two or more threads); thread t runs the t-th run
    // of consecutive chunks, so it keeps the particles the other loops give it. Two per thread
    // against one on the dense settled bed (107,800 particles, 2 threads): a median 1.12x the
    // particle-steps/s over 9 alternating pairs, from less CPU time per particle-step; the
    // sparse fluidized bed unchanged (docs/performance.md, "Session 16"). Bit-identical run to
    // run for given threads and chunks_per_thread; other values change the force sums' round-off.
    int chunks_per_thread = 2;
    PairKernel pair_kernel = PairKernel::automatic;  // pair-force loop (same results; speed)
    // Hand the heap's free memory back to the system during each list rebuild (glibc malloc_trim):
    // a lower peak (at 430,360 particles 496 instead of 543 B per particle, 612 instead of 701
    // across rebuilds) for a slower rebuild, whose buffers are then faulted in afresh (at
    // 107,800 particles about 170 instead of 10 ms per rebuild; docs/performance.md).
    bool return_memory_on_rebuild = false;
    // How far ahead of its current row the blocked pair kernel requests the particles' lines
    // (x, v, w, R, m, F, T), in particles: -1 the list's reach (the 99th percentile of the
    // rows' largest j - i, plus a margin), 0 none, k > 0 that many. A particle's lines are first touched
    // as a candidate j at the reach; once the bed outgrows the cache those misses went unhidden
    // (docs/performance.md, "Session 11"). The same values either way.
    Index prefetch_ahead = -1;

    void validate() const {
      require_positive("dt", dt);
      for (int a = 0; a < 3; ++a) require_finite("gravity", gravity[a]);
      require_non_negative("skin", skin);
      require_non_negative("sort_every_rebuilds", sort_every_rebuilds);
      require_non_negative("check_every_steps", check_every_steps);
      require_positive("max_speed", max_speed);
      require_non_negative("threads", threads);
      require_in_range("chunks_per_thread", chunks_per_thread, 1, 64);
      if (prefetch_ahead < -1)
        throw InvalidParameter("prefetch_ahead", static_cast<double>(prefetch_ahead), "-1 (the list's reach), 0 (none) or > 0");
      // Checked even when disabled: a NaN left in a switched-off guard is still bad input.
      dt_guard.validate();
    }
  };

  DemEngine(particles::ParticleStore store, particles::MaterialTable materials, search::Domain domain,
            const Params& params, ContactModel model = ContactModel{})
      : store_(std::move(store)), materials_(std::move(materials)), domain_(domain), params_(params),
        model_(std::move(model)) {
    params_.validate();
    domain_.validate();
    validate_particles();
    const real smallest = store_.size() > 0 ? store_.radius.minCoeff() : 0.0;
    if (params_.skin == 0.0) params_.skin = 0.4 * smallest;
    threads_ = resolve_threads(params_.threads);
    blocked_ = (params_.pair_kernel == PairKernel::automatic ? automatic_kernel : params_.pair_kernel) == PairKernel::blocked;
    typename BroadPhase::Params search_params{};
    search_params.skin = params_.skin;
    search_params.max_threads = threads_;
    broad_phase_ = BroadPhase(search_params);
    prepare_coefficients();
    check_dt_against_contacts(params_.dt, store_, materials_, params_.dt_guard, model_);
    if constexpr (has_walls) {
      walls_ = domain_walls(domain_);
      for (const auto& wall : walls_)
        for (int a = 0; a < 3; ++a) {
          wall_point_.push_back(wall.point[a]);
          wall_normal_.push_back(wall.normal[a]);
        }
    }
    const Index n3 = 3 * store_.size();
    motion_.resize(n3, integrates_rotation ? n3 : 0);
    if constexpr (!rates_from_forces) {
      acceleration_.setZero(3, store_.size());
      if constexpr (integrates_rotation) angular_acceleration_.setZero(3, store_.size());
    }
  }

  void step() {
    begin_step();
    compute_contact_forces();
    finish_step();
  }

  void begin_step() {
    if constexpr (Motion::forces_after_drift) {
      if (step_ == 0 && !initial_forces_done_) {
        // Velocity Verlet needs a_0: evaluate the forces once at the initial state.
        prepare_lists();
        reset_forces();
        compute_contact_forces();
        compute_accelerations();
        initial_forces_done_ = true;
      }
    }
    const Index n3 = 3 * store_.size();
    motion_.before_forces(store_.position.data(), store_.velocity.data(), acceleration_.data(), n3, params_.dt);
    if constexpr (integrates_rotation)
      motion_.spin_before_forces(store_.angular_velocity.data(), angular_acceleration_.data(), n3, params_.dt);
    prepare_lists();
    reset_forces();
  }

  void compute_contact_forces() {
    bool periodic = domain_.periodic[0] || domain_.periodic[1] || domain_.periodic[2];
    if (periodic)
      pair_loop<true>();
    else
      pair_loop<false>();
    // The blocked kernel adds the wall contacts of each block of particles inside the pair loop.
    if constexpr (has_walls)
      if (!blocked_) wall_loop();
  }

  void finish_step() {
    const Index n3 = 3 * store_.size();
    if constexpr (rates_from_forces && detail::HasFusedAdvance<Motion>::value) {
      motion_.after_forces_fused(store_.position.data(), store_.velocity.data(), store_.force.data(),
                                 store_.inverse_mass.data(), integrates_rotation ? store_.angular_velocity.data() : nullptr,
                                 integrates_rotation ? store_.torque.data() : nullptr,
                                 integrates_rotation ? store_.inverse_inertia.data() : nullptr, n3, params_.dt, force_threads());
    } else if constexpr (rates_from_forces) {
      motion_.after_forces_scaled(store_.position.data(), store_.velocity.data(), store_.force.data(),
                                  store_.inverse_mass.data(), n3, params_.dt);
      if constexpr (integrates_rotation)
        motion_.spin_after_forces_scaled(store_.angular_velocity.data(), store_.torque.data(),
                                         store_.inverse_inertia.data(), n3, params_.dt);
    } else {
      compute_accelerations();
      motion_.after_forces(store_.position.data(), store_.velocity.data(), acceleration_.data(), n3, params_.dt);
      if constexpr (integrates_rotation)
        motion_.spin_after_forces(store_.angular_velocity.data(), angular_acceleration_.data(), n3, params_.dt);
    }
    complete_step();
  }
  // finish_step() with `before_block(b)` run on each of the caller's blocks of particles
  // (blocks(), begin(b), end(b): consecutive ranges covering them all) just before the integrator
  // advances the block, on the integrator's threads (CoupledScene adds the coupling forces so,
  // while the block's forces and velocities are still in cache). The same bits as running every
  // before_block and then finish_step(), which is what a motion without the fused pass does.
  template <class Blocks, class BeforeBlock>
  void finish_step_blocks(const Blocks& blocks, BeforeBlock&& before_block) {
    if constexpr (rates_from_forces && detail::HasFusedAdvance<Motion>::value) {
      motion_.after_forces_blocks(store_.position.data(), store_.velocity.data(), store_.force.data(),
                                  store_.inverse_mass.data(), integrates_rotation ? store_.angular_velocity.data() : nullptr,
                                  integrates_rotation ? store_.torque.data() : nullptr,
                                  integrates_rotation ? store_.inverse_inertia.data() : nullptr, 3 * store_.size(),
                                  params_.dt, force_threads(), blocks, before_block);
      complete_step();
    } else {
      const Index count = blocks.blocks();
      const int team = force_threads();
      (void)team;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#endif
      for (Index b = 0; b < count; ++b) before_block(b);
      finish_step();
    }
  }

  // Aborts with step, particle id and quantity on NaN/Inf, runaway speed or a particle outside the box.
  void check_state() const {
    // A pass without exits or strings first (it runs at every rebuild: building the message's
    // string per particle was 2.6 ms of a 107,800-particle rebuild), then the first offender.
    const Index n = store_.size();
    const real* x = store_.position.data();
    const real* v = store_.velocity.data();
    const real* r = store_.radius.data();
    real lower[3], upper[3];
    for (int a = 0; a < 3; ++a) {
      const bool bounded = !domain_.periodic[static_cast<std::size_t>(a)];
      lower[a] = bounded ? domain_.lower[a] : -std::numeric_limits<real>::infinity();
      upper[a] = bounded ? domain_.upper[a] : std::numeric_limits<real>::infinity();
    }
    const real max_speed2 = params_.max_speed * params_.max_speed;
    int bad = 0;
    for (Index i = 0; i < n; ++i) {
      const real v2 = v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2];
      bool ok = v2 <= max_speed2;  // false for a NaN too
      for (int a = 0; a < 3; ++a) ok = ok && x[3 * i + a] >= lower[a] - r[i] && x[3 * i + a] <= upper[a] + r[i];
      bad |= !ok;  // a NaN position fails both comparisons; an infinite one the bound on a bounded axis
      for (int a = 0; a < 3; ++a) bad |= !std::isfinite(x[3 * i + a]);
    }
    if (bad) report_bad_state();
  }

  // The first particle that check_state's pass flagged, thrown with its id and quantity.
  FLUIDBED_COLD_THROW void report_bad_state() const {
    const Index n = store_.size();
    for (Index i = 0; i < n; ++i) {
      const Index id = store_.id[static_cast<std::size_t>(i)];
      const std::string who = "particle id " + std::to_string(id);
      // Velocities first: a NaN force reaches the velocity, then the position.
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite(store_.velocity(a, i))) throw RunAborted(step_, who, axis_name("velocity", a), store_.velocity(a, i));
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(store_.position(a, i))) throw RunAborted(step_, who, axis_name("position", a), store_.position(a, i));
        if (!domain_.periodic[a]) {
          const real r = store_.radius(i);
          if (store_.position(a, i) < domain_.lower[a] - r || store_.position(a, i) > domain_.upper[a] + r)
            throw RunAborted(step_, who, axis_name("position", a), store_.position(a, i),
                             "outside the domain [" + std::to_string(domain_.lower[a]) + ", " +
                                 std::to_string(domain_.upper[a]) + "] m");
        }
      }
      const real speed2 = store_.velocity.col(i).squaredNorm();  // check_state's criterion
      if (!(speed2 <= params_.max_speed * params_.max_speed))
        throw RunAborted(step_, who, "speed [m/s]", std::sqrt(speed2), "above max_speed " + std::to_string(params_.max_speed));
    }
    throw RunAborted(step_, "particles", "state check", 0.0, "flagged but no offender found (internal error)");
  }

  // Diagnostics.
  real kinetic_energy() const {
    real e = 0.0;
    for (Index i = 0; i < store_.size(); ++i) {
      e += 0.5 * store_.mass(i) * store_.velocity.col(i).squaredNorm();
      if constexpr (integrates_rotation)
        e += 0.5 / store_.inverse_inertia(i) * store_.angular_velocity.col(i).squaredNorm();
    }
    return e;
  }
  Index contact_count() const { return pair_contacts_ + wall_contacts_; }
  Index pair_contact_count() const { return pair_contacts_; }
  Index wall_contact_count() const { return wall_contacts_; }
  Index list_rebuilds() const { return rebuilds_; }
  // The pair kernel's lookahead in particles (Params::prefetch_ahead, resolved at each rebuild).
  Index prefetch_ahead() const { return prefetch_ahead_; }
  // List rebuilds that reordered the particles (Params::sort_every_rebuilds): per-particle data
  // kept outside the engine (e.g. CoupledScene's transfer weights) is stale only after these.
  Index particle_reorders() const { return reorders_; }
  // Threads asked for (Params::threads resolved), and those the force loops use since the last
  // rebuild (fewer for a small bed); the pair loop's chunks are in pair_partition().
  int threads() const { return threads_; }
  int force_threads() const { return std::max(1, team_); }
  // Rows of the pair list whose pairs cross a chunk boundary (run after the chunks' interiors).
  Index seam_rows() const { return partition_.seam_rows(); }
  const ChunkPartition& pair_partition() const { return partition_; }
  long long step_count() const { return step_; }
  real time() const { return static_cast<real>(step_) * params_.dt; }
  const Params& params() const { return params_; }
  const search::Domain& domain() const { return domain_; }
  const particles::MaterialTable& materials() const { return materials_; }
  particles::ParticleStore& particles() { return store_; }
  const particles::ParticleStore& particles() const { return store_; }
  const BroadPhase& broad_phase() const { return broad_phase_; }
  Motion& motion() { return motion_; }
  // Contacts per particle, counted in the last force evaluation (walls included).
  std::vector<int> contacts_per_particle() const {
    std::vector<int> count(static_cast<std::size_t>(store_.size()), 0);
    const auto& off = broad_phase_.offsets();
    const auto& nb = broad_phase_.neighbors();
    for (Index i = 0; i < store_.size(); ++i)
      for (Index k = off[i]; k < off[i + 1]; ++k) {
        const Index j = nb[static_cast<std::size_t>(k)];
        const Vec3 d = domain_.minimum_image(store_.position.col(j) - store_.position.col(i));
        if (d.norm() < store_.radius(i) + store_.radius(j)) {
          ++count[static_cast<std::size_t>(i)];
          ++count[static_cast<std::size_t>(j)];
        }
      }
    if constexpr (has_walls)
      for (Index i = 0; i < store_.size(); ++i)
        for (const auto& wall : walls_) {
          contact::PairGeometry g;
          if (contact::wall_contact(wall, store_.position.col(i), store_.velocity.col(i), store_.angular_velocity.col(i),
                                    store_.radius(i), store_.mass(i), g))
            ++count[static_cast<std::size_t>(i)];
        }
    return count;
  }
  // Forces a list rebuild (and reorder, when due) at the next step, e.g. after moving particles by hand.
  void invalidate_lists() { force_rebuild_ = true; }

  // Everything the next step reads, for a bit-identical restart (scene/scene_checkpoint.hpp,
  // tests/physics/restart_test.cpp): particles, accelerations, integrator histories, pair and
  // wall contact history with their lists, counters, and the pair list's reference positions
  // (load rebuilds the list from them, the build being deterministic, and checks it equals the
  // saved one). Call between steps. Load into an engine of the same recipe, materials, domain,
  // Params and particle count; bit-identity also needs the same `threads` (the chunks fix the
  // order of the force sums). Writer/Reader: io::CheckpointWriter/Reader.
  template <class Writer>
  void save_state(Writer& out) const {
    out.write_value("dem.particles", static_cast<long long>(store_.size()));
    out.write_value("dem.dt", params_.dt);
    out.write_value("dem.skin", params_.skin);
    const long long counters[5] = {step_, static_cast<long long>(rebuilds_), static_cast<long long>(pair_contacts_),
                                   static_cast<long long>(wall_contacts_), static_cast<long long>(reorders_)};
    out.write("dem.counters", counters, 5);
    const int flags[2] = {force_rebuild_ ? 1 : 0, initial_forces_done_ ? 1 : 0};
    out.write("dem.flags", flags, 2);
    auto write_block = [&](const std::string& name, const auto& block) {
      out.write("dem." + name, block.data(), static_cast<std::size_t>(block.size()));
    };
    particle_blocks(store_, write_block);
    write_block("acceleration", acceleration_);
    write_block("angular_acceleration", angular_acceleration_);
    motion_.save_state(out, "dem.motion");
    out.write("dem.pair_history", pair_history_);
    out.write("dem.wall_history", wall_history_);
    out.write("dem.wall_offsets", wall_offsets());
    out.write("dem.wall_index", wall_index_);
    const Matrix3X& reference = broad_phase_.reference_position();
    out.write("dem.list_reference", reference.data(), static_cast<std::size_t>(rebuilds_ > 0 ? reference.size() : 0));
    out.write("dem.list_offsets", broad_phase_.offsets());
    out.write("dem.list_neighbors", broad_phase_.neighbors());
  }
  // The particles alone from the start of a save_state() record sequence, e.g. to build the
  // engine (or scene) that load_state() then completes.
  template <class Reader>
  static particles::ParticleStore read_particles(Reader& in) {
    const long long n = in.template read_value<long long>("dem.particles");
    require_in_range("checkpoint dem.particles", double(n), 0.0, 2147483646.0);
    in.template read_value<real>("dem.dt");
    in.template read_value<real>("dem.skin");
    long long counters[5];
    in.read("dem.counters", counters, 5);
    int flags[2];
    in.read("dem.flags", flags, 2);
    particles::ParticleStore p;
    p.resize(static_cast<Index>(n));
    particle_blocks(p, [&](const std::string& name, auto& block) {
      in.read("dem." + name, block.data(), static_cast<std::size_t>(block.size()));
    });
    return p;
  }
  template <class Reader>
  void load_state(Reader& in) {
    const Index n = store_.size();
    const long long saved = in.template read_value<long long>("dem.particles");
    if (saved != n) throw InvalidParameter("checkpoint dem.particles", double(saved), "this engine's " + std::to_string(n));
    for (const char* name : {"dem.dt", "dem.skin"}) {
      const real value = in.template read_value<real>(name);
      const real own = std::string(name) == "dem.dt" ? params_.dt : params_.skin;
      if (value != own) throw InvalidParameter(std::string("checkpoint ") + name, value, "this engine's " + std::to_string(own));
    }
    long long counters[5];
    in.read("dem.counters", counters, 5);
    int flags[2];
    in.read("dem.flags", flags, 2);
    step_ = counters[0];
    rebuilds_ = static_cast<Index>(counters[1]);
    pair_contacts_ = static_cast<Index>(counters[2]);
    wall_contacts_ = static_cast<Index>(counters[3]);
    reorders_ = static_cast<Index>(counters[4]);
    force_rebuild_ = flags[0] != 0;
    initial_forces_done_ = flags[1] != 0;
    auto read_block = [&](const std::string& name, auto& block) {
      in.read("dem." + name, block.data(), static_cast<std::size_t>(block.size()));
    };
    particle_blocks(store_, read_block);
    read_block("acceleration", acceleration_);
    read_block("angular_acceleration", angular_acceleration_);
    // Indices that the next step dereferences are checked, so a corrupt file cannot make it read
    // out of bounds: materials, ids (a permutation of 0..N-1, as ParticleStore::resize makes them).
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    for (Index i = 0; i < n; ++i) {
      const int m = store_.material[static_cast<std::size_t>(i)];
      if (m < 0 || m >= materials_.size())
        throw InvalidParameter("checkpoint particle[" + std::to_string(i) + "].material", m,
                               "[0, " + std::to_string(materials_.size() - 1) + "]");
      const Index id = store_.id[static_cast<std::size_t>(i)];
      if (id < 0 || id >= n || seen[static_cast<std::size_t>(id)]++)
        throw InvalidParameter("checkpoint particle[" + std::to_string(i) + "].id", double(id), "each of 0.." + std::to_string(n - 1) + " once");
    }
    check_state();
    motion_.load_state(in, "dem.motion");
    in.read("dem.pair_history", pair_history_);
    in.read("dem.wall_history", wall_history_);
    std::vector<Index> wall_offsets;
    in.read("dem.wall_offsets", wall_offsets);
    in.read("dem.wall_index", wall_index_);
    std::vector<real> reference;
    std::vector<Index> offsets;
    std::vector<std::int32_t> neighbors;
    in.read("dem.list_reference", reference);
    in.read("dem.list_offsets", offsets);
    in.read("dem.list_neighbors", neighbors);
    if (rebuilds_ == 0) return;  // the next step builds the lists from scratch
    if (reference.size() != static_cast<std::size_t>(3 * n))
      throw InvalidParameter("checkpoint dem.list_reference size", double(reference.size()), std::to_string(3 * n));
    broad_phase_.build(Eigen::Map<const Matrix3X>(reference.data(), 3, n), store_.radius, domain_);
    if (broad_phase_.offsets() != offsets || broad_phase_.neighbors() != neighbors)
      throw InvalidParameter("checkpoint dem.list_neighbors", double(neighbors.size()),
                             "the pair list rebuilt from the saved reference positions (same skin and stencil)");
    const std::size_t h = static_cast<std::size_t>(history_size);
    if (pair_history_.size() != neighbors.size() * h || wall_offsets.size() != static_cast<std::size_t>(has_walls ? n + 1 : 0) ||
        wall_history_.size() != wall_index_.size() * h)
      throw InvalidParameter("checkpoint dem.pair_history size", double(pair_history_.size()),
                             "history_size x the list's and the wall list's entries");
    bool wall_csr = wall_offsets.empty() || (wall_offsets.front() == 0 && wall_offsets.back() == Index(wall_index_.size()));
    for (std::size_t i = 1; i < wall_offsets.size(); ++i) wall_csr = wall_csr && wall_offsets[i] >= wall_offsets[i - 1];
    if (!wall_csr)
      throw InvalidParameter("checkpoint dem.wall_offsets", double(wall_offsets.size()), "a CSR offset array over dem.wall_index");
    for (std::int32_t w : wall_index_)
      if (w < 0 || w >= static_cast<std::int32_t>(walls_.size()))
        throw InvalidParameter("checkpoint dem.wall_index", w, "[0, " + std::to_string(walls_.size()) + ")");
    wall_particle_.resize(wall_index_.size());
    for (std::size_t i = 0; i + 1 < wall_offsets.size(); ++i)
      for (Index k = wall_offsets[i]; k < wall_offsets[i + 1]; ++k) wall_particle_[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(i);
    partition_pairs();
  }

 private:
  // Periodic wrap, the step count, the state check (the end of finish_step()).
  void complete_step() {
    domain_.wrap(store_.position);
    ++step_;
    if (params_.check_every_steps > 0 && step_ % params_.check_every_steps == 0) check_state();
  }

  // The particle store's blocks of a checkpoint, in a fixed order (Store: const or not).
  template <class Store, class Visit>
  static void particle_blocks(Store& p, Visit&& visit) {
    visit("position", p.position);
    visit("velocity", p.velocity);
    visit("angular_velocity", p.angular_velocity);
    visit("force", p.force);
    visit("torque", p.torque);
    visit("radius", p.radius);
    visit("mass", p.mass);
    visit("inverse_mass", p.inverse_mass);
    visit("inverse_inertia", p.inverse_inertia);
    visit("material", p.material);
    visit("id", p.id);
  }

  static std::string axis_name(const char* q, int a) { return std::string(q) + "." + "xyz"[a]; }

  void validate_particles() const {
    const Index n = store_.size();
    for (Index i = 0; i < n; ++i) {
      const std::string who = "particle[" + std::to_string(i) + "]";
      require_positive(who + ".radius", store_.radius(i));
      require_positive(who + ".mass", store_.mass(i));
      const int m = store_.material[static_cast<std::size_t>(i)];
      if (m < 0 || m >= materials_.size())
        throw InvalidParameter(who + ".material", m, "[0, " + std::to_string(materials_.size() - 1) + "]");
      for (int a = 0; a < 3; ++a) {
        require_finite(who + ".position", store_.position(a, i));
        if (!domain_.periodic[a] &&
            (store_.position(a, i) < domain_.lower[a] || store_.position(a, i) > domain_.upper[a]))
          throw InvalidParameter(who + ".position." + std::string(1, "xyz"[a]), store_.position(a, i),
                                 "[" + std::to_string(domain_.lower[a]) + ", " + std::to_string(domain_.upper[a]) + "]");
      }
    }
  }

  void prepare_coefficients() {
    const int m = materials_.size();
    pair_coefficients_.clear();
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) pair_coefficients_.push_back(model_.coefficients(materials_.pair(a, b)));
    wall_coefficients_.clear();
    for (int a = 0; a < m; ++a) wall_coefficients_.push_back(model_.coefficients(materials_.wall(a)));
    single_material_ = m == 1;
  }

  static std::vector<contact::PlaneWall> domain_walls(const search::Domain& domain) {
    std::vector<contact::PlaneWall> walls;
    for (int a = 0; a < 3; ++a) {
      if (domain.periodic[a]) continue;
      Vec3 n = Vec3::Zero();
      n[a] = 1.0;
      walls.push_back(contact::PlaneWall{domain.lower, n});
      walls.push_back(contact::PlaneWall{domain.upper, -n});
    }
    return walls;
  }

  // Rebuilds the lists when the broad phase says so, reordering the particles by cell every
  // `sort_every_rebuilds` rebuilds; history is carried across by particle ids.
  void prepare_lists() {
    const bool first = rebuilds_ == 0;
    if (!first && !force_rebuild_ && !broad_phase_.needs_rebuild(store_.position, store_.radius, domain_)) return;
    force_rebuild_ = false;
    // A NaN or a particle that left the box makes the broad phase rebuild at once: report it
    // as a run failure (step, particle id, quantity) rather than as a search input error.
    if (!first) check_state();
    if constexpr (has_history) {
      // Keyed by index, so the restore below reads the rows in order (the sort's `order` maps back).
      pair_snapshot_.capture_by_index(broad_phase_.offsets(), broad_phase_.neighbors(), pair_history_, store_.size(),
                                      rebuild_threads());
      if constexpr (has_walls) wall_snapshot_.capture(wall_offsets(), wall_index_, wall_history_, store_.id, false);
      // The snapshot holds what survives; the old per-candidate arrays go before the build.
      std::vector<HistoryReal>().swap(pair_history_);
      std::vector<std::uint8_t>().swap(touching_);
    }
    std::vector<Index> order;  // new index -> index before this rebuild (empty: not reordered)
    if (params_.sort_every_rebuilds > 0 && rebuilds_ % params_.sort_every_rebuilds == 0) {
      order = broad_phase_.cell_order(store_.position, store_.radius, domain_);
      ++reorders_;
      store_.permute(order);
      motion_.permute(order, 3);
      if constexpr (!rates_from_forces) {
        permute_columns(acceleration_, order);
        if constexpr (integrates_rotation) permute_columns(angular_acceleration_, order);
      }
    }
    if (!has_history || pair_snapshot_.size() == 0) std::vector<Index>().swap(order);  // no restore needs it
    broad_phase_.build(store_.position, store_.radius, domain_);
    if (params_.return_memory_on_rebuild) release_free_heap();  // before the history is allocated again
    ++rebuilds_;
    if constexpr (has_history) {
      const auto& off = broad_phase_.offsets();
      const auto& nb = broad_phase_.neighbors();
      pair_history_.assign(nb.size() * history_size, HistoryReal(0));
      if (pair_snapshot_.size() > 0) {
        // Each particle fills its own candidates' entries: any thread count, the same history.
        const Index n = store_.size();
        const int team = rebuild_threads();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#else
        (void)team;
#endif
        for (Index i = 0; i < n; ++i) {
          // The snapshot's keys are the indices before the sort.
          auto before = [&](Index j) { return order.empty() ? j : order[static_cast<std::size_t>(j)]; };
          for (Index k = off[i]; k < off[i + 1]; ++k)
            pair_snapshot_.restore(before(i), before(nb[static_cast<std::size_t>(k)]), pair_history_.data() + k * history_size);
        }
      }
      pair_snapshot_.clear();
    }
    if constexpr (has_walls) build_wall_candidates();
    if constexpr (has_history) wall_snapshot_.clear();
    partition_pairs();
    if (params_.return_memory_on_rebuild) release_free_heap();  // and the snapshot's
  }

  // With Params::return_memory_on_rebuild: the build's scratch (cell bins, sorted copy, scan
  // buffers: about 100 B per particle) is freed but, in glibc, stays resident inside the heap,
  // where the history allocated next only partly reuses it: hand it back to the system (peak
  // memory, docs/performance.md). Elsewhere a no-op.
  static void release_free_heap() {
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
  }

  static void permute_columns(Matrix3X& field, const std::vector<Index>& order) {
    Matrix3X out(3, field.cols());
    for (std::size_t k = 0; k < order.size(); ++k) out.col(static_cast<Index>(k)) = field.col(order[k]);
    field.swap(out);
  }

  // Particle–wall candidates: within radius + skin of a wall plane at the rebuild, listed as
  // (particle, wall) in particle order (only the few particles near a wall cost anything).
  void build_wall_candidates() {
    const Index n = store_.size();
    wall_particle_.clear();
    wall_index_.clear();
    // Which walls each particle is near, as one bit per wall (a loop over particles per wall,
    // which vectorises), then the list in particle order: 1.3 ms at 107,800 particles as a
    // particle-by-particle search with appends (docs/performance.md, "Session 9").
    if (walls_.size() > 32) throw InvalidParameter("wall count", double(walls_.size()), "at most 32 (a bit each)");
    std::vector<std::uint32_t> near_walls(static_cast<std::size_t>(n), 0u);
    std::uint32_t* near = near_walls.data();
    const real* x = store_.position.data();
    const real* r = store_.radius.data();
    const real skin = params_.skin;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const Vec3& pw = walls_[w].point;
      const Vec3& nw = walls_[w].normal;
      const auto bit = static_cast<std::uint32_t>(1u << w);
      for (Index i = 0; i < n; ++i) {
        const real distance = (x[3 * i] - pw[0]) * nw[0] + (x[3 * i + 1] - pw[1]) * nw[1] + (x[3 * i + 2] - pw[2]) * nw[2];
        near[i] |= distance < r[i] + skin ? bit : 0u;
      }
    }
    for (Index i = 0; i < n; ++i)
      if (near[i] != 0u)
        for (std::size_t w = 0; w < walls_.size(); ++w)
          if (near[i] >> w & 1u) {
            wall_particle_.push_back(static_cast<std::int32_t>(i));
            wall_index_.push_back(static_cast<std::int32_t>(w));
          }
    wall_particle_.shrink_to_fit();
    wall_index_.shrink_to_fit();
    if constexpr (has_history) {
      wall_history_.assign(wall_index_.size() * history_size, HistoryReal(0));
      if (wall_snapshot_.size() > 0)
        for (std::size_t k = 0; k < wall_index_.size(); ++k)
          wall_snapshot_.restore(store_.id[static_cast<std::size_t>(wall_particle_[k])], wall_index_[k],
                                 wall_history_.data() + k * history_size, false);
    }
  }

  // The wall list as CSR offsets per particle (checkpoints and history snapshots).
  std::vector<Index> wall_offsets() const {
    if constexpr (!has_walls) return {};
    std::vector<Index> offsets(static_cast<std::size_t>(store_.size() + 1), 0);
    for (std::int32_t i : wall_particle_) ++offsets[static_cast<std::size_t>(i) + 1];
    for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
    return offsets;
  }

  static int resolve_threads(int requested) {
#ifdef _OPENMP
    return requested > 0 ? requested : omp_get_max_threads();
#else
    (void)requested;
    return 1;
#endif
  }

  // Fewer particles than this per chunk: the chunks' set-up costs more than the threads save.
  static constexpr Index min_particles_per_chunk = 2000;

  // Cuts the particles into contiguous chunks of about equal work (particles + candidates + the
  // contacts at the list's build, weighted), each with its interior and seam rows
  // (scene/chunk_partition.hpp): chunks_per_thread per thread of the team, at least
  // min_particles_per_chunk particles each (the team shrinks first).
  void partition_pairs() {
    const Index n = store_.size();
    const auto& nb = broad_phase_.neighbors();
    const Index most_chunks = std::max<Index>(1, n / min_particles_per_chunk);
    const int team = static_cast<int>(std::min<Index>(threads_, most_chunks));
    const int chunks = team > 1 ? static_cast<int>(std::max<Index>(team, std::min<Index>(Index(team) * params_.chunks_per_thread, most_chunks))) : 1;
    team_ = team;
    if (team > 1) {
      count_row_contacts();
      partition_.build(broad_phase_.offsets(), nb, n, chunks, row_contacts_.data());
      std::vector<std::int32_t>().swap(row_contacts_);
    } else {
      partition_.build(broad_phase_.offsets(), nb, n, 1);
    }
    // The pair kernel indexes with 32-bit ints (what GCC can gather with).
    const double reach = std::max(3.0 * double(n), double(std::max(1, history_size)) * double(nb.size()));
    if (reach >= 2147483647.0)
      throw InvalidParameter("particles x 3 or pair candidates x history size", reach, "below 2^31 - 1 (32-bit kernel indices)");
    blocks_.resize(static_cast<std::size_t>(chunks));
    for (auto& block : blocks_) block.reserve(Kernel::Block::default_capacity);
    refresh_touching();
    prefetch_ahead_ = params_.prefetch_ahead >= 0 ? params_.prefetch_ahead : list_reach() + prefetch_margin;
  }

  // How far ahead the rows list their candidates: the 99th percentile over the rows of each
  // row's largest j - i (j > i in the half list). A percentile, not the maximum: on a periodic
  // axis the few rows at the seam list partners a whole period away.
  Index list_reach() const {
    const Index n = store_.size();
    if (n == 0) return 0;
    const auto& off = broad_phase_.offsets();
    const std::int32_t* nb = broad_phase_.neighbors().data();
    std::vector<std::int32_t> reach(static_cast<std::size_t>(n), 0);  // 32-bit: as the kernel's indices
    for (Index i = 0; i < n; ++i) {
      std::int32_t r = 0;
      for (Index k = off[i]; k < off[i + 1]; ++k) r = std::max(r, nb[k] - static_cast<std::int32_t>(i));
      reach[static_cast<std::size_t>(i)] = r;
    }
    const auto at = reach.begin() + static_cast<std::ptrdiff_t>(n - 1 - (n - 1) / 100);
    std::nth_element(reach.begin(), at, reach.end());
    return *at;
  }
  // Past the reach: a particle's lines are requested this many rows before its first touch.
  static constexpr Index prefetch_margin = 16;

  // row_contacts_[i]: row i's candidates in contact at the list's build (the pair kernel's test
  // on the build's positions), for the partition's work estimate: a contact costs about 3
  // candidates' test (chunk_partition.hpp). The build's positions, not the current ones: a
  // checkpoint restores them, so a restarted run cuts the same chunks and keeps its bits.
  void count_row_contacts() {
    const Index n = store_.size();
    const Index* off = broad_phase_.offsets().data();
    const std::int32_t* nb = broad_phase_.neighbors().data();
    const real* x = broad_phase_.reference_position().data();
    const real* radius = store_.radius.data();
    const bool periodic = domain_.any_periodic();
    row_contacts_.assign(static_cast<std::size_t>(n), 0);
    const int team = rebuild_threads();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#else
    (void)team;
#endif
    for (Index i = 0; i < n; ++i) {
      std::int32_t count = 0;
      for (Index k = off[i]; k < off[i + 1]; ++k) {
        const Index j = nb[k];
        Vec3 d(x[3 * j] - x[3 * i], x[3 * j + 1] - x[3 * i + 1], x[3 * j + 2] - x[3 * i + 2]);
        if (periodic) d = domain_.minimum_image(d);
        const real rsum = radius[i] + radius[j];
        count += d.squaredNorm() < rsum * rsum;
      }
      row_contacts_[static_cast<std::size_t>(i)] = count;
    }
  }

  // touching_[k] is set when candidate k's history may be non-zero (it touched at the last
  // evaluation); from the history itself after a rebuild or a checkpoint load. A zero history
  // with the flag set or not behaves the same, so the flags need not be saved.
  void refresh_touching() {
    if constexpr (has_history) {
      if (!blocked_) {
        std::vector<std::uint8_t>().swap(touching_);
        return;
      }
      const std::size_t m = broad_phase_.neighbors().size();
      touching_.resize(m);
      const HistoryReal* h = pair_history_.data();
      std::uint8_t* flag = touching_.data();
      // Integer ORs, no branch: the flags of a settled bed are unpredictable (about half set).
      const int team = rebuild_threads();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#else
      (void)team;
#endif
      for (std::size_t k = 0; k < m; ++k) {
        unsigned set = 0;
        for (int c = 0; c < history_size; ++c) set |= static_cast<unsigned>(h[k * history_size + c] != HistoryReal(0));
        flag[k] = static_cast<std::uint8_t>(set);
      }
    }
  }

  // Threads for the history snapshot and restore of a rebuild (few particles: one).
  int rebuild_threads() const { return store_.size() >= 20000 ? threads_ : 1; }

  // Chunks of the pair loop (set at each rebuild, with team_).
  int pair_chunks() const { return std::max(1, partition_.chunks()); }

  void reset_forces() {
    const Index n = store_.size();
    real* force = store_.force.data();
    const real* mass = store_.mass.data();
    const real gx = params_.gravity[0], gy = params_.gravity[1], gz = params_.gravity[2];
    const int team = force_threads();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#else
    (void)team;
#endif
    for (Index i = 0; i < n; ++i) {
      force[3 * i] = mass[i] * gx;
      force[3 * i + 1] = mass[i] * gy;
      force[3 * i + 2] = mass[i] * gz;
    }
    if constexpr (integrates_rotation) store_.torque.setZero();
  }

  // Pair forces of rows [i0, i1) (scene/pair_kernel.hpp), with thread `chunk`'s scratch blocks;
  // the rows write to particles below `write_end`, the bound of the kernel's lookahead prefetch
  // (its requests for write must not pull another thread's lines).
  template <bool Periodic>
  Index pair_range(int chunk, Index i0, Index i1, Index write_end) {
    real* force = store_.force.data();
    real* torque = store_.torque.data();
    const Index base = 0;
    typename Kernel::Inputs in;
    in.offsets = broad_phase_.offsets().data();
    in.neighbors = broad_phase_.neighbors().data();
    set_particle_inputs(in);
    in.coefficients = pair_coefficients_.data();
    in.materials = materials_.size();
    in.single_material = single_material_;
    if constexpr (has_history) {
      in.history = pair_history_.data();
      in.touching = touching_.data();
    }
    in.dt = params_.dt;
    in.domain = &domain_;
    in.model = &model_;
    in.prefetch_end = write_end;
    in.lead = prefetch_ahead_;
    if (!blocked_) return Kernel::template direct<Periodic>(in, i0, i1, force, torque, base);
    auto& block = blocks_[static_cast<std::size_t>(chunk)];
    if constexpr (!has_walls) {
      return Kernel::template blocked<Periodic>(in, i0, i1, block, force, torque, base);
    } else {
      // The wall candidates of each block of particles, while their lines are in cache: the
      // candidates are in particle order, so a cursor walks them along.
      const typename WallKernel::Inputs walls = wall_inputs();
      const std::int32_t* owner = wall_particle_.data();
      const std::size_t count = wall_particle_.size();
      auto k = static_cast<std::size_t>(std::lower_bound(owner, owner + count, static_cast<std::int32_t>(i0)) - owner);
      auto& wall_block = wall_blocks_[static_cast<std::size_t>(chunk)];
      Index touching_walls = 0;
      const Index pairs = Kernel::template blocked<Periodic>(
          in, i0, i1, block, force, torque, base, [&](Index, Index last, real* f, real* t) {
            std::size_t end = k;
            while (end < count && owner[end] < last) ++end;
            if (end > k) touching_walls += WallKernel::blocked(walls, k, end, wall_block, f, t);
            k = end;
          });
      wall_contacts_by_chunk_[static_cast<std::size_t>(chunk)] += touching_walls;
      return pairs;
    }
  }

  template <bool Periodic>
  void pair_loop() {
    const int team = force_threads();
    const int chunks = pair_chunks();
    if constexpr (has_walls) {
      wall_blocks_.resize(static_cast<std::size_t>(chunks));
      wall_contacts_by_chunk_.assign(static_cast<std::size_t>(chunks), 0);
    }
    // The blocked kernel's wall contacts, counted per chunk inside the pair loop.
    auto count_wall_contacts = [&] {
      if constexpr (has_walls)
        if (blocked_) {
          wall_contacts_ = 0;
          for (Index c : wall_contacts_by_chunk_) wall_contacts_ += c;
        }
    };
    if (chunks == 1) {
      if (blocks_.empty()) blocks_.resize(1);
      pair_contacts_ = pair_range<Periodic>(0, 0, store_.size(), store_.size());
      count_wall_contacts();
      return;
    }
    // The chunks' interiors at once, a run of consecutive chunks per thread (the particles the
    // other loops give the thread), then the seams (at once where their windows are disjoint).
    const ChunkPartition& part = partition_;
    const int seams = static_cast<int>(part.seams.size());
    Index contacts = 0;
#ifdef _OPENMP
#pragma omp parallel num_threads(team) reduction(+ : contacts)
#endif
    {
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
      for (int t = 0; t < chunks; ++t)
        contacts += pair_range<Periodic>(t, part.inner_begin[static_cast<std::size_t>(t)], part.inner_end[static_cast<std::size_t>(t)],
                                         part.begin[static_cast<std::size_t>(t + 1)]);
      if (part.seams_disjoint) {
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (int t = 0; t < seams; ++t)
          contacts += pair_range<Periodic>(t, part.seams[static_cast<std::size_t>(t)].first, part.seams[static_cast<std::size_t>(t)].last,
                                           part.seams[static_cast<std::size_t>(t)].hi);
      } else {
#ifdef _OPENMP
#pragma omp single
#endif
        for (int t = 0; t < seams; ++t)
          contacts += pair_range<Periodic>(0, part.seams[static_cast<std::size_t>(t)].first, part.seams[static_cast<std::size_t>(t)].last,
                                           part.seams[static_cast<std::size_t>(t)].hi);
      }
    }
    pair_contacts_ = contacts;
    count_wall_contacts();
  }

  // Over the wall candidates; chunk t takes those of its particles, so a particle's wall forces
  // are added by one thread in list order (bit-identical for any `threads`). The single-pass
  // build's loop; the blocked kernel evaluates the wall contacts inside its pair loop instead
  // (scene/wall_kernel.hpp, PairForceKernel::blocked's after_block).
  void wall_loop() {
    const int team = force_threads();
    const int chunks = pair_chunks();
    const typename WallKernel::Inputs in = wall_inputs();
    const std::int32_t* owner = wall_particle_.data();
    const std::size_t count = wall_particle_.size();
    Index contacts = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1) reduction(+ : contacts)
#endif
    for (int t = 0; t < chunks; ++t) {
      // Candidates of the particles of chunk t.
      const auto lo = static_cast<std::int32_t>(chunks > 1 ? partition_.begin[static_cast<std::size_t>(t)] : 0);
      const auto hi = static_cast<std::int32_t>(chunks > 1 ? partition_.begin[static_cast<std::size_t>(t + 1)] : store_.size());
      const auto k0 = static_cast<std::size_t>(std::lower_bound(owner, owner + count, lo) - owner);
      const auto k1 = static_cast<std::size_t>(std::lower_bound(owner, owner + count, hi) - owner);
      contacts += WallKernel::direct(in, k0, k1, store_.force.data(), store_.torque.data());
    }
    wall_contacts_ = contacts;
  }

  // The particle arrays a kernel reads (pair and wall kernels' Inputs).
  template <class Inputs>
  void set_particle_inputs(Inputs& in) const {
    in.position = store_.position.data();
    in.velocity = store_.velocity.data();
    in.angular_velocity = store_.angular_velocity.data();
    in.radius = store_.radius.data();
    in.mass = store_.mass.data();
    in.material = store_.material.data();
  }

  typename WallKernel::Inputs wall_inputs() {
    typename WallKernel::Inputs in;
    in.owner = wall_particle_.data();
    in.wall = wall_index_.data();
    in.wall_point = wall_point_.data();
    in.wall_normal = wall_normal_.data();
    in.walls = walls_.data();
    set_particle_inputs(in);
    in.coefficients = wall_coefficients_.data();
    in.single_material = wall_coefficients_.size() == 1;
    if constexpr (has_history) in.history = wall_history_.data();
    in.dt = params_.dt;
    in.model = &model_;
    return in;
  }

  void compute_accelerations() {
    const Index n = store_.size();
    const int team = force_threads();
    const real* force = store_.force.data();
    const real* torque = store_.torque.data();
    const real* inverse_mass = store_.inverse_mass.data();
    const real* inverse_inertia = store_.inverse_inertia.data();
    real* a = acceleration_.data();
    real* alpha = angular_acceleration_.data();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#else
    (void)team;
#endif
    for (Index i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) a[3 * i + c] = force[3 * i + c] * inverse_mass[i];
      if constexpr (integrates_rotation)
        for (int c = 0; c < 3; ++c) alpha[3 * i + c] = torque[3 * i + c] * inverse_inertia[i];
    }
  }

  particles::ParticleStore store_;
  particles::MaterialTable materials_;
  search::Domain domain_;
  Params params_;
  ContactModel model_;
  BroadPhase broad_phase_;
  Motion motion_;
  std::vector<Coefficients> pair_coefficients_, wall_coefficients_;
  bool single_material_ = true;
  std::vector<contact::PlaneWall> walls_;
  std::vector<real> wall_point_, wall_normal_;            // walls_ as plain reals (wall kernel)
  std::vector<typename WallKernel::Block> wall_blocks_;   // per chunk
  std::vector<Index> wall_contacts_by_chunk_;             // blocked kernel's wall contacts
  std::vector<std::int32_t> wall_particle_, wall_index_;  // wall candidates: (particle, wall)
  std::vector<HistoryReal> pair_history_, wall_history_;
  HistorySnapshot<(history_size > 0 ? history_size : 1), HistoryReal> pair_snapshot_, wall_snapshot_;
  Matrix3X acceleration_, angular_acceleration_;
  long long step_ = 0;
  Index rebuilds_ = 0, reorders_ = 0;
  Index pair_contacts_ = 0, wall_contacts_ = 0;
  bool force_rebuild_ = false;
  int threads_ = 1;
  int team_ = 1;              // threads of the force loops, set with the partition
  ChunkPartition partition_;  // the pair loop's chunks, interiors and seams
  std::vector<std::int32_t> row_contacts_;  // partition_pairs' scratch
  std::vector<typename Kernel::Block> blocks_;  // per chunk
  std::vector<std::uint8_t> touching_;   // per pair candidate (blocked kernel, recipes with history)
  bool blocked_ = false;                 // Params::pair_kernel resolved
  bool initial_forces_done_ = false;
  Index prefetch_ahead_ = 0;  // Params::prefetch_ahead resolved at each rebuild
};

}  // namespace fluidbed::scene
