// The contact law as a composition of compile-time roles, ContactModel<Normal, Damping,
// Tangential>, and the named presets (the paper's HertzMindlinTsuji among them).
//
// evaluate() runs the roles in one fixed order and passes data by arguments only:
//   1. normal:     elastic F_n (and the secant stiffness, the Hertz contact radius);
//   2. damping:    F_n += dashpot; then, if the damping's clamp_tensile is set, F_n = max(F_n, 0);
//   3. tangential: F_t from the history, capped at mu |F_n| with the *total* F_n of step 2
//                  (in the tensile phase of an unclamped dashpot |F_n| is the pull's magnitude).
// Force on i: -F_n n + F_t (n from i to j); see geometry.hpp for every sign convention.
// evaluate_lane() is the same composition on plain reals (PairLane, Real3 history), which the
// engine's blocked pair kernel vectorises across contacts; evaluate() wraps it for Eigen types.
// Null roles (DampingNone, TangentialNone) are removed by `if constexpr`; their empty
// Coefficients cost no bytes (empty-base folding), and history_size / needs_rotation follow.
// A damping role is exact for one normal law only (SPEC §5.2-5.3): a mismatch fails to compile.
// Tested in tests/unit/contact/contact_model_test.cpp, tests/physics/restitution_test.cpp,
// tests/physics/chung_ooi_test.cpp and tests/physics/contact_momentum_test.cpp.
#pragma once

#include <fluidbed/contact/damping_linear.hpp>
#include <fluidbed/contact/damping_tsuji.hpp>
#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/contact/none.hpp>
#include <fluidbed/contact/normal_hertz.hpp>
#include <fluidbed/contact/normal_hooke.hpp>
#include <fluidbed/contact/restitution.hpp>
#include <fluidbed/contact/tangential_linear.hpp>
#include <fluidbed/contact/tangential_mindlin.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/particles/material.hpp>

#include <algorithm>
#include <cmath>

namespace fluidbed::contact {

namespace detail {
// One role's coefficients as a base class; the slot index keeps the bases distinct.
template <class Role, int Slot>
struct CoefficientSlot : Role::Coefficients {};
}  // namespace detail

template <class Normal, class Damping, class Tangential>
class ContactModel {
  static_assert(Normal::enabled, "a ContactModel needs a normal force role");
  static_assert(!Damping::enabled || Damping::law == Normal::law,
                "this damping role's restitution link is exact for another normal force law "
                "(DampingLinear goes with NormalHooke, DampingTsuji with NormalHertz)");

  using NormalSlot = detail::CoefficientSlot<Normal, 0>;
  using DampingSlot = detail::CoefficientSlot<Damping, 1>;
  using TangentialSlot = detail::CoefficientSlot<Tangential, 2>;

 public:
  using NormalRole = Normal;
  using DampingRole = Damping;
  using TangentialRole = Tangential;

  static constexpr int history_size = Tangential::history_size;  // reals per contact
  static constexpr bool needs_rotation = Tangential::enabled;    // torques / angular velocity
  static constexpr bool has_damping = Damping::enabled;
  static constexpr bool has_friction = Tangential::enabled;

  struct Params {
    typename Normal::Params normal;
    typename Damping::Params damping;
    typename Tangential::Params tangential;
  };

  // Per material pair, precomputed once. Null roles add no bytes.
  struct Coefficients : NormalSlot, DampingSlot, TangentialSlot {
    const typename Normal::Coefficients& normal_part() const { return static_cast<const NormalSlot&>(*this); }
    const typename Damping::Coefficients& damping_part() const { return static_cast<const DampingSlot&>(*this); }
    const typename Tangential::Coefficients& tangential_part() const {
      return static_cast<const TangentialSlot&>(*this);
    }
  };

  ContactModel() = default;
  explicit ContactModel(const Params& p) : normal_(p.normal), damping_(p.damping), tangential_(p.tangential) {}

  Params params() const { return Params{normal_.params, damping_.params, tangential_.params}; }
  const Normal& normal_role() const { return normal_; }
  const Damping& damping_role() const { return damping_; }
  const Tangential& tangential_role() const { return tangential_; }

