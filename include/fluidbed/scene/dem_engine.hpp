// The DEM engine: particles, broad phase, contact model, walls and integrator assembled from
// a recipe of policies. One step is
//   begin_step()             integrator pre-force phase, list rebuild (history kept by ids), forces := m g
//   compute_contact_forces() particle–particle and particle–wall contacts
//   [a coupled scene adds gas forces to particles().force here]
//   finish_step()            accelerations, integrator post-force phase, periodic wrap, checks
// step() does all three. What a recipe leaves out costs nothing: without tangential history
// no history is stored or remapped and no rotation is integrated; without walls no wall loop
// runs; without periodic axes no minimum-image arithmetic is done (if constexpr / template
// dispatch outside the loops). Tested in tests/unit/scene/dem_engine_test.cpp and
// tests/physics/dem_*_test.cpp.
//
// Threads (Params::threads, OpenMP): the particles are cut into `threads` contiguous chunks of
// equal pair work at each list rebuild. Chunk 0 adds its pair forces straight into the store,
// chunk t > 0 into its own buffer spanning only the indices its pairs touch (cell-sorted
// particles keep that window near the chunk); the buffers are then added per particle in
// chunk order. No atomics, and the sums are bit-identical run to run for a fixed `threads`
// (one chunk: the serial order exactly). Measured in docs/performance.md.
#pragma once

#include <fluidbed/contact/wall.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>
#include <fluidbed/particles/particle_store.hpp>
#include <fluidbed/scene/contact_history.hpp>
#include <fluidbed/scene/dem_guards.hpp>
#include <fluidbed/search/verlet_list.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fluidbed::scene {

template <class Recipe>
class DemEngine {
 public:
  using ContactModel = typename Recipe::contact_model;
  using BroadPhase = typename Recipe::broad_phase;
  using Motion = typename Recipe::motion;
  using Coefficients = typename ContactModel::Coefficients;
  static constexpr int history_size = ContactModel::history_size;
  static constexpr bool has_history = history_size > 0;
  static constexpr bool integrates_rotation = ContactModel::needs_rotation;
  static constexpr bool has_walls = Recipe::walls;

  struct Params {
    real dt = 3.25e-7;                       // time step [s]
    Vec3 gravity = Vec3(0.0, -standard_gravity, 0.0);  // [m s^-2]
    real skin = 0.0;                         // Verlet skin [m]; 0 -> 0.2 * smallest diameter
    int sort_every_rebuilds = 10;            // reorder particles by cell every k list rebuilds (0: never)
    int check_every_steps = 200;             // run-time sanity check interval (0: never)
    real max_speed = 50.0;                   // a particle faster than this aborts the run [m s^-1]
    DtGuard dt_guard{};                      // set-up check of dt against contact time scales
    int threads = 1;                         // OpenMP chunks of the force loops (0: omp_get_max_threads())

    void validate() const {
      require_positive("dt", dt);
      for (int a = 0; a < 3; ++a) require_finite("gravity", gravity[a]);
      require_non_negative("skin", skin);
      require_non_negative("sort_every_rebuilds", sort_every_rebuilds);
      require_non_negative("check_every_steps", check_every_steps);
      require_positive("max_speed", max_speed);
      require_non_negative("threads", threads);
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
    typename BroadPhase::Params search_params{};
    search_params.skin = params_.skin;
    search_params.max_threads = threads_;
    broad_phase_ = BroadPhase(search_params);
    prepare_coefficients();
    check_dt_against_contacts(params_.dt, store_, materials_, params_.dt_guard, model_);
    if constexpr (has_walls) walls_ = domain_walls(domain_);
    const Index n3 = 3 * store_.size();
    motion_.resize(n3, integrates_rotation ? n3 : 0);
    acceleration_.setZero(3, store_.size());
    if constexpr (integrates_rotation) angular_acceleration_.setZero(3, store_.size());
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
    if constexpr (has_walls) wall_loop();
  }

