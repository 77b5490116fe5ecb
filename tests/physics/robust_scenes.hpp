// Scenes shared by the restart and determinism tests: a jammed frictional DEM block and the
// sound-wave bed's coupled scene on unsettled lattice particles; bitwise comparisons.
#pragma once

#include <fluidbed/particles/packing.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

namespace robust {

using namespace fluidbed;
using Engine = scene::DemEngine<scene::PaperDemRecipe>;

inline std::string scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(FLUIDBED_BINARY_DIR) / "robust_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(*a.data()) * static_cast<std::size_t>(a.size())) == 0;
}

inline bool same_particles(const particles::ParticleStore& a, const particles::ParticleStore& b) {
  return a.id == b.id && same_bits(a.position, b.position) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.angular_velocity, b.angular_velocity);
}

// A jammed, jostling block of frictional paper particles (grown 5 % after a simple-cubic lattice
// placement, so most neighbours overlap) with random velocities and spins from `seed`.
inline particles::ParticleStore jammed_block(Index count, const Vec3& upper, std::uint64_t seed) {
  particles::PackingParams pack;
  pack.upper = upper;
  pack.count = count;
  pack.mean_diameter = 150e-6;
  pack.diameter_half_width = 6.25e-6;
  pack.seed = seed;
  pack.lattice = particles::Lattice::simple_cubic;
  pack.lattice_spacing = 156.25e-6;
  const particles::Packing packing = particles::lattice_packing(pack);
  particles::ParticleStore p;
  p.resize(count);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> speed(-0.05, 0.05), spin(-300.0, 300.0);
  for (Index i = 0; i < count; ++i) {
    p.set_sphere(i, packing.position.col(i), 1.05 * packing.radius(i), particles::paper_material().density);
    p.velocity.col(i) = Vec3(speed(rng), speed(rng), speed(rng));
    p.angular_velocity.col(i) = Vec3(spin(rng), spin(rng), spin(rng));
  }
  return p;
}

// The block in a walled box: 1200 particles (one force chunk) or, with threads > 1, 4000 (two
// chunks: DemEngine cuts chunks of at least 2000 particles). E: the engine (the paper's recipe
// unless a test swaps a policy).
template <class E = Engine>
struct BasicDemSetup {
  particles::MaterialTable table;
  search::Domain domain;
  typename E::Params params;
  particles::ParticleStore initial;
  explicit BasicDemSetup(int threads, real dt = 3.25e-7, std::uint64_t seed = 11) {
    table.add(particles::paper_material());
    const bool big = threads > 1;
    domain.upper = big ? Vec3(1.5e-3, 8e-3, 1.5e-3) : Vec3(1.2e-3, 4.2e-3, 1.2e-3);
    initial = jammed_block(big ? 4000 : 1200, domain.upper, seed);
    params.dt = dt;
    params.threads = threads;
    params.skin = 3e-6;  // rebuilds every few steps, and every 2nd rebuild reorders
    params.sort_every_rebuilds = 2;
  }
  std::unique_ptr<E> make(const particles::ParticleStore& p) const {
    return std::make_unique<E>(p, table, domain, params);
  }
};
using DemSetup = BasicDemSetup<>;

// The sound-wave bed's coupled scene (the driver's boundaries and hydrostatic start) on unsettled
// lattice particles (falling, colliding), with the voidage weights held for `voidage_every`
// steps and an inlet ramp of 300 steps (still rising in short tests).
struct CoupledSetup {
  using Scene = scene::CoupledScene<scene::SoundWaveRecipe>;
  scene::SoundWaveConfig config;
  particles::ParticleStore initial;
  int voidage_every = 3;
  int drag_every = 1;
  int threads = 1;
  real skin = 0.0;      // > 0: the DEM's list skin instead of the driver's
  int sort_every = -1;  // >= 0: the DEM's sort_every_rebuilds instead of the driver's
  bool fused_force_pass = true;
  explicit CoupledSetup(Index count = 600, std::uint64_t seed = 1) {
    config.particles = count;
    config.cells_x = 2;  // two cells across (the quick default is one)
    config.cells_y = count > 1000 ? 40 : 20;
    config.ramp_time = 1e-4;
    config.fluidize_time = 1e-4;
    config.velocity_factor = 3.0;
    particles::PackingParams pack;
    pack.upper = Vec3(config.domain_upper()[0], 0.75 * config.domain_upper()[1], config.domain_upper()[2]);
    pack.count = count;
    pack.mean_diameter = config.mean_diameter;
    pack.diameter_half_width = config.diameter_half_width;
    pack.seed = seed;
    pack.lattice = particles::Lattice::simple_cubic;
    const particles::Packing packing = particles::lattice_packing(pack);
    initial.resize(pack.count);
    for (Index i = 0; i < pack.count; ++i)
      initial.set_sphere(i, packing.position.col(i), packing.radius(i), config.material.density);
  }
  std::unique_ptr<Scene> make(const particles::ParticleStore& p) const {
    scene::SoundWaveBed<> study(config);
    Scene::Params params = study.make_scene(p)->params();
    params.voidage_every = voidage_every;
    params.drag_every = drag_every;
    params.dem.threads = threads;
    params.fused_force_pass = fused_force_pass;
    if (skin > 0.0) params.dem.skin = skin;
    if (sort_every >= 0) params.dem.sort_every_rebuilds = sort_every;
    fluid::Boundaries bc;
    bc.set_axis(0, fluid::Periodic{});
    fluid::MassFlowInlet::Params inlet;
    inlet.target_superficial_velocity = config.inlet_velocity();
    inlet.ramp_rate = config.inlet_velocity() / config.ramp_time;
    bc.set(fluid::Face::y_lower, fluid::MassFlowInlet(inlet));
    fluid::RiemannOutlet::Params outlet;
    outlet.ambient_pressure = config.ambient_pressure();
    outlet.far_field_velocity = config.inlet_velocity();
    bc.set(fluid::Face::y_upper, fluid::RiemannOutlet(outlet));
    particles::MaterialTable table;
    table.add(config.material);
    auto out = std::make_unique<Scene>(p, table, study.domain(), study.grid(), bc, params);
    out->gas().set_hydrostatic(config.ambient_pressure(), Vec3(0.0, study.domain().upper[1], 0.0));
    return out;
  }
};

inline bool same_gas(const CoupledSetup::Scene& a, const CoupledSetup::Scene& b) {
  return same_bits(a.gas().conserved(), b.gas().conserved()) && same_bits(a.gas().voidage(), b.gas().voidage()) &&
         a.gas().time() == b.gas().time() && a.gas_substeps() == b.gas_substeps();
}

}  // namespace robust
