// settle_bed: the paper's box (Table 1/2) filled with N particles of the Table 1 material and
// settled under gravity (DEM only, no gas). Writes VTK snapshots, the settled state and a JSON
// summary (bed height, solid fraction, contacts per particle, wall time).
#include <fluidbed/io/json.hpp>
#include <fluidbed/io/options.hpp>
#include <fluidbed/io/particle_state_file.hpp>
#include <fluidbed/io/vtk.hpp>
#include <fluidbed/scene/bed_builder.hpp>
#include <fluidbed/scene/recipes.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

using namespace fluidbed;

int main(int argc, char** argv) {
  io::Options opt("settle_bed", "Fill the paper's box with particles and settle them under gravity (DEM only).");
  opt.add_int("particles", 20000, "number of particles", 1, 10000000);
  opt.add_real("width", 5.4e-3, "m", "box width (x)", 1e-4, 1.0);
  opt.add_real("height", 0.1248, "m", "box height (y, gravity along -y)", 1e-4, 10.0);
  opt.add_real("depth", 1.25e-3, "m", "box depth (z)", 1e-4, 1.0);
  opt.add_real("diameter", 150e-6, "m", "mean particle diameter", 1e-6, 0.1);
  opt.add_real("diameter-half-width", 6.25e-6, "m", "half width of the uniform diameter distribution", 0.0, 0.05);
  opt.add_real("density", 1000.0, "kg/m^3", "particle density", 1.0, 1e5);
  opt.add_real("young-modulus", 1.2e8, "Pa", "Young's modulus", 1e3, 1e13);
  opt.add_real("poisson-ratio", 0.3, "-", "Poisson ratio", -0.99, 0.49);
  opt.add_real("restitution", 0.986, "-", "coefficient of normal restitution", 1e-3, 1.0);
  opt.add_real("friction", 0.1, "-", "friction coefficient", 0.0, 10.0);
  opt.add_real("dt", 3.25e-7, "s", "time step", 1e-12, 1e-3);
  opt.add_real("settle-gravity-factor", 30.0, "-", "temporary gravity multiplier of the collapse stage", 1.0, 1000.0);
  opt.add_real("settle-restitution", 0.3, "-", "temporary restitution while settling", 1e-3, 1.0);
  opt.add_int("seed", 1, "random seed of the initial placement", 0);
  opt.add_int("threads", 1, "OpenMP threads", 1, 256);
  opt.add_string("out", "settle_bed_out", "output folder");
  try {
    if (!opt.parse(argc, argv)) {
      std::printf("%s", opt.help().c_str());
      return 0;
    }
    const std::filesystem::path out = opt.string("out");
    std::filesystem::create_directories(out);
    scene::BedBuildParams bed;
    bed.domain.upper = Vec3(opt.real("width"), opt.real("height"), opt.real("depth"));
    bed.count = opt.integer("particles");
    bed.mean_diameter = opt.real("diameter");
    bed.diameter_half_width = opt.real("diameter-half-width");
    bed.material = particles::Material{opt.real("density"), opt.real("young-modulus"), opt.real("poisson-ratio"),
                                       opt.real("restitution"), opt.real("friction")};
    bed.dt = opt.real("dt");
    bed.gravity_factor = opt.real("settle-gravity-factor");
    bed.restitution = opt.real("settle-restitution");
    bed.seed = static_cast<std::uint64_t>(opt.integer("seed"));
    bed.validate();

    const auto t0 = std::chrono::steady_clock::now();
    io::Progress progress(true, 5.0);
    scene::BedBuildReport report;
    particles::ParticleStore store = scene::build_settled_bed<scene::PaperDemRecipe>(bed, progress, &report);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Contacts are counted by one step of the production engine from the settled state.
    particles::MaterialTable table;
    table.add(bed.material);
    scene::DemEngine<scene::PaperDemRecipe>::Params params;
    params.dt = bed.dt;
    scene::DemEngine<scene::PaperDemRecipe> engine(store, table, bed.domain, params);
    engine.step();
    const auto contacts = engine.contacts_per_particle();
    double mean_contacts = 0.0;
    std::vector<Index> contact_field(contacts.begin(), contacts.end());
    for (int c : contacts) mean_contacts += c;
    mean_contacts /= double(contacts.size());
    const scene::BedSummary summary = scene::summarize_bed(engine.particles(), bed.domain);

    io::write_vtk_particles((out / "particles_settled.vtk").string(), engine.particles(), io::VtkEncoding::Binary,
                            {io::integer_field("contacts", contact_field)});
    io::ParticleStateFile state{bed.domain.lower, bed.domain.upper, engine.particles().position, engine.particles().radius};
    io::write_particle_state((out / "settled_state.xyzr").string(), state);
    io::Json json = io::Json::object({{"particles", (long long)store.size()},
                                      {"bed_height_m", summary.height},
                                      {"solid_fraction", summary.bulk_solid_fraction},
                                      {"voidage", summary.voidage},
                                      {"mean_contacts_per_particle", mean_contacts},
                                      {"settled", report.fast.settled && report.relax.settled},
                                      {"rms_speed_m_s", report.relax.rms_speed},
                                      {"steps", report.steps},
                                      {"dt_s", bed.dt},
                                      {"settle_gravity_factor", bed.gravity_factor},
                                      {"settle_restitution", bed.restitution},
                                      {"wall_seconds", wall}});
    io::write_json((out / "summary.json").string(), json);
    std::printf("%s\n", json.dump().c_str());
    std::printf("settle_bed: wrote %s/{summary.json, particles_settled.vtk, settled_state.xyzr}\n", out.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "settle_bed: %s\n", e.what());
    return 2;
  }
}