  void finish_step() {
    compute_accelerations();
    const Index n3 = 3 * store_.size();
    motion_.after_forces(store_.position.data(), store_.velocity.data(), acceleration_.data(), n3, params_.dt);
    if constexpr (integrates_rotation)
      motion_.spin_after_forces(store_.angular_velocity.data(), angular_acceleration_.data(), n3, params_.dt);
    domain_.wrap(store_.position);
    ++step_;
    if (params_.check_every_steps > 0 && step_ % params_.check_every_steps == 0) check_state();
  }

  // Aborts with step, particle id and quantity on NaN/Inf, runaway speed or a particle outside the box.
  void check_state() const {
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
      const real speed = store_.velocity.col(i).norm();
      if (speed > params_.max_speed)
        throw RunAborted(step_, who, "speed [m/s]", speed, "above max_speed " + std::to_string(params_.max_speed));
    }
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
  // Chunks (OpenMP threads) of the force loops, and of the last rebuild's partition.
  int threads() const { return threads_; }
  int force_chunks() const { return static_cast<int>(chunk_begin_.size()) - 1; }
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

 private:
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
      pair_snapshot_.capture(broad_phase_.offsets(), broad_phase_.neighbors(), pair_history_, store_.id);
      if constexpr (has_walls) wall_snapshot_.capture(wall_offsets_, wall_index_, wall_history_, store_.id, false);
    }
    if (params_.sort_every_rebuilds > 0 && rebuilds_ % params_.sort_every_rebuilds == 0) {
      const std::vector<Index> order = broad_phase_.cell_order(store_.position, store_.radius, domain_);
      store_.permute(order);
      motion_.permute(order, 3);
      permute_columns(acceleration_, order);
      if constexpr (integrates_rotation) permute_columns(angular_acceleration_, order);
    }
    broad_phase_.build(store_.position, store_.radius, domain_);
    ++rebuilds_;
    if constexpr (has_history) {
      const auto& off = broad_phase_.offsets();
      const auto& nb = broad_phase_.neighbors();
      pair_history_.assign(nb.size() * history_size, 0.0);
      if (pair_snapshot_.size() > 0)
        for (Index i = 0; i < store_.size(); ++i)
          for (Index k = off[i]; k < off[i + 1]; ++k)
            pair_snapshot_.restore(store_.id[static_cast<std::size_t>(i)],
                                   store_.id[static_cast<std::size_t>(nb[static_cast<std::size_t>(k)])],
                                   pair_history_.data() + k * history_size);
    }
    if constexpr (has_walls) build_wall_candidates();
    partition_pairs();
  }

  static void permute_columns(Matrix3X& field, const std::vector<Index>& order) {
    Matrix3X out(3, field.cols());
    for (std::size_t k = 0; k < order.size(); ++k) out.col(static_cast<Index>(k)) = field.col(order[k]);
    field.swap(out);
  }

  // Particle–wall candidates: within radius + skin of a wall plane at the rebuild.
  void build_wall_candidates() {
    const Index n = store_.size();
    wall_offsets_.assign(static_cast<std::size_t>(n + 1), 0);
    wall_index_.clear();
    for (Index i = 0; i < n; ++i) {
      for (std::size_t w = 0; w < walls_.size(); ++w) {
        const real distance = (store_.position.col(i) - walls_[w].point).dot(walls_[w].normal);
        if (distance < store_.radius(i) + params_.skin) wall_index_.push_back(static_cast<std::int32_t>(w));
      }
      wall_offsets_[static_cast<std::size_t>(i + 1)] = static_cast<Index>(wall_index_.size());
    }
    if constexpr (has_history) {
      wall_history_.assign(wall_index_.size() * history_size, 0.0);
      if (wall_snapshot_.size() > 0)
        for (Index i = 0; i < n; ++i)
          for (Index k = wall_offsets_[i]; k < wall_offsets_[i + 1]; ++k)
            wall_snapshot_.restore(store_.id[static_cast<std::size_t>(i)], wall_index_[static_cast<std::size_t>(k)],
                                   wall_history_.data() + k * history_size, false);
    }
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

  // Cuts the particles into contiguous chunks of about equal work (candidates + particles) and
  // records, for chunk t > 0, the index window [lo, hi) its pairs write to.
  void partition_pairs() {
    const Index n = store_.size();
    const auto& off = broad_phase_.offsets();
    const auto& nb = broad_phase_.neighbors();
    const int team = static_cast<int>(std::max<Index>(1, std::min<Index>(threads_, n / min_particles_per_chunk)));
    chunk_begin_.assign(static_cast<std::size_t>(team + 1), n);
    chunk_begin_[0] = 0;
    const Index work = off[static_cast<std::size_t>(n)] + n;
    Index i = 0;
    for (int t = 1; t < team; ++t) {
      const Index target = work * t / team;
      while (i < n && off[static_cast<std::size_t>(i)] + i < target) ++i;
      chunk_begin_[static_cast<std::size_t>(t)] = i;
    }
    if (buffers_.size() < static_cast<std::size_t>(team)) buffers_.resize(static_cast<std::size_t>(team));
    for (int t = 1; t < team; ++t) {
      ForceBuffer& b = buffers_[static_cast<std::size_t>(t)];
      const Index i0 = chunk_begin_[static_cast<std::size_t>(t)], i1 = chunk_begin_[static_cast<std::size_t>(t + 1)];
      b.lo = i0;
      b.hi = i1;
      for (Index k = off[static_cast<std::size_t>(i0)]; k < off[static_cast<std::size_t>(i1)]; ++k) {
        const Index j = nb[static_cast<std::size_t>(k)];
        b.lo = std::min(b.lo, j);
        b.hi = std::max(b.hi, j + 1);
      }
      b.force.resize(static_cast<std::size_t>(3 * (b.hi - b.lo)));
      if constexpr (integrates_rotation) b.torque.resize(static_cast<std::size_t>(3 * (b.hi - b.lo)));
    }
    for (std::size_t t = static_cast<std::size_t>(team); t < buffers_.size(); ++t) buffers_[t] = ForceBuffer{};
  }

  int chunk_count() const { return chunk_begin_.size() > 1 ? static_cast<int>(chunk_begin_.size()) - 1 : 1; }

  void reset_forces() {
    const Index n = store_.size();
    real* force = store_.force.data();
    const real* mass = store_.mass.data();
    const real gx = params_.gravity[0], gy = params_.gravity[1], gz = params_.gravity[2];
    const int team = chunk_count();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
#endif
    for (Index i = 0; i < n; ++i) {
      force[3 * i] = mass[i] * gx;
      force[3 * i + 1] = mass[i] * gy;
      force[3 * i + 2] = mass[i] * gz;
    }
    if constexpr (integrates_rotation) store_.torque.setZero();
  }

  // Pair forces of chunk `chunk`; `force`/`torque` hold 3 reals per particle from index `base`.
  template <bool Periodic>
  Index pair_range(int chunk, real* force, real* torque, Index base) {
    const Index i0 = chunk_begin_[static_cast<std::size_t>(chunk)];
    const Index i1 = chunk_begin_[static_cast<std::size_t>(chunk + 1)];
    const Index* off = broad_phase_.offsets().data();
    const std::int32_t* nb = broad_phase_.neighbors().data();
    const real* x = store_.position.data();
    const real* v = store_.velocity.data();
    const real* w = store_.angular_velocity.data();
    const real* radius = store_.radius.data();
    const real* mass = store_.mass.data();
    const std::int32_t* material = store_.material.data();
    const Coefficients* coefficients = pair_coefficients_.data();
    const int materials = materials_.size();
    const bool single = single_material_;
    real* history_base = nullptr;
    if constexpr (has_history) history_base = pair_history_.data();
    const real dt = params_.dt;
    force -= 3 * base;  // index by particle
    if constexpr (integrates_rotation) torque -= 3 * base;
    Index contacts = 0;
    for (Index i = i0; i < i1; ++i) {
      const real xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2];
      const real ri = radius[i], mi = mass[i];
      real fi0 = 0, fi1 = 0, fi2 = 0, ti0 = 0, ti1 = 0, ti2 = 0;
      for (Index k = off[i]; k < off[i + 1]; ++k) {
        const Index j = nb[k];
        Vec3 d(x[3 * j] - xi0, x[3 * j + 1] - xi1, x[3 * j + 2] - xi2);
        if constexpr (Periodic) d = domain_.minimum_image(d);
        const real rj = radius[j];
        const real rsum = ri + rj;
        const real dist2 = d.squaredNorm();
        if (dist2 >= rsum * rsum) {
          // A contact that ended must restart from zero; most candidates were never touching,
          // so the stores are skipped when the history is already zero (docs/performance.md).
          if constexpr (has_history) clear_history_if_set(history_base + k * history_size);
          continue;
        }
        ++contacts;
        const real dist = std::sqrt(dist2);
        contact::PairGeometry g;
        g.normal = d / dist;
        g.overlap = rsum - dist;
        g.effective_radius = ri * rj / rsum;
        g.effective_mass = mi * mass[j] / (mi + mass[j]);
        g.contact_velocity = Vec3(v[3 * i] - v[3 * j], v[3 * i + 1] - v[3 * j + 1], v[3 * i + 2] - v[3 * j + 2]);
        if constexpr (integrates_rotation) {
          const Vec3 spin = ri * Vec3(w[3 * i], w[3 * i + 1], w[3 * i + 2]) + rj * Vec3(w[3 * j], w[3 * j + 1], w[3 * j + 2]);
          g.contact_velocity += spin.cross(g.normal);
        }
        real* history = nullptr;
        if constexpr (has_history) history = history_base + k * history_size;
        const Coefficients& c =
            single ? coefficients[0] : coefficients[static_cast<std::size_t>(material[i] * materials + material[j])];
        const contact::ContactForce f = model_.evaluate(g, c, history, dt);
        fi0 += f.force[0];
        fi1 += f.force[1];
        fi2 += f.force[2];
        force[3 * j] -= f.force[0];
        force[3 * j + 1] -= f.force[1];
        force[3 * j + 2] -= f.force[2];
        if constexpr (integrates_rotation) {
          const Vec3 arm_torque = g.normal.cross(f.tangential);
          ti0 += ri * arm_torque[0];
          ti1 += ri * arm_torque[1];
          ti2 += ri * arm_torque[2];
          torque[3 * j] += rj * arm_torque[0];
          torque[3 * j + 1] += rj * arm_torque[1];
          torque[3 * j + 2] += rj * arm_torque[2];
        }
      }
      force[3 * i] += fi0;
      force[3 * i + 1] += fi1;
      force[3 * i + 2] += fi2;
      if constexpr (integrates_rotation) {
        torque[3 * i] += ti0;
        torque[3 * i + 1] += ti1;
        torque[3 * i + 2] += ti2;
      }
    }
    return contacts;
  }

  template <bool Periodic>
  void pair_loop() {
    const int team = chunk_count();
    if (team == 1) {
      if (chunk_begin_.size() < 2) chunk_begin_ = {0, store_.size()};
      pair_contacts_ = pair_range<Periodic>(0, store_.force.data(), store_.torque.data(), 0);
      return;
    }
    Index contacts = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(team) reduction(+ : contacts)
#endif
    for (int t = 0; t < team; ++t) {
      if (t == 0) {
        contacts += pair_range<Periodic>(0, store_.force.data(), store_.torque.data(), 0);
      } else {
        ForceBuffer& b = buffers_[static_cast<std::size_t>(t)];
        std::fill(b.force.begin(), b.force.end(), 0.0);
        if constexpr (integrates_rotation) std::fill(b.torque.begin(), b.torque.end(), 0.0);
        contacts += pair_range<Periodic>(t, b.force.data(), b.torque.data(), b.lo);
      }
    }
    // Per particle, the buffers in chunk order: the same sums whichever thread ran what.
    const Index n = store_.size();
    real* force = store_.force.data();
    real* torque = store_.torque.data();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team)
