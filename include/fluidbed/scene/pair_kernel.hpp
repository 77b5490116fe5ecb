// The pair-force kernel of scene::DemEngine: for the particles [i0, i1) of a half candidate list
// (CSR, search/half_pair_list.hpp) it tests each candidate for contact, evaluates the contact
// law (ContactModel::evaluate_lane: e.g. Hertz + Tsuji damping + Mindlin–Tsuji friction, SPEC
// §5; its equations, citations, units and signs are in contact/*.hpp) and adds equal and
// opposite forces (force on i = -F_n n + F_t, with n from i to j) and the torques R n x F_t to
// 3-real-per-particle arrays. Two kernels, the same sums in the same order (PairKernel):
//   single_pass: contact by contact over the candidates;
//   blocked:     blocks of whole particles in three passes (docs/performance.md):
//     A. every candidate: separation, contact test and a branch-free append to the block's
//        contact list; the per-candidate `touching` flag says whether the history may be
//        non-zero, so a contact that ended is zeroed without reading its history;
//     (between A and B the lines of the block's contacts are prefetched, and during A those of
//     the particle `lead` rows ahead, which the rows reach as candidates later)
//     B. every contact of the block: its inputs copied into the block in contact order
//        (stage_block, scalar loads), then the contact law on those arrays, which GCC
//        vectorises (contiguous loads, selects) when sqrt need not set errno;
//     C. forces and torques added in the candidate order of the single pass.
// Tangential history: history_size values of type HistoryReal (real or float) per candidate k,
// zero when the contact starts; the law runs in real on a copy, stored back rounded.
// Tested in tests/unit/scene/dem_pair_kernel_test.cpp (both kernels against each other and
// against a brute-force sum) and through every DEM test of tests/physics/.
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/core/vector_options.hpp>
#include <fluidbed/search/domain.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

// The per-contact body of the pair kernel must be inlined into its loop to be vectorised.
#if defined(__GNUC__) || defined(__clang__)
#define FLUIDBED_DEM_INLINE_LAMBDA __attribute__((always_inline))
#else
#define FLUIDBED_DEM_INLINE_LAMBDA
#endif
// Before pass B the kernel requests the lines passes B and C will gather or write (v, w,
// history, force, torque of the block's contacts): pass B's gathers are the first touch of
// those lines in a step and stalled on the misses (docs/performance.md).
#if defined(__GNUC__) || defined(__clang__)
#define FLUIDBED_DEM_PREFETCH(address, for_write) __builtin_prefetch((address), (for_write), 3)
#else
#define FLUIDBED_DEM_PREFETCH(address, for_write) ((void)0)
#endif

namespace fluidbed::scene {

// The pair-force kernel of DemEngine (docs/performance.md). Both give the same sums in the same
// order; they differ only in speed (and by FMA round-off where the blocked one is vectorised).
//   single_pass: one loop over the candidates, contact by contact;
//   blocked:     contact test, then the contact law vectorised across contacts, then the sums;
//                it vectorises only where sqrt need not set errno (-fno-math-errno);
//   automatic:   blocked when compiled with -fno-math-errno (__NO_MATH_ERRNO__), else single_pass.
enum class PairKernel { automatic, single_pass, blocked };

// What the kernel reads and writes, as raw arrays of the particle store (3 reals per particle
// for vectors, particle i at 3 i) and of the candidate list.
template <class ContactModel, class HistoryReal = real>
struct PairForceInputs {
  const Index* offsets = nullptr;            // CSR offsets of the half list (n + 1)
  const std::int32_t* neighbors = nullptr;   // candidate partners j
  const real* position = nullptr;            // [m]
  const real* velocity = nullptr;            // [m s^-1]
  const real* angular_velocity = nullptr;    // [rad s^-1]
  const real* radius = nullptr;              // [m]
  const real* mass = nullptr;                // [kg]
  const std::int32_t* material = nullptr;    // material index per particle
  const typename ContactModel::Coefficients* coefficients = nullptr;  // materials x materials
  int materials = 1;
  bool single_material = true;               // coefficients[0] for every pair
  HistoryReal* history = nullptr;            // history_size values per candidate (null: none)
  std::uint8_t* touching = nullptr;          // per candidate (blocked kernel with history)
  real dt = 0.0;                             // time step [s]
  Index lead = 0;                            // rows ahead whose particle lines are requested (0: none)
  Index prefetch_end = 0;                    // the prefetch requests particles below this
  const search::Domain* domain = nullptr;    // minimum image on periodic axes
  const ContactModel* model = nullptr;
};

template <class ContactModel, class HistoryReal = real>
class PairForceKernel {
 public:
  using Coefficients = typename ContactModel::Coefficients;
  using Inputs = PairForceInputs<ContactModel, HistoryReal>;
  static constexpr int history_size = ContactModel::history_size;
  static constexpr bool has_history = history_size > 0;
  static constexpr bool integrates_rotation = ContactModel::needs_rotation;

