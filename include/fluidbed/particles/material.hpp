// Particle materials and the pair mixing rules of SPEC §5:
//   1/R* = 1/R1 + 1/R2,  1/m* = 1/m1 + 1/m2,  1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2,
//   1/G* = (2-nu1)/G1 + (2-nu2)/G2 with G = E/(2(1+nu)).  A rigid wall has R, m, E -> inf.
// Tested in tests/unit/particles/material_test.cpp against SPEC §5.5.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <limits>
#include <string>
#include <vector>

namespace fluidbed::particles {

struct Material {
  real density = 1000.0;        // [kg m^-3]
  real young_modulus = 1.2e8;   // [Pa]
  real poisson_ratio = 0.3;     // [-]
  real restitution = 0.986;     // normal coefficient of restitution [-]
  real friction = 0.1;          // Coulomb friction coefficient [-]

  real shear_modulus() const { return young_modulus / (2.0 * (1.0 + poisson_ratio)); }

  void validate(const std::string& prefix = "material") const {
    require_positive(prefix + ".density", density);
    require_positive(prefix + ".young_modulus", young_modulus);
    require_in_range(prefix + ".poisson_ratio", poisson_ratio, -1.0, 0.5, true, true);
    require_in_range(prefix + ".restitution", restitution, 0.0, 1.0, true, false);
    require_non_negative(prefix + ".friction", friction);
  }
};

// The Table 1 particles of the paper (E 1.2e8 Pa, nu 0.3, rho 1000, e 0.986, mu 0.1).
inline Material paper_material() { return Material{}; }

// Everything a contact law needs that depends on the two materials only.
struct PairMaterial {
  real effective_young_modulus = 0.0;  // E* [Pa]
  real effective_shear_modulus = 0.0;  // G* [Pa]
  real restitution = 1.0;              // [-]
  real friction = 0.0;                 // [-]
};

inline real effective_radius(real r1, real r2) { return r1 * r2 / (r1 + r2); }
inline real effective_mass(real m1, real m2) { return m1 * m2 / (m1 + m2); }

inline PairMaterial mix(const Material& a, const Material& b) {
  PairMaterial p;
  p.effective_young_modulus =
      1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.young_modulus +
             (1.0 - b.poisson_ratio * b.poisson_ratio) / b.young_modulus);
  p.effective_shear_modulus =
      1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() + (2.0 - b.poisson_ratio) / b.shear_modulus());
  // Unlike pairs default to the smaller (more dissipative) value; MaterialTable can override.
  p.restitution = a.restitution < b.restitution ? a.restitution : b.restitution;
  p.friction = a.friction < b.friction ? a.friction : b.friction;
  return p;
}

// Contact with a rigid, immovable wall: only the particle deforms.
inline PairMaterial mix_with_rigid_wall(const Material& a) {
  PairMaterial p;
  p.effective_young_modulus = a.young_modulus / (1.0 - a.poisson_ratio * a.poisson_ratio);
  p.effective_shear_modulus = a.shear_modulus() / (2.0 - a.poisson_ratio);
  p.restitution = a.restitution;
  p.friction = a.friction;
  return p;
}

// Materials by index with their pair table; pair restitution and friction can be overridden.
class MaterialTable {
 public:
  int add(const Material& m) {
    m.validate("material[" + std::to_string(materials_.size()) + "]");
    materials_.push_back(m);
    rebuild();
    return static_cast<int>(materials_.size()) - 1;
  }
  int size() const { return static_cast<int>(materials_.size()); }
  const Material& operator[](int i) const { return materials_.at(static_cast<std::size_t>(i)); }
  const PairMaterial& pair(int a, int b) const { return pairs_[static_cast<std::size_t>(a * size() + b)]; }
  const PairMaterial& wall(int a) const { return walls_[static_cast<std::size_t>(a)]; }

  void set_pair_restitution(int a, int b, real e) {
    require_in_range("pair restitution", e, 0.0, 1.0, true, false);
    at(a, b).restitution = e;
    at(b, a).restitution = e;
  }
  void set_pair_friction(int a, int b, real mu) {
    require_non_negative("pair friction", mu);
    at(a, b).friction = mu;
    at(b, a).friction = mu;
  }

 private:
  PairMaterial& at(int a, int b) {
    if (a < 0 || a >= size()) throw InvalidParameter("material index", a, "[0, " + std::to_string(size() - 1) + "]");
    if (b < 0 || b >= size()) throw InvalidParameter("material index", b, "[0, " + std::to_string(size() - 1) + "]");
    return pairs_[static_cast<std::size_t>(a * size() + b)];
  }
  void rebuild() {
    const int n = size();
    std::vector<PairMaterial> pairs(static_cast<std::size_t>(n * n));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        // Keep user overrides of existing pairs.
        if (a < n - 1 && b < n - 1)
          pairs[static_cast<std::size_t>(a * n + b)] = pairs_[static_cast<std::size_t>(a * (n - 1) + b)];
        else
          pairs[static_cast<std::size_t>(a * n + b)] = mix(materials_[a], materials_[b]);
      }
    pairs_ = std::move(pairs);
    walls_.clear();
    for (const auto& m : materials_) walls_.push_back(mix_with_rigid_wall(m));
  }
  std::vector<Material> materials_;
  std::vector<PairMaterial> pairs_;
  std::vector<PairMaterial> walls_;
};

}  // namespace fluidbed::particles
