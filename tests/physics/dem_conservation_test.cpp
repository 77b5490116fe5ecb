// Conservation in DEM scenes run through the engine: an elastic gas of spheres in a periodic
// box keeps its energy, and frictional collisions keep the total linear momentum.
#include <fluidbed/particles/packing.hpp>
#include <fluidbed/scene/dem_engine.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;

namespace {

struct ElasticVerlet {
  using contact_model = contact::HertzElastic;
  using broad_phase = search::VerletList;
  using motion = integrate::VelocityVerletMotion;
  static constexpr bool walls = false;
};
struct FrictionalAB3 {
  using contact_model = contact::HertzMindlinTsuji;
  using broad_phase = search::VerletList;
  using motion = integrate::AB3Motion;
  static constexpr bool walls = false;
};

// 300 paper-size particles at solid fraction ~0.2 in a fully periodic box, random velocities.
particles::ParticleStore gas_of_spheres(search::Domain& domain, std::uint64_t seed) {
  particles::PackingParams pack;
  pack.lower = Vec3::Zero();
  pack.upper = Vec3::Constant(1.4e-3);  // solid fraction 0.19
  pack.count = 300;
  pack.mean_diameter = 150e-6;
  pack.diameter_half_width = 6.25e-6;
  pack.gap = 1e-6;
  pack.seed = seed;
  const auto packing = particles::random_packing(pack);
  domain.lower = pack.lower;
  domain.upper = pack.upper;
  domain.periodic = {true, true, true};
  particles::ParticleStore p;
  p.resize(pack.count);
  Random random(seed + 7);
  for (Index i = 0; i < pack.count; ++i) {
    p.set_sphere(i, packing.position.col(i), packing.radius(i), 1000.0);
    for (int a = 0; a < 3; ++a) p.velocity(a, i) = 0.1 * (2.0 * random.uniform01() - 1.0);
  }
  return p;
}

}  // namespace

TEST_CASE("an elastic gas of spheres keeps its energy over 1e5 steps", "[physics][dem]") {
  search::Domain domain;
  particles::ParticleStore p = gas_of_spheres(domain, 3);
  particles::MaterialTable table;
  table.add(particles::paper_material());
  scene::DemEngine<ElasticVerlet>::Params params;
  // Relative speeds reach ~0.3 m/s: t_c(0.3 m/s) = 5.0 us; dt = 5e-8 gives ~100 steps per contact.
  params.dt = 5e-8;
  params.gravity.setZero();
  scene::DemEngine<ElasticVerlet> engine(p, table, domain, params);
  const real e0 = engine.kinetic_energy();
  real worst = 0.0;
  for (int n = 0; n < 100000; ++n) {
    engine.step();
    if (engine.contact_count() == 0) worst = std::max(worst, std::abs(engine.kinetic_energy() - e0) / e0);
  }
  // Velocity Verlet is symplectic: away from contacts (no stored elastic energy) the kinetic
  // energy returns to e0 up to the error of each contact's onset/end inside a step, which is
  // small at ~100 steps per contact and does not accumulate systematically. Measured 6.7e-7
  // (g++ 12, -O3); 1e-5 leaves room for other compilers and flags, while a lost or doubled
  // pair force, a wrong integrator phase or a missed contact moves it by 1e-2 or more.
  INFO("relative kinetic energy error between contacts: " << worst);
  CHECK(worst < 1e-5);
}

TEST_CASE("frictional collisions conserve total linear momentum to round-off", "[physics][dem]") {
  search::Domain domain;
  particles::ParticleStore p = gas_of_spheres(domain, 5);
  particles::MaterialTable table;
  table.add(particles::paper_material());
  scene::DemEngine<FrictionalAB3>::Params params;
  params.dt = 1e-7;
  params.gravity.setZero();
  scene::DemEngine<FrictionalAB3> engine(p, table, domain, params);
  auto momentum = [&] {
    Vec3 m = Vec3::Zero();
    const auto& q = engine.particles();
    for (Index i = 0; i < q.size(); ++i) m += q.mass(i) * q.velocity.col(i);
    return m;
  };
  auto scale = [&] {
    real s = 0.0;
    const auto& q = engine.particles();
    for (Index i = 0; i < q.size(); ++i) s += q.mass(i) * q.velocity.col(i).norm();
    return s;
  };
  const Vec3 m0 = momentum();
  Index contacts = 0;
  for (int n = 0; n < 20000; ++n) {
    engine.step();
    contacts += engine.contact_count();
  }
  REQUIRE(contacts > 1000);  // collisions did happen
  // Pair forces are applied as +f/-f and AB3 is linear in the rates, so the total momentum
  // changes only by round-off: 1e-12 of the sum of |m v| after 2e4 steps.
  CHECK((momentum() - m0).norm() < 1e-12 * scale());
}
