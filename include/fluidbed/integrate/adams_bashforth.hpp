// Adams–Bashforth multistep integrator of order 1–4 for any contiguous block of state
// (SPEC §6; the paper's eq. 13 is mis-indexed, the form here is the standard one):
//   y_{n+1} = y_n + dt * sum_k b_k f_{n-k},   AB3: b = (23, -16, 5)/12,  f = dy/dt.
// It knows nothing of particles or gas: positions, velocities and the gas's conserved
// variables are all just blocks. Past rates live in a ring buffer rotated by index; the
// current rate f_n is the caller's, so the ring holds Order - 1 rates.
// Stored: the type the ring keeps the past rates in (`real`, or float to halve the ring's memory
// and traffic; the sum is still formed in `real`, so only each past rate is rounded, once).
// Tested in tests/unit/integrate/adams_bashforth_test.cpp (order 3 with an exact start,
// order 2 with the AB1->AB2 ramp, SPEC §6.2; the float ring's error bound).
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <algorithm>
#include <array>
#include <string>
#include <type_traits>
#include <vector>

namespace fluidbed::integrate {

// Coefficients b_k (k = 0 is the newest rate) of the order-p method.
template <int Order>
struct AdamsBashforthCoefficients;
template <>
struct AdamsBashforthCoefficients<1> {
  static constexpr std::array<real, 1> b{1.0};
};
template <>
struct AdamsBashforthCoefficients<2> {
  static constexpr std::array<real, 2> b{1.5, -0.5};
};
template <>
struct AdamsBashforthCoefficients<3> {
  static constexpr std::array<real, 3> b{23.0 / 12.0, -16.0 / 12.0, 5.0 / 12.0};
};
template <>
struct AdamsBashforthCoefficients<4> {
  static constexpr std::array<real, 4> b{55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0};
};

// Largest stable |lambda dt| of AB<Order> on the negative real axis and on the imaginary
// axis (SPEC §6.1; AB1/AB2 are unstable on the imaginary axis, reported as 0).
template <int Order>
struct AdamsBashforthStability;
template <>
struct AdamsBashforthStability<1> {
  static constexpr real real_axis = 2.0, imaginary_axis = 0.0;
};
template <>
struct AdamsBashforthStability<2> {
  static constexpr real real_axis = 1.0, imaginary_axis = 0.0;
};
template <>
struct AdamsBashforthStability<3> {
  static constexpr real real_axis = 6.0 / 11.0, imaginary_axis = 0.7236272270;
};

template <int Order, class Stored = real>
class AdamsBashforth {
  static_assert(Order >= 1 && Order <= 4, "AdamsBashforth is provided for orders 1 to 4");
  static_assert(std::is_floating_point_v<Stored>, "AdamsBashforth: Stored must be float or double");

 public:
  static constexpr int order = Order;
  using stored_type = Stored;
  // Past rates kept: f_n is the caller's current rate, so only f_{n-1} ... f_{n-Order+1}
  // are stored (Order - 1 slots of size() values; docs/performance.md, memory).
  static constexpr int slots = Order - 1;

  explicit AdamsBashforth(Index size = 0) { resize(size); }

  // Sets the block size and forgets the history (the next steps ramp up from AB1).
  void resize(Index size) {
    require_non_negative("AdamsBashforth size", static_cast<double>(size));
    size_ = size;
    history_.assign(static_cast<std::size_t>(size * slots), Stored(0));
    reset();
  }
  // Forgets the history: the next step is AB1, then AB2, ... up to Order.
  void reset() {
    depth_ = 0;
    head_ = 0;
    dt_ = 0.0;
  }
  Index size() const { return size_; }
  // Number of past rates held (0 before the first step, at most Order - 1 after it).
  int history_depth() const { return depth_; }

