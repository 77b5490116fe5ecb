// Null roles of a ContactModel: they declare `enabled = false`, hold nothing and are skipped
// at compile time, so a model without damping or friction pays nothing for them (empty
// Coefficients folded away, history_size 0, no rotation block). Checked by traits and sizeof
// in tests/unit/contact/contact_model_test.cpp; the saving is measured in
// bench/micro/contact_kernels.cpp.
#pragma once

#include <fluidbed/contact/geometry.hpp>
#include <fluidbed/particles/material.hpp>

namespace fluidbed::contact {

// No normal dashpot: a purely elastic contact (e = 1 whatever the pair's restitution).
struct DampingNone {
  static constexpr bool enabled = false;
  static constexpr NormalLaw law = NormalLaw::Linear;  // unused
  struct Params {
    void validate() const {}
  };
  struct Coefficients {};
  DampingNone() = default;
  explicit DampingNone(const Params&) {}
  Coefficients coefficients(const particles::PairMaterial&) const { return {}; }
  template <class G>
  real force(const G&, const NormalResponse&, const Coefficients&) const { return 0.0; }
  Params params;
};

// Frictionless contact: no tangential force, no history, no torque.
struct TangentialNone {
  static constexpr bool enabled = false;
  static constexpr int history_size = 0;
  static constexpr bool needs_contact_radius = false;
  struct Params {
    void validate() const {}
  };
  struct Coefficients {};
  TangentialNone() = default;
  explicit TangentialNone(const Params&) {}
  Coefficients coefficients(const particles::PairMaterial&) const { return {}; }
  Vec3 force(const PairGeometry&, const NormalResponse&, const Coefficients&, real*, real) const {
    return Vec3::Zero();
  }
  template <class G>
  Real3 force_lane(const G&, const NormalResponse&, const Coefficients&, Real3&, real) const {
    return Real3{{0.0, 0.0, 0.0}};
  }
  Params params;
};

}  // namespace fluidbed::contact
