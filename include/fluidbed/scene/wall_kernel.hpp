// The particle–wall force kernels of scene::DemEngine over a range of wall candidates (particle
// i, plane wall w; contact/wall.hpp: n = -n_wall, delta = R - (x - p) . n_wall, R* = R, m* = m,
// v_ij = v + R w x n), as the pair kernels (scene/pair_kernel.hpp):
//   direct:  contact by contact (the single-pass build's wall loop);
//   blocked: called by the blocked pair kernel after each block of particles, for their wall
//            candidates while their lines are still in cache, in blocks of three passes:
//   A. every candidate: the overlap, and a branch-free append of the touching ones; a contact
//      that ended has its history zeroed;
//   B. every touching candidate of the block: the contact law on plain reals
//      (ContactModel::evaluate_lane), which GCC vectorises when sqrt need not set errno;
//   C. forces and torques (R n x F_t) added in candidate order, as the contact-by-contact loop
//      of DemEngine::wall_loop adds them.
// Both add each particle's wall forces in candidate order; only multiply-add contraction in the
// vectorised law differs (tests/unit/scene/dem_pair_kernel_test.cpp compares the two builds).
// Inside the blocked pair loop a particle's wall forces come before the pair forces of later
// blocks, not after all pair forces: a different order of the sums, round-off level.
#pragma once

#include <fluidbed/contact/wall.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/core/vector_options.hpp>
#include <fluidbed/scene/pair_kernel.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fluidbed::scene {

template <class ContactModel, class HistoryReal = real>
class WallForceKernel {
 public:
  using Coefficients = typename ContactModel::Coefficients;
  static constexpr int history_size = ContactModel::history_size;
  static constexpr bool has_history = history_size > 0;
  static constexpr bool integrates_rotation = ContactModel::needs_rotation;

  static constexpr std::size_t prefetch_ahead = 8;  // wall candidates

  struct Inputs {
    const std::int32_t* owner = nullptr;   // particle of each wall candidate (ascending)
    const std::int32_t* wall = nullptr;    // wall index of each candidate
    const real* wall_point = nullptr;      // 3 reals per wall [m]
    const real* wall_normal = nullptr;     // 3 reals per wall, unit, into the domain
    const contact::PlaneWall* walls = nullptr;  // the same walls (direct)
    const real* position = nullptr;        // 3 reals per particle [m]
    const real* velocity = nullptr;        // [m s^-1]
    const real* angular_velocity = nullptr;  // [rad s^-1]
    const real* radius = nullptr;          // [m]
    const real* mass = nullptr;            // [kg]
    const std::int32_t* material = nullptr;
    const Coefficients* coefficients = nullptr;  // per particle material (wall pairs)
    bool single_material = true;           // coefficients[0] for every candidate
    HistoryReal* history = nullptr;        // history_size values per candidate
    real dt = 0.0;                         // [s]
    const ContactModel* model = nullptr;
  };

  // The block's touching candidates (structure of arrays), reused; entries past the contacts
  // are scratch.
  struct Block {
    static constexpr std::size_t capacity = 256;
    std::vector<std::int32_t> k;
    std::vector<real> overlap, fx, fy, fz, tx, ty, tz;
    Block() {
      k.resize(capacity);
      for (auto* a : {&overlap, &fx, &fy, &fz}) a->resize(capacity);
      if constexpr (integrates_rotation)
        for (auto* a : {&tx, &ty, &tz}) a->resize(capacity);
    }
  };