  // Exact-history start: provide f_{n-1}, ..., f_{n-Order+1} (oldest last) before the first
  // advance, e.g. from an analytic solution or a Runge–Kutta start (SPEC §6.2).
  void seed_history(const std::vector<const real*>& past_rates_newest_first, real dt) {
    reset();
    if (static_cast<int>(past_rates_newest_first.size()) > slots)
      throw InvalidParameter("AdamsBashforth seed_history count", static_cast<double>(past_rates_newest_first.size()),
                             "[0, Order-1]");
    require_positive("dt", dt);
    dt_ = dt;
    const int count = static_cast<int>(past_rates_newest_first.size());
    // Slot (head_ - k) mod slots holds f_{n-k}, k = 1 .. depth.
    for (int k = 1; k <= count; ++k) {
      Stored* slot = slot_ptr(past_slot(k));
      const real* src = past_rates_newest_first[static_cast<std::size_t>(k - 1)];
      for (Index i = 0; i < size_; ++i) slot[i] = static_cast<Stored>(src[i]);
    }
    depth_ = count;
  }

  // y <- y_{n+1} from y_n and the current rate f_n (which is stored for later steps).
  // dt must stay constant between resets: a variable-step AB needs other coefficients.
  void advance(real* y, const real* rate, real dt) { advance_impl<0>(y, rate, nullptr, dt); }
  void advance(Eigen::Ref<ArrayX> y, const Eigen::Ref<const ArrayX>& rate, real dt) {
    check_size(y.size(), rate.size());
    advance(y.data(), rate.data(), dt);
  }
  // The same with the rate f_n[i] = rate[i] * scale[i / Components] formed on the fly (e.g.
  // acceleration = force * inverse mass per particle), so the caller keeps no rate array.
  // Bit-identical to advance() on the precomputed product.
  template <int Components>
  void advance_scaled(real* y, const real* rate, const real* scale, real dt) {
    static_assert(Components >= 1, "advance_scaled: Components >= 1");
    advance_impl<Components>(y, rate, scale, dt);
  }

  // The same advance split for callers that fuse several blocks into one pass over their
  // entities, or cut it into thread ranges (MultistepMotion::after_forces_fused): begin_pass()
  // checks dt and names the rates in use, Pass::increment() gives dt-free sum_k b_k f_{n-k} of
  // one element and stores f_n (any element order, any thread), end_pass() rotates the ring.
  // Bit-identical to advance().
  struct Pass {
    int used = 1;                         // order of the step (the AB1 -> AB<Order> ramp)
    std::array<const Stored*, Order> f{};  // f[k] = f_{n-k}, k = 1 .. used - 1
    Stored* store = nullptr;              // where f_n goes (may be f[Order - 1]: read first)
    template <int Used>
    real increment(Index i, real r) const {
      constexpr auto b = AdamsBashforthCoefficients<Used>::b;
      real sum = 0.0;
      sum += b[0] * r;
      for (int k = 1; k < Used; ++k) sum += b[k] * static_cast<real>(f[k][i]);
      if constexpr (slots > 0) store[i] = static_cast<Stored>(r);
      return sum;
    }
  };
  Pass begin_pass(real dt) {
    check_dt(dt);
    Pass p;
    p.used = depth_ + 1;
    for (int k = 1; k < p.used; ++k) p.f[static_cast<std::size_t>(k)] = slot_ptr(past_slot(k));
    p.store = slots > 0 ? slot_ptr(head_) : nullptr;
    return p;
  }
  void end_pass() {
    if constexpr (slots > 0) {
      head_ = (head_ + 1) % slots;
      if (depth_ < slots) ++depth_;
    }
  }

  // Reorders the stored rates when the entities they belong to are reordered: entity e of
  // the new order is entity new_to_old[e] of the old one, each with `components` values.
  void permute(const std::vector<Index>& new_to_old, int components) {
    if (static_cast<Index>(new_to_old.size()) * components != size_)
      throw InvalidParameter("AdamsBashforth permute size", static_cast<double>(new_to_old.size()),
                             "block size / components");
    if (slots == 0 || depth_ == 0) return;
    std::vector<Stored> scratch(static_cast<std::size_t>(size_));
    for (int s = 0; s < slots; ++s) {
      Stored* slot = slot_ptr(s);
      for (std::size_t e = 0; e < new_to_old.size(); ++e)
        for (int c = 0; c < components; ++c)
          scratch[e * components + c] = slot[new_to_old[e] * components + c];
      std::copy(scratch.begin(), scratch.end(), slot);
    }
  }
  // The raw ring buffer, for checkpoints: Order - 1 slots of size() values (f_{n-k} in slot
  // (head - k) mod (Order - 1)), plus head, depth and dt.
  const std::vector<Stored>& raw_history() const { return history_; }
  int raw_head() const { return head_; }
  real raw_dt() const { return dt_; }
  void restore_raw(const std::vector<Stored>& history, int head, int depth, real dt) {
    if (history.size() != history_.size())
      throw InvalidParameter("AdamsBashforth restore size", static_cast<double>(history.size()),
                             std::to_string(history_.size()));
    if (head < 0 || head >= std::max(1, slots))
      throw InvalidParameter("AdamsBashforth restore head", head, "[0, " + std::to_string(std::max(0, slots - 1)) + "]");
    if (depth < 0 || depth > slots)
      throw InvalidParameter("AdamsBashforth restore depth", depth, "[0, " + std::to_string(slots) + "]");
    history_ = history;
    head_ = head;
    depth_ = depth;
    dt_ = dt;
  }