  // One chunk's contact list for a block of particles, structure of arrays: the pair (i, j),
  // its candidate index k, the separation x_j - x_i and its square (pass A), and the force on
  // i and n x F_t (pass B). Entries past the contacts are scratch. About 50 kB per thread
  // at the default capacity (most of it touched only for the contacts), reused.
  struct Block {
    static constexpr std::size_t default_capacity = 256;
    std::vector<std::int32_t> i, j, k;
    std::vector<real> dx, dy, dz, dist2, fx, fy, fz, tx, ty, tz;
    // Staged per contact before pass B (stage_block), so that pass B reads every input in
    // order and gathers nothing: R_i + R_j, R_i R_j, m_i + m_j, m_i m_j, v_i - v_j,
    // R_i w_i + R_j w_j and the history as real (pass B's result, stored back by pass C).
    std::vector<real> rsum, rprod, msum, mprod, vx, vy, vz, sx, sy, sz, hx, hy, hz;
    std::size_t capacity() const { return i.size(); }
    void reserve(std::size_t count) {
      if (count <= capacity()) return;
      for (auto* a : {&i, &j, &k}) a->resize(count);
      for (auto* a : {&dx, &dy, &dz, &dist2, &fx, &fy, &fz, &rsum, &rprod, &msum, &mprod, &vx, &vy, &vz}) a->resize(count);
      if constexpr (integrates_rotation)
        for (auto* a : {&tx, &ty, &tz, &sx, &sy, &sz}) a->resize(count);
      if constexpr (has_history)
        for (auto* a : {&hx, &hy, &hz}) a->resize(count);
    }
  };


