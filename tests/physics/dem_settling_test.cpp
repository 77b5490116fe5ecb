// A bed of the paper's material settles under gravity, comes to rest and stays in the box.
#include <fluidbed/scene/bed_builder.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <catch2/catch.hpp>

using namespace fluidbed;

TEST_CASE("a settling bed of the paper's particles comes to rest inside the box", "[physics][dem]") {
  scene::BedBuildParams bed;
  bed.domain.upper = Vec3(1.35e-3, 6e-3, 1.25e-3);
  bed.count = 1500;
  io::Progress quiet(false);
  scene::BedBuildReport report;
  particles::ParticleStore store = scene::build_settled_bed<scene::PaperDemRecipe>(bed, quiet, &report);
  CHECK(report.fast.settled);
  CHECK(report.relax.settled);

  // Then the production model (e = 0.986) from rest: the bed must stay at rest (contacts at
  // their elastic equilibrium) and inside the box for 2000 steps (0.65 ms).
  particles::MaterialTable table;
  table.add(bed.material);
  scene::DemEngine<scene::PaperDemRecipe>::Params params;
  params.check_every_steps = 100;  // aborts if a particle leaves the box or goes NaN
  scene::DemEngine<scene::PaperDemRecipe> engine(store, table, bed.domain, params);
  for (int n = 0; n < 2000; ++n) engine.step();
  // At rest: rms speed below the settle tolerance (2 mm/s is 1 % of the 0.17 m/s drop speed).
  CHECK(scene::rms_speed(engine.particles()) < bed.relax.rms_speed_tolerance);
  const auto& p = engine.particles();
  for (Index i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      REQUIRE(p.position(a, i) >= bed.domain.lower[a]);
      REQUIRE(p.position(a, i) <= bed.domain.upper[a]);
    }
  // A random packing of slightly frictional spheres lies between random loose and random close
  // packing, solid fraction 0.55-0.64; a narrow box (9 diameters) loosens it near the walls, so
  // accept [0.50, 0.66]. A crystal (0.74) or an unsettled bed falls outside.
  const scene::BedSummary s = scene::summarize_bed(p, bed.domain);
  INFO("bed height " << s.height << " m, solid fraction " << s.bulk_solid_fraction);
  CHECK(s.bulk_solid_fraction > 0.50);
  CHECK(s.bulk_solid_fraction < 0.66);
  CHECK(s.height > 0.0);
  CHECK(s.height < bed.domain.upper[1]);
}