 private:
  // Components == 0: the rate as given; else rate[i] * scale[i / Components].
  template <int Components>
  void advance_impl(real* y, const real* rate, const real* scale, real dt) {
    const Pass pass = begin_pass(dt);
    switch (pass.used) {
      case 1:
        apply<1, Components>(pass, y, rate, scale, dt);
        break;
      case 2:
        if constexpr (Order >= 2) apply<2, Components>(pass, y, rate, scale, dt);
        break;
      case 3:
        if constexpr (Order >= 3) apply<3, Components>(pass, y, rate, scale, dt);
        break;
      default:
        if constexpr (Order >= 4) apply<4, Components>(pass, y, rate, scale, dt);
        break;
    }
    end_pass();
  }

  Stored* slot_ptr(int slot) { return history_.data() + static_cast<std::size_t>(slot) * size_; }
  // Slot of f_{n-k}, 1 <= k <= slots.
  int past_slot(int k) const { return slots > 0 ? (head_ - k + 4 * slots) % std::max(1, slots) : 0; }

  // One pass: y += dt sum_k b_k f_{n-k}, then f_n overwrites the oldest slot (slot head_,
  // read first when Used - 1 == slots). The sum keeps the order 0 + b_0 f_n + b_1 f_{n-1} + ...
  // GCC 12 at -O3 warns that a caller's small, fully initialised rate array "may be used
  // uninitialized" once this loop is inlined (a false positive of its loop versioning).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  template <int Used, int Components>
  void apply(const Pass& pass, real* __restrict y, const real* __restrict rate, const real* __restrict scale, real dt) {
    constexpr auto b = AdamsBashforthCoefficients<Used>::b;
    std::array<const Stored*, Used> f{};
    for (int k = 1; k < Used; ++k) f[k] = pass.f[static_cast<std::size_t>(k)];
    Stored* store = pass.store;  // may be f[slots]: read, then written
    auto one = [&](Index i, real r) {  // the arithmetic of Pass::increment
      real increment = 0.0;
      increment += b[0] * r;
      for (int k = 1; k < Used; ++k) increment += b[k] * static_cast<real>(f[k][i]);
      if constexpr (slots > 0) store[i] = static_cast<Stored>(r);
      y[i] += dt * increment;
    };
    if constexpr (Components == 0) {
      for (Index i = 0; i < size_; ++i) one(i, rate[i]);
    } else {
      const Index entities = size_ / Components;
      for (Index e = 0; e < entities; ++e)
        for (int c = 0; c < Components; ++c) one(Components * e + c, rate[Components * e + c] * scale[e]);
    }
    (void)scale;
    (void)store;
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
  void check_dt(real dt) {
    require_positive("dt", dt);
    if (depth_ > 0 && dt != dt_)
      throw InvalidParameter("dt", dt, "the constant step " + std::to_string(dt_) +
                                           " of this Adams-Bashforth history (call reset() to change dt)");
    dt_ = dt;
  }
  void check_size(Index y_size, Index rate_size) const {
    if (y_size != size_) throw InvalidParameter("AdamsBashforth state size", static_cast<double>(y_size), std::to_string(size_));
    if (rate_size != size_)
      throw InvalidParameter("AdamsBashforth rate size", static_cast<double>(rate_size), std::to_string(size_));
  }

  Index size_ = 0;
  std::vector<Stored> history_;
  int head_ = 0;
  int depth_ = 0;
  real dt_ = 0.0;
};

}  // namespace fluidbed::integrate