#endif
    for (Index i = 0; i < n; ++i) {
      for (int t = 1; t < team; ++t) {
        const ForceBuffer& b = buffers_[static_cast<std::size_t>(t)];
        if (i < b.lo || i >= b.hi) continue;
        const std::size_t at = static_cast<std::size_t>(3 * (i - b.lo));
        for (int a = 0; a < 3; ++a) force[3 * i + a] += b.force[at + a];
        if constexpr (integrates_rotation)
          for (int a = 0; a < 3; ++a) torque[3 * i + a] += b.torque[at + a];
      }
    }
    pair_contacts_ = contacts;
  }

  void wall_loop() {
    const Index n = store_.size();
    const int team = chunk_count();
    Index contacts = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1) reduction(+ : contacts)
#endif
    for (Index i = 0; i < n; ++i) {
      for (Index k = wall_offsets_[i]; k < wall_offsets_[i + 1]; ++k) {
        const auto& wall = walls_[static_cast<std::size_t>(wall_index_[static_cast<std::size_t>(k)])];
        contact::PairGeometry g;
        real* history = nullptr;
        if constexpr (has_history) history = wall_history_.data() + k * history_size;
        if (!contact::wall_contact(wall, store_.position.col(i), store_.velocity.col(i),
                                   integrates_rotation ? Vec3(store_.angular_velocity.col(i)) : Vec3::Zero(),
                                   store_.radius(i), store_.mass(i), g)) {
          if constexpr (has_history) clear_history_if_set(history);
          continue;
        }
        ++contacts;
        const int m = store_.material[static_cast<std::size_t>(i)];
        const contact::ContactForce f = model_.evaluate(g, wall_coefficients_[static_cast<std::size_t>(m)], history, params_.dt);
        store_.force.col(i) += f.force;
        if constexpr (integrates_rotation) store_.torque.col(i) += store_.radius(i) * g.normal.cross(f.tangential);
      }
    }
    wall_contacts_ = contacts;
  }

  static void clear_history_if_set(real* h) {
#ifdef FLUIDBED_DEM_ALWAYS_CLEAR_HISTORY  // the unconditional stores, kept to measure the skip
    for (int c = 0; c < history_size; ++c) h[c] = 0.0;
#else
    bool set = false;
    for (int c = 0; c < history_size; ++c) set = set || h[c] != 0.0;
    if (set)
      for (int c = 0; c < history_size; ++c) h[c] = 0.0;
#endif
  }

  void compute_accelerations() {
    const Index n = store_.size();
    const int team = chunk_count();
    const real* force = store_.force.data();
    const real* torque = store_.torque.data();
    const real* inverse_mass = store_.inverse_mass.data();
    const real* inverse_inertia = store_.inverse_inertia.data();
    real* a = acceleration_.data();
    real* alpha = angular_acceleration_.data();
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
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
  std::vector<Index> wall_offsets_;
  std::vector<std::int32_t> wall_index_;
  std::vector<real> pair_history_, wall_history_;
  HistorySnapshot<(history_size > 0 ? history_size : 1)> pair_snapshot_, wall_snapshot_;
  Matrix3X acceleration_, angular_acceleration_;
  long long step_ = 0;
  Index rebuilds_ = 0;
  Index pair_contacts_ = 0, wall_contacts_ = 0;
  bool force_rebuild_ = false;
  // Chunk t > 0's pair forces and torques on particles [lo, hi), 3 reals each.
  struct ForceBuffer {
    Index lo = 0, hi = 0;
    std::vector<real> force, torque;
  };
  int threads_ = 1;
  std::vector<Index> chunk_begin_;
  std::vector<ForceBuffer> buffers_;
  bool initial_forces_done_ = false;
};

}  // namespace fluidbed::scene