  // Wall forces of the candidates [k0, k1) added to `force` / `torque` (3 reals per particle,
  // indexed by particle). Returns the number of touching candidates.
  static Index blocked(const Inputs& in, std::size_t k0, std::size_t k1, Block& block, real* force, real* torque) {
    const std::int32_t* __restrict owner = in.owner;
    const std::int32_t* __restrict which = in.wall;
    const real* __restrict point = in.wall_point;
    const real* __restrict normal = in.wall_normal;
    const real* __restrict x = in.position;
    const real* __restrict radius = in.radius;
    HistoryReal* __restrict history = has_history ? in.history : nullptr;
    Index contacts = 0;
    for (std::size_t first = k0; first < k1; first += Block::capacity) {
      const std::size_t last = first + Block::capacity < k1 ? first + Block::capacity : k1;
      std::int32_t* __restrict bk = block.k.data();
      real* __restrict bo = block.overlap.data();
      std::size_t n = 0;
      // Pass A.
      for (std::size_t k = first; k < last; ++k) {
        const std::int32_t i = owner[k], w = which[k];
        prefetch_ahead_of(in, k, k1, force, torque);  // for this pass and the next two
        const real distance = (x[3 * i] - point[3 * w]) * normal[3 * w] + (x[3 * i + 1] - point[3 * w + 1]) * normal[3 * w + 1] +
                              (x[3 * i + 2] - point[3 * w + 2]) * normal[3 * w + 2];
        const real overlap = radius[i] - distance;
        const bool touching = overlap > 0.0;  // NaN: not touching, as the scalar loop
        bk[n] = static_cast<std::int32_t>(k);
        bo[n] = overlap;
        n += touching;
        if constexpr (has_history)
          if (!touching) PairKernel::clear_history_if_set(history + history_size * k);
      }
      contacts += static_cast<Index>(n);
      evaluate_block(in, block, n);  // pass B
      // Pass C.
      const real* __restrict fx = block.fx.data();
      const real* __restrict fy = block.fy.data();
      const real* __restrict fz = block.fz.data();
      for (std::size_t c = 0; c < n; ++c) {
        const std::int32_t i = owner[bk[c]];
        force[3 * i] += fx[c];
        force[3 * i + 1] += fy[c];
        force[3 * i + 2] += fz[c];
        if constexpr (integrates_rotation) {
          torque[3 * i] += block.tx[c];
          torque[3 * i + 1] += block.ty[c];
          torque[3 * i + 2] += block.tz[c];
        }
      }
    }
    (void)torque;
    return contacts;
  }