  // Pair forces of the particles [i0, i1); `force`/`torque` hold 3 reals per particle from
  // index `base` (a thread's window). Returns the number of contacts. Passes A-C above.
  template <bool Periodic>
  static Index blocked(const Inputs& in, Index i0, Index i1, Block& block, real* force_out, real* torque_out, Index base) {
    return blocked<Periodic>(in, i0, i1, block, force_out, torque_out, base, [](Index, Index, real*, real*) {});
  }
  // The same, calling after_block(first, last, force, torque) after each block of particles
  // [first, last) with their lines still in cache (force/torque indexed by particle), e.g. for
  // their wall contacts (DemEngine).
  template <bool Periodic, class AfterBlock>
  static Index blocked(const Inputs& in, Index i0, Index i1, Block& block, real* force_out, real* torque_out, Index base,
                       AfterBlock&& after_block) {
    // Raw pointers in locals, the written ones __restrict: the byte stores to `touching` could
    // otherwise alias anything, and every bound and pointer would be reloaded per candidate.
    const Index* __restrict off = in.offsets;
    const std::int32_t* __restrict nb = in.neighbors;
    const real* __restrict x = in.position;
    const real* __restrict radius = in.radius;
    const real* __restrict v = in.velocity;
    const real* __restrict w = in.angular_velocity;
    std::uint8_t* __restrict touching = nullptr;
    HistoryReal* __restrict history = nullptr;
    if constexpr (has_history) {
      touching = in.touching;
      history = in.history;
    }
    real* __restrict force = force_out - 3 * base;  // index by particle
    real* __restrict torque = integrates_rotation ? torque_out - 3 * base : torque_out;
    const search::Domain& domain = *in.domain;
    const Index lead = in.lead, prefetch_last = in.prefetch_end - 1;
    Index contacts = 0;
    Index i = i0;
    while (i < i1) {
      // Pass A: whole particles until the block is full.
      const Index first = i;
      const Index k_first = off[first];
      if (static_cast<std::size_t>(off[first + 1] - k_first) > block.capacity())
        block.reserve(static_cast<std::size_t>(off[first + 1] - k_first));
      std::int32_t* __restrict bi = block.i.data();
      std::int32_t* __restrict bj = block.j.data();
      std::int32_t* __restrict bk = block.k.data();
      real* __restrict bdx = block.dx.data();
      real* __restrict bdy = block.dy.data();
      real* __restrict bdz = block.dz.data();
      real* __restrict bd2 = block.dist2.data();
      const Index k_limit = k_first + static_cast<Index>(block.capacity());
      std::size_t n = 0;
      for (; i < i1; ++i) {
        const Index k_begin = off[i], k_end = off[i + 1];
        if (k_end > k_limit) break;
        const real xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2];
        const real ri = radius[i];
        FLUIDBED_DEM_PREFETCH(v + 3 * i, 0);
        if constexpr (integrates_rotation) FLUIDBED_DEM_PREFETCH(w + 3 * i, 0);
        if (lead > 0 && prefetch_last >= 0) {
          // The lines of the particle `lead` rows ahead, first touched as a candidate j near
          // the list's reach (DemEngine::Params::prefetch_ahead).
          const Index ahead = i + lead < prefetch_last ? i + lead : prefetch_last;
          FLUIDBED_DEM_PREFETCH(x + 3 * ahead, 0);
          FLUIDBED_DEM_PREFETCH(v + 3 * ahead, 0);
          FLUIDBED_DEM_PREFETCH(force + 3 * ahead, 1);
          FLUIDBED_DEM_PREFETCH(radius + ahead, 0);
          FLUIDBED_DEM_PREFETCH(in.mass + ahead, 0);
          if constexpr (integrates_rotation) {
            FLUIDBED_DEM_PREFETCH(w + 3 * ahead, 0);
            FLUIDBED_DEM_PREFETCH(torque + 3 * ahead, 1);
          }
        }
        for (Index k = k_begin; k < k_end; ++k) {
          const std::int32_t j = nb[k];
          Vec3 d(x[3 * j] - xi0, x[3 * j + 1] - xi1, x[3 * j + 2] - xi2);
          if constexpr (Periodic) d = domain.minimum_image(d);
          const real rsum = ri + radius[j];
          const real dist2 = d.squaredNorm();
          // 1 when touching (NaN too: evaluated, and caught by the checks). Integer arithmetic
          // only, so that no branch depends on it (half of the candidates touch).
          const unsigned in_contact = static_cast<unsigned>(!(dist2 >= rsum * rsum));
          bi[n] = static_cast<std::int32_t>(i);
          bj[n] = j;
          bk[n] = static_cast<std::int32_t>(k);
          bdx[n] = d[0];
          bdy[n] = d[1];
          bdz[n] = d[2];
          bd2[n] = dist2;
          n += in_contact;
          if constexpr (has_history) {
            // A contact that ended must restart from zero (rare: a predictable branch).
            const unsigned was = touching[k];
            touching[k] = static_cast<std::uint8_t>(in_contact);
            if (was > in_contact)
              for (int c = 0; c < history_size; ++c) history[k * history_size + c] = HistoryReal(0);
          }
        }
      }
      contacts += static_cast<Index>(n);
      for (std::size_t c = 0; c < n; ++c) {
        FLUIDBED_DEM_PREFETCH(v + 3 * bj[c], 0);
        if constexpr (integrates_rotation) FLUIDBED_DEM_PREFETCH(w + 3 * bj[c], 0);
        if constexpr (has_history) FLUIDBED_DEM_PREFETCH(history + history_size * bk[c], 1);
        FLUIDBED_DEM_PREFETCH(force + 3 * bj[c], 1);
        if constexpr (integrates_rotation) FLUIDBED_DEM_PREFETCH(torque + 3 * bj[c], 1);
      }
      stage_block(in, block, n);
      evaluate_block(in, block, n);  // pass B
      // Pass C, contact by contact; a particle's contacts are consecutive.
      const real* __restrict fx = block.fx.data();
      const real* __restrict fy = block.fy.data();
      const real* __restrict fz = block.fz.data();
      const real* __restrict tx = block.tx.data();
      const real* __restrict ty = block.ty.data();
      const real* __restrict tz = block.tz.data();
      std::size_t c = 0;
      while (c < n) {
        const std::int32_t p = bi[c];
        const real rp = radius[p];
        real fi0 = 0, fi1 = 0, fi2 = 0, ti0 = 0, ti1 = 0, ti2 = 0;
        for (; c < n && bi[c] == p; ++c) {
          const std::int32_t j = bj[c];
          if constexpr (has_history) {
            HistoryReal* __restrict h = history + history_size * bk[c];
            h[0] = static_cast<HistoryReal>(block.hx[c]);
            h[1] = static_cast<HistoryReal>(block.hy[c]);
            h[2] = static_cast<HistoryReal>(block.hz[c]);
          }
          fi0 += fx[c];
          fi1 += fy[c];
          fi2 += fz[c];
          force[3 * j] -= fx[c];
          force[3 * j + 1] -= fy[c];
          force[3 * j + 2] -= fz[c];
          if constexpr (integrates_rotation) {
            const real rj = radius[j];
            ti0 += rp * tx[c];
            ti1 += rp * ty[c];
            ti2 += rp * tz[c];
            torque[3 * j] += rj * tx[c];
            torque[3 * j + 1] += rj * ty[c];
            torque[3 * j + 2] += rj * tz[c];
          }
        }
        force[3 * p] += fi0;
        force[3 * p + 1] += fi1;
        force[3 * p + 2] += fi2;
        if constexpr (integrates_rotation) {
          torque[3 * p] += ti0;
          torque[3 * p + 1] += ti1;
          torque[3 * p + 2] += ti2;
        }
      }
      after_block(first, i, force, torque);
      (void)tx;
      (void)ty;
      (void)tz;
    }
    return contacts;
  }

