// Structure-of-arrays particle store: each vector field is a 3xN Eigen block (column n is
// particle n), each scalar field an array. Particles may be reordered (sorted by cell) at
// any time; `id` stays with the particle and keys anything that must survive a reorder.
#pragma once

#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace fluidbed::particles {

struct ParticleStore {
  Matrix3X position;          // [m]
  Matrix3X velocity;          // [m s^-1]
  Matrix3X angular_velocity;  // [rad s^-1]
  Matrix3X force;             // [N], total on the particle in the current step
  Matrix3X torque;            // [N m]
  ArrayX radius;              // [m]
  ArrayX mass;                // [kg]
  ArrayX inverse_mass;        // [kg^-1]
  ArrayX inverse_inertia;     // [kg^-1 m^-2], solid sphere I = 2/5 m R^2
  std::vector<std::int32_t> material;  // index into a MaterialTable
  std::vector<Index> id;               // stable identity, 0..N-1 at creation

  Index size() const { return radius.size(); }

  // N particles at rest, all fields zero except geometry-derived ones set by set_sphere.
  void resize(Index n) {
    require_non_negative("particle count", static_cast<double>(n));
    position.setZero(3, n);
    velocity.setZero(3, n);
    angular_velocity.setZero(3, n);
    force.setZero(3, n);
    torque.setZero(3, n);
    radius.setZero(n);
    mass.setZero(n);
    inverse_mass.setZero(n);
    inverse_inertia.setZero(n);
    material.assign(static_cast<std::size_t>(n), 0);
    id.resize(static_cast<std::size_t>(n));
    for (Index i = 0; i < n; ++i) id[static_cast<std::size_t>(i)] = i;
  }

  // A solid sphere of the given radius and density at `centre`.
  void set_sphere(Index i, const Vec3& centre, real sphere_radius, real density, int material_index = 0) {
    require_positive("particle radius", sphere_radius);
    require_positive("particle density", density);
    position.col(i) = centre;
    radius(i) = sphere_radius;
    mass(i) = density * sphere_volume(sphere_radius);
    inverse_mass(i) = 1.0 / mass(i);
    inverse_inertia(i) = 1.0 / (0.4 * mass(i) * sphere_radius * sphere_radius);
    material[static_cast<std::size_t>(i)] = material_index;
  }

  // Reorders every field: particle k of the new order is particle new_to_old[k] of the old.
  void permute(const std::vector<Index>& new_to_old) {
    const Index n = size();
    if (static_cast<Index>(new_to_old.size()) != n)
      throw InvalidParameter("permutation size", static_cast<double>(new_to_old.size()), std::to_string(n));
    auto permute_vec = [&](Matrix3X& field) {
      Matrix3X out(3, n);
      for (Index k = 0; k < n; ++k) out.col(k) = field.col(new_to_old[static_cast<std::size_t>(k)]);
      field.swap(out);
    };
    auto permute_scalar = [&](ArrayX& field) {
      ArrayX out(n);
      for (Index k = 0; k < n; ++k) out(k) = field(new_to_old[static_cast<std::size_t>(k)]);
      field.swap(out);
    };
    permute_vec(position);
    permute_vec(velocity);
    permute_vec(angular_velocity);
    permute_vec(force);
    permute_vec(torque);
    permute_scalar(radius);
    permute_scalar(mass);
    permute_scalar(inverse_mass);
    permute_scalar(inverse_inertia);
    std::vector<std::int32_t> new_material(static_cast<std::size_t>(n));
    std::vector<Index> new_id(static_cast<std::size_t>(n));
    for (Index k = 0; k < n; ++k) {
      new_material[static_cast<std::size_t>(k)] = material[static_cast<std::size_t>(new_to_old[static_cast<std::size_t>(k)])];
      new_id[static_cast<std::size_t>(k)] = id[static_cast<std::size_t>(new_to_old[static_cast<std::size_t>(k)])];
    }
    material.swap(new_material);
    id.swap(new_id);
  }
};

}  // namespace fluidbed::particles