  // Contact by contact over the candidates [k0, k1), with Eigen geometry and
  // ContactModel::evaluate (force/torque indexed by particle).
  static Index direct(const Inputs& in, std::size_t k0, std::size_t k1, real* force, real* torque) {
    const std::int32_t* owner = in.owner;
    const real* x = in.position;
    const real* v = in.velocity;
    const real* w = in.angular_velocity;
    const real* radius = in.radius;
    Index contacts = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      const std::int32_t i = owner[k];
      prefetch_ahead_of(in, k, k1, force, torque);
      const contact::PlaneWall& wall = in.walls[in.wall[k]];
      const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
      HistoryReal* history = nullptr;
      if constexpr (has_history) history = in.history + k * history_size;
      const real overlap = radius[i] - contact::wall_distance(wall, xi);
      if (!(overlap > 0.0)) {
        if constexpr (has_history) PairKernel::clear_history_if_set(history);
        continue;
      }
      contact::PairGeometry g;
      g.normal = -wall.normal;
      g.overlap = overlap;
      g.effective_radius = radius[i];
      g.effective_mass = in.mass[i];
      g.contact_velocity = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
      if constexpr (integrates_rotation)
        g.contact_velocity += radius[i] * Vec3(w[3 * i], w[3 * i + 1], w[3 * i + 2]).cross(g.normal);
      ++contacts;
      const Coefficients& c = in.single_material ? in.coefficients[0] : in.coefficients[in.material[i]];
      const contact::ContactForce f = PairKernel::evaluate_stored(*in.model, g, c, history, in.dt);
      for (int a = 0; a < 3; ++a) force[3 * i + a] += f.force[a];
      if constexpr (integrates_rotation) {
        const Vec3 arm = radius[i] * g.normal.cross(f.tangential);
        for (int a = 0; a < 3; ++a) torque[3 * i + a] += arm[a];
      }
    }
    (void)w;
    (void)torque;
    return contacts;
  }

 private:
  using PairKernel = PairForceKernel<ContactModel, HistoryReal>;

  // Particles near a wall are spread over the whole store: request the lines of the candidate
  // prefetch_ahead after k (docs/performance.md).
  static void prefetch_ahead_of(const Inputs& in, std::size_t k, std::size_t k1, real* force, real* torque) {
    const std::int32_t later = in.owner[k + prefetch_ahead < k1 ? k + prefetch_ahead : k];
    FLUIDBED_DEM_PREFETCH(in.position + 3 * later, 0);
    FLUIDBED_DEM_PREFETCH(in.velocity + 3 * later, 0);
    FLUIDBED_DEM_PREFETCH(force + 3 * later, 1);
    if constexpr (integrates_rotation) {
      FLUIDBED_DEM_PREFETCH(in.angular_velocity + 3 * later, 0);
      FLUIDBED_DEM_PREFETCH(torque + 3 * later, 1);
    }
    (void)torque;
  }

  // Pass B: the law for the block's contacts [0, n); force on the particle and its torque.
  FLUIDBED_VECTOR_OPTIONS static void evaluate_block(const Inputs& in, Block& block, std::size_t n) {
    const ContactModel model = *in.model;
    const std::int32_t* owner = in.owner;
    const std::int32_t* which = in.wall;
    const real* normal = in.wall_normal;
    const real* v = in.velocity;
    const real* w = in.angular_velocity;
    const real* radius = in.radius;
    const real* mass = in.mass;
    HistoryReal* history = nullptr;
    if constexpr (has_history) history = in.history;
    const real dt = in.dt;
    const std::int32_t* bk = block.k.data();
    const real* bo = block.overlap.data();
    real* fx = block.fx.data();
    real* fy = block.fy.data();
    real* fz = block.fz.data();
    real* tx = block.tx.data();
    real* ty = block.ty.data();
    real* tz = block.tz.data();
    // Plain reals and 32-bit indices, by-value captures: what lets GCC vectorise the body
    // (as PairForceKernel::evaluate_block).
    auto body = [=](std::size_t c, const Coefficients& coefficient) FLUIDBED_DEM_INLINE_LAMBDA {
      const int k = bk[c];
      const int i = owner[k], wall = which[k];
      const real ri = radius[i];
      contact::PairLane g;
      for (int a = 0; a < 3; ++a) g.normal[a] = -normal[3 * wall + a];
      g.overlap = bo[c];
      g.effective_radius = ri;
      g.effective_mass = mass[i];
      for (int a = 0; a < 3; ++a) g.contact_velocity[a] = v[3 * i + a];
      if constexpr (integrates_rotation) {
        const real w0 = w[3 * i], w1 = w[3 * i + 1], w2 = w[3 * i + 2];
        g.contact_velocity[0] += ri * (w1 * g.normal[2] - w2 * g.normal[1]);
        g.contact_velocity[1] += ri * (w2 * g.normal[0] - w0 * g.normal[2]);
        g.contact_velocity[2] += ri * (w0 * g.normal[1] - w1 * g.normal[0]);
      }
      contact::Real3 xi{{0.0, 0.0, 0.0}};
      const int h = history_size * k;
      if constexpr (has_history)
        for (int a = 0; a < 3; ++a) xi[a] = static_cast<real>(history[h + a]);
      const contact::LaneForce f = model.evaluate_lane(g, coefficient, xi, dt);
      if constexpr (has_history)
        for (int a = 0; a < 3; ++a) history[h + a] = static_cast<HistoryReal>(xi[a]);
      fx[c] = f.force[0];
      fy[c] = f.force[1];
      fz[c] = f.force[2];
      if constexpr (integrates_rotation) {
        const contact::Real3& t = f.tangential;
        tx[c] = ri * (g.normal[1] * t[2] - g.normal[2] * t[1]);
        ty[c] = ri * (g.normal[2] * t[0] - g.normal[0] * t[2]);
        tz[c] = ri * (g.normal[0] * t[1] - g.normal[1] * t[0]);
      }
    };
    if (in.single_material) {
      const Coefficients coefficient = in.coefficients[0];
#if defined(_OPENMP) && defined(__NO_MATH_ERRNO__)  // else sqrt blocks it (clang: -Wpass-failed)
#pragma omp simd
#endif
      for (std::size_t c = 0; c < n; ++c) body(c, coefficient);
    } else {
      for (std::size_t c = 0; c < n; ++c) body(c, in.coefficients[static_cast<std::size_t>(in.material[owner[bk[c]]])]);
    }
    (void)w;
    (void)tx;
    (void)ty;
    (void)tz;
  }
};

}  // namespace fluidbed::scene