  // The same in one pass over the candidates, contact by contact (the kernel used when the
  // blocked one cannot be vectorised; the same sums in the same order).
  template <bool Periodic>
  static Index direct(const Inputs& in, Index i0, Index i1, real* force, real* torque, Index base) {
    const Index* off = in.offsets;
    const std::int32_t* nb = in.neighbors;
    const real* x = in.position;
    const real* v = in.velocity;
    const real* w = in.angular_velocity;
    const real* radius = in.radius;
    const real* mass = in.mass;
    const std::int32_t* material = in.material;
    const Coefficients* coefficients = in.coefficients;
    const int materials = in.materials;
    const bool single = in.single_material;
    HistoryReal* history_base = nullptr;
    if constexpr (has_history) history_base = in.history;
    const real dt = in.dt;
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
        if constexpr (Periodic) d = in.domain->minimum_image(d);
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
        g.normal = d * (1.0 / dist);  // as the blocked kernel
        g.overlap = rsum - dist;
        g.effective_radius = ri * rj / rsum;
        g.effective_mass = mi * mass[j] / (mi + mass[j]);
        g.contact_velocity = Vec3(v[3 * i] - v[3 * j], v[3 * i + 1] - v[3 * j + 1], v[3 * i + 2] - v[3 * j + 2]);
        if constexpr (integrates_rotation) {
          const Vec3 spin = ri * Vec3(w[3 * i], w[3 * i + 1], w[3 * i + 2]) + rj * Vec3(w[3 * j], w[3 * j + 1], w[3 * j + 2]);
          g.contact_velocity += spin.cross(g.normal);
        }
        HistoryReal* history = nullptr;
        if constexpr (has_history) history = history_base + k * history_size;
        const Coefficients& c =
            single ? coefficients[0] : coefficients[static_cast<std::size_t>(material[i] * materials + material[j])];
        const contact::ContactForce f = evaluate_stored(*in.model, g, c, history, dt);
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

  // Before pass B: the inputs of each block contact copied into the block in contact order,
  // with scalar loads, so that pass B vectorises on contiguous loads alone. With gathers GCC 12
  // kept pass B scalar under -march=znver3 with AVX2 (docs/performance.md, "Session 10"). The
  // sums and products are the direct kernel's (bits equal up to FMA contraction).
#if defined(__GNUC__) && !defined(__clang__)
  __attribute__((noinline, optimize("no-tree-vectorize")))
#endif
  static void stage_block(const Inputs& in, Block& block, std::size_t n) {
    const real* __restrict v = in.velocity;
    const real* __restrict w = in.angular_velocity;
    const real* __restrict radius = in.radius;
    const real* __restrict mass = in.mass;
    const std::int32_t* __restrict bi = block.i.data();
    const std::int32_t* __restrict bj = block.j.data();
    const std::int32_t* __restrict bk = block.k.data();
    real* __restrict rsum = block.rsum.data();
    real* __restrict rprod = block.rprod.data();
    real* __restrict msum = block.msum.data();
    real* __restrict mprod = block.mprod.data();
    real* __restrict vx = block.vx.data();
    real* __restrict vy = block.vy.data();
    real* __restrict vz = block.vz.data();
    real* __restrict sx = block.sx.data();
    real* __restrict sy = block.sy.data();
    real* __restrict sz = block.sz.data();
    real* __restrict hx = block.hx.data();
    real* __restrict hy = block.hy.data();
    real* __restrict hz = block.hz.data();
#if defined(__clang__)
#pragma clang loop vectorize(disable)
#endif
    for (std::size_t c = 0; c < n; ++c) {
      const std::int32_t i = bi[c], j = bj[c];
      const real ri = radius[i], rj = radius[j], mi = mass[i], mj = mass[j];
      rsum[c] = ri + rj;
      rprod[c] = ri * rj;
      msum[c] = mi + mj;
      mprod[c] = mi * mj;
      vx[c] = v[3 * i] - v[3 * j];
      vy[c] = v[3 * i + 1] - v[3 * j + 1];
      vz[c] = v[3 * i + 2] - v[3 * j + 2];
      if constexpr (integrates_rotation) {
        sx[c] = ri * w[3 * i] + rj * w[3 * j];
        sy[c] = ri * w[3 * i + 1] + rj * w[3 * j + 1];
        sz[c] = ri * w[3 * i + 2] + rj * w[3 * j + 2];
      }
      if constexpr (has_history) {
        const HistoryReal* h = in.history + history_size * bk[c];
        hx[c] = static_cast<real>(h[0]);
        hy[c] = static_cast<real>(h[1]);
        hz[c] = static_cast<real>(h[2]);
      }
    }
    (void)w;
    (void)bk;
    (void)sx;
    (void)sy;
    (void)sz;
    (void)hx;
    (void)hy;
    (void)hz;
  }

  // Pass B: the contact law for block contacts [0, n). Outputs the force on i (fx, fy, fz)
  // and n x F_t (tx, ty, tz; torque on i is R_i n x F_t, on j R_j n x F_t).
  FLUIDBED_VECTOR_OPTIONS static void evaluate_block(const Inputs& in, Block& block, std::size_t n) {
    const ContactModel model = *in.model;
    const std::int32_t* material = in.material;
    const Coefficients* coefficients = in.coefficients;
    const int materials = in.materials;
    const bool single = in.single_material;
    const real dt = in.dt;
    const std::int32_t* bi = block.i.data();
    const std::int32_t* bj = block.j.data();
    const real* dx = block.dx.data();
    const real* dy = block.dy.data();
    const real* dz = block.dz.data();
    const real* dist2 = block.dist2.data();
    real* fx = block.fx.data();
    real* fy = block.fy.data();
    real* fz = block.fz.data();
    real* tx = block.tx.data();
    real* ty = block.ty.data();
    real* tz = block.tz.data();
    const real* srsum = block.rsum.data();
    const real* srprod = block.rprod.data();
    const real* smsum = block.msum.data();
    const real* smprod = block.mprod.data();
    const real* svx = block.vx.data();
    const real* svy = block.vy.data();
    const real* svz = block.vz.data();
    const real* ssx = block.sx.data();
    const real* ssy = block.sy.data();
    const real* ssz = block.sz.data();
    real* shx = block.hx.data();
    real* shy = block.hy.data();
    real* shz = block.hz.data();
    // Plain reals on the staged arrays only: GCC 12 vectorises this body (contiguous loads and
    // stores, masked selects) but not one built from Eigen objects. By-value captures: a
    // by-reference capture makes every pointer a memory load the stores might alias.
    auto body = [=](std::size_t c, const Coefficients& coefficient) FLUIDBED_DEM_INLINE_LAMBDA {
      const real rsum = srsum[c];
      const real dist = std::sqrt(dist2[c]);
      // One division, not three: 2.3 % of the step on the settled bed (docs/performance.md,
      // "Session 7"); every kernel and contact::pair_contact form the normal this way.
      const real inverse_dist = 1.0 / dist;
      contact::PairLane g;
      g.normal[0] = dx[c] * inverse_dist;
      g.normal[1] = dy[c] * inverse_dist;
      g.normal[2] = dz[c] * inverse_dist;
      g.overlap = rsum - dist;
      g.effective_radius = srprod[c] / rsum;
      g.effective_mass = smprod[c] / smsum[c];
      g.contact_velocity[0] = svx[c];
      g.contact_velocity[1] = svy[c];
      g.contact_velocity[2] = svz[c];
      if constexpr (integrates_rotation) {
        const real spin[3] = {ssx[c], ssy[c], ssz[c]};
        g.contact_velocity[0] += spin[1] * g.normal[2] - spin[2] * g.normal[1];
        g.contact_velocity[1] += spin[2] * g.normal[0] - spin[0] * g.normal[2];
        g.contact_velocity[2] += spin[0] * g.normal[1] - spin[1] * g.normal[0];
      }
      contact::Real3 xi{{0.0, 0.0, 0.0}};
      if constexpr (has_history) {
        xi[0] = shx[c];
        xi[1] = shy[c];
        xi[2] = shz[c];
      }
      const contact::LaneForce f = model.evaluate_lane(g, coefficient, xi, dt);
      if constexpr (has_history) {
        shx[c] = xi[0];
        shy[c] = xi[1];
        shz[c] = xi[2];
      }
      fx[c] = f.force[0];
      fy[c] = f.force[1];
      fz[c] = f.force[2];
      if constexpr (integrates_rotation) {
        const contact::Real3& t = f.tangential;
        tx[c] = g.normal[1] * t[2] - g.normal[2] * t[1];
        ty[c] = g.normal[2] * t[0] - g.normal[0] * t[2];
        tz[c] = g.normal[0] * t[1] - g.normal[1] * t[0];
      }
    };
    if (single) {
      const Coefficients coefficient = coefficients[0];
#if defined(_OPENMP) && defined(__NO_MATH_ERRNO__)  // else sqrt blocks it (clang: -Wpass-failed)
#pragma omp simd
#endif
      for (std::size_t c = 0; c < n; ++c) body(c, coefficient);
    } else {
      for (std::size_t c = 0; c < n; ++c)
        body(c, coefficients[static_cast<std::size_t>(material[bi[c]] * materials + material[bj[c]])]);
    }
    (void)tx;
    (void)ty;
    (void)tz;
  }


  // Zeroes a history that is not already zero (most non-touching candidates never touched).
  static void clear_history_if_set(HistoryReal* h) {
#ifdef FLUIDBED_DEM_ALWAYS_CLEAR_HISTORY  // the unconditional stores, kept to measure the skip
    for (int c = 0; c < history_size; ++c) h[c] = HistoryReal(0);
#else
    bool set = false;
    for (int c = 0; c < history_size; ++c) set = set || h[c] != HistoryReal(0);
    if (set)
      for (int c = 0; c < history_size; ++c) h[c] = HistoryReal(0);
#endif
  }

  // ContactModel::evaluate on a stored history: in place when it is stored as real, else on a
  // real copy stored back rounded (the same law; only the stored elongation is rounded).
  template <class Geometry>
  FLUIDBED_ALWAYS_INLINE static contact::ContactForce evaluate_stored(const ContactModel& model, const Geometry& g, const Coefficients& c,
                                               HistoryReal* stored, real dt) {
    if constexpr (!has_history) {
      (void)stored;
      return model.evaluate(g, c, nullptr, dt);
    } else if constexpr (std::is_same_v<HistoryReal, real>) {
      return model.evaluate(g, c, stored, dt);
    } else {
      real xi[history_size];
      for (int a = 0; a < history_size; ++a) xi[a] = static_cast<real>(stored[a]);
      const contact::ContactForce f = model.evaluate(g, c, xi, dt);
      for (int a = 0; a < history_size; ++a) stored[a] = static_cast<HistoryReal>(xi[a]);
      return f;
    }
  }

};

}  // namespace fluidbed::scene
