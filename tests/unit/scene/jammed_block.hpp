// Test fixture shared by the DEM engine tests: a jammed, jostling block of paper particles
// (lattice-placed, grown 5 %, random velocities up to 0.05 m/s) filling a walled box.
#pragma once

#include <fluidbed/particles/material.hpp>
#include <fluidbed/particles/packing.hpp>
#include <fluidbed/particles/particle_store.hpp>
#include <fluidbed/search/domain.hpp>

#include <cstdint>
#include <random>

namespace fluidbed::test {

struct JammedBlock {
  particles::ParticleStore particles;
  particles::MaterialTable materials;
  search::Domain domain;
};

inline JammedBlock jammed_block(Index count, real height, std::uint64_t seed) {
  particles::PackingParams pack;
  pack.upper = Vec3(1.5e-3, height, 1.5e-3);
  pack.count = count;
  pack.mean_diameter = 150e-6;
  pack.diameter_half_width = 6.25e-6;
  pack.lattice = particles::Lattice::simple_cubic;
  pack.lattice_spacing = 156.25e-6;
  const particles::Packing packing = particles::lattice_packing(pack);
  JammedBlock b;
  b.particles.resize(pack.count);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> speed(-0.05, 0.05);
  for (Index i = 0; i < pack.count; ++i) {
    b.particles.set_sphere(i, packing.position.col(i), 1.05 * packing.radius(i), particles::paper_material().density);
    b.particles.velocity.col(i) = Vec3(speed(rng), speed(rng), speed(rng));
  }
  b.materials.add(particles::paper_material());
  b.domain.upper = pack.upper;
  return b;
}

}  // namespace fluidbed::test