  // Validates the pair (e in (0, 1], mu >= 0, and what each role reads, e.g. E*, G* > 0).
  Coefficients coefficients(const particles::PairMaterial& pair) const {
    require_restitution("pair restitution", pair.restitution);
    require_non_negative("pair friction", pair.friction);
    Coefficients c;
    static_cast<typename Normal::Coefficients&>(static_cast<NormalSlot&>(c)) = normal_.coefficients(pair);
    static_cast<typename Damping::Coefficients&>(static_cast<DampingSlot&>(c)) = damping_.coefficients(pair);
    static_cast<typename Tangential::Coefficients&>(static_cast<TangentialSlot&>(c)) = tangential_.coefficients(pair);
    return c;
  }

  // Force for one touching contact (g.overlap > 0). `history` holds history_size reals owned
  // by the engine, zero when the contact starts (may be nullptr when history_size == 0);
  // it is updated, so call once per contact per step. dt [s] is the time step.
  FLUIDBED_ALWAYS_INLINE ContactForce evaluate(const PairGeometry& g, const Coefficients& c, real* history, real dt) const {
    Real3 xi{{0.0, 0.0, 0.0}};
    if constexpr (Tangential::history_size > 0)
      for (int a = 0; a < 3; ++a) xi[a] = history[a];
    const LaneForce f = evaluate_lane(g, c, xi, dt);
    if constexpr (Tangential::history_size > 0)
      for (int a = 0; a < 3; ++a) history[a] = xi[a];
    ContactForce out;
    out.force = Vec3(f.force[0], f.force[1], f.force[2]);
    out.tangential = Vec3(f.tangential[0], f.tangential[1], f.tangential[2]);
    return out;
  }
  // The same on plain reals (G: PairGeometry or PairLane; the engine's SIMD pair kernel). xi
  // holds the history_size (0 or 3) history reals, updated in place.
  template <class G>
  FLUIDBED_ALWAYS_INLINE LaneForce evaluate_lane(const G& g, const Coefficients& c, Real3& xi, real dt) const {
    static_assert(history_size == 0 || history_size == 3, "evaluate_lane carries 3 history reals");
    NormalResponse response = normal_.evaluate(g, c.normal_part());
    if constexpr (Damping::enabled) {
      response.force += damping_.force(g, response, c.damping_part());
      if (damping_.params.clamp_tensile) response.force = response.force < real(0) ? real(0) : response.force;  // std::max
    }
    LaneForce out;
    for (int a = 0; a < 3; ++a) out.force[a] = -response.force * g.normal[a];
    if constexpr (Tangential::enabled) {
      if constexpr (Tangential::needs_contact_radius && !Normal::computes_contact_radius)
        response.contact_radius = std::sqrt(g.effective_radius * g.overlap);
      out.tangential = tangential_.force_lane(g, response, c.tangential_part(), xi, dt);
      for (int a = 0; a < 3; ++a) out.force[a] += out.tangential[a];
    } else {
      (void)xi;
      (void)dt;
      for (int a = 0; a < 3; ++a) out.tangential[a] = 0.0;
    }
    return out;
  }

  // Elastic contact duration [s] at normal approach speed `speed` (Hertz: SPEC §5.1, shorter
  // for faster impacts; Hooke: pi sqrt(m*/k)). Damping only lengthens it: a safe dt guard.
  real contact_time(const Coefficients& c, real effective_radius, real effective_mass, real speed) const {
    return normal_.contact_time(c.normal_part(), effective_radius, effective_mass, speed);
  }

 private:
  Normal normal_;
  Damping damping_;
  Tangential tangential_;
};

// The paper's model: Hertz + Tsuji dashpot + Mindlin no-slip tangential spring with Coulomb limit.
using HertzMindlinTsuji = ContactModel<NormalHertz, DampingTsuji, TangentialMindlin>;
using HertzFrictionless = ContactModel<NormalHertz, DampingTsuji, TangentialNone>;
using HertzElastic = ContactModel<NormalHertz, DampingNone, TangentialNone>;
// LSD; NormalHooke::Params{stiffness [N m^-1]} must be set.
using LinearSpringDashpot = ContactModel<NormalHooke, DampingLinear, TangentialNone>;
// LSD with the linear tangential spring-dashpot k_t = (2/7) k (TangentialLinear) and Coulomb limit.
using LinearSpringDashpotFriction = ContactModel<NormalHooke, DampingLinear, TangentialLinear>;
// LSD normal with the Mindlin tangential stiffness 8 G* sqrt(R* delta) (contact radius computed).
using LinearSpringDashpotMindlin = ContactModel<NormalHooke, DampingLinear, TangentialMindlin>;

}  // namespace fluidbed::contact
