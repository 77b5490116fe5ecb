// The paper's sound-wave study as stages (Khawaja et al. §3; SPEC §12.3, §14):
//   settle    particles on a lattice settled under gravity, gas off (bed_builder.hpp)
//   expand    the settled bed stretched vertically to the drag law's fluidized voidage (expand())
//   fluidize  gas on: the inlet superficial velocity ramped (eq. 14) to velocity_factor x U_mf and
//             held; free-slip side walls, Riemann-invariant outlet at the ambient pressure on top
//   lift      every particle raised by `lift` and released; by default the gas keeps its
//             conserved state (eps rho, eps rho u), SPEC §3.1's rule for moving particles:
//             rho = (eps rho)/eps drops by the factor eps in the gap left under the bed, and
//             that suction pulls the bed down. `LiftGas::keep_pressure` keeps p and u per cell
//             instead: then the lifted bed, still fluidized at 1.1 U_mf, floats and barely rings
//             (measured: P0 ~ 15 Pa, no oscillation; docs/sound-wave-bed.md).
//   record    width-averaged pressure and particle vertical velocity per cell row, every
//             `probe_every` steps, from the release on
// The Table 1 values are the defaults; `for_case` gives Table 2's cases 1–4 and the `quick`
// case: case 1's height and physics in a column one cell (0.45 mm) wide with periodic sides,
// 1/12 of case 1's particles, the voidage rebuilt every 10 steps (eps error ~1e-5,
// docs/coupling.md) and 20 ms recorded (two periods), so it runs in minutes. A shorter bed
// would be cheaper but is overdamped (eq. 3: tau ~ 1/omega^2 ~ h^2; at h = 11 mm tau omega < 1). Tested in tests/physics/sound_wave_pipeline_test.cpp.
#pragma once

#include <fluidbed/analysis/linear_wave_theory.hpp>
#include <fluidbed/analysis/probe_series.hpp>
#include <fluidbed/analysis/sound_wave_summary.hpp>
#include <fluidbed/coupling/minimum_fluidization.hpp>
#include <fluidbed/drag/beetstra.hpp>
#include <fluidbed/fluid/gas_solver.hpp>
#include <fluidbed/io/progress.hpp>
#include <fluidbed/scene/bed_builder.hpp>
#include <fluidbed/scene/bed_measures.hpp>
#include <fluidbed/scene/coupled_scene.hpp>
#include <fluidbed/scene/recipes.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fluidbed::scene {

struct SoundWaveRecipe : PaperDemRecipe {
  using gas_solver = fluid::GasSolver<>;
  using drag_law = drag::Beetstra;
  using voidage_scheme = voidage::ExactOverlap;
};

enum class LiftGas { keep_pressure, keep_conserved };

struct SoundWaveConfig {
  std::string case_name = "quick";
  Index particles = 8983;               // quick: 107,800 x 1/12
  Index cells_x = 1, cells_y = 208;     // interior gas cells (one across the depth)
  real cell_dx = 0.45e-3, cell_dy = 0.6e-3, depth = 1.25e-3;  // [m]
  bool periodic_x = true;               // quick: periodic sides; cases 1-4: walls
  real mean_diameter = 150e-6, diameter_half_width = 6.25e-6;  // [m]
  particles::Material material = particles::paper_material();
  real gas_density = 1.13;              // ambient rho_g [kg m^-3]; p_ambient = rho_g R T
  real temperature = 298.15;            // [K]
  real gas_constant = gas_constant_air; // [J kg^-1 K^-1]
  real viscosity = 1.8e-5;              // [Pa s]
  real minimum_fluidization_velocity = 0.0085;  // U_mf [m s^-1] (Table 1)
  real velocity_factor = 1.1;           // inlet target = velocity_factor x U_mf
  real ramp_time = 0.004;               // inlet ramp duration [s]
  real fluidize_time = 0.02;            // longest gas-on time before the lift [s]
  real steady_window = 1e-3;            // [s] the pressure drop is averaged over windows this long;
  real steady_tolerance = 0.01;         // fluidized once two consecutive window means after the ramp
                                        // differ by less than this fraction (0: always fluidize_time)
  real weight_tolerance = 0.05;         // ... and the mean carries at least (1 - this) x the bed's
                                        // buoyant weight per area (SPEC §11: fluidized means dp = W)
  real lift = 1.5e-3;                   // [m]
  LiftGas lift_gas = LiftGas::keep_conserved;  // what the gas keeps across the lift (see above)
  real record_time = 0.02;              // [s] after the release
  int voidage_every = 10;               // rebuild the voidage weights every k steps (every case; 1 moves
                                        // omega by < 0.05 % and costs 1.4x CPU, docs/performance.md)
  int drag_every = 10;                  // evaluate the drag law every k steps (and on voidage
                                        // updates); between, K_p is held (CoupledScene::Params):
                                        // quick case 25 % less wall time, omega -0.14 %, tau -0.29 %
                                        // against 1 (docs/performance.md)
  int probe_every = 20;                 // steps between probe samples
  real dt = 3.25e-7;                    // [s]
  std::uint64_t seed = 1;
  real settle_gravity_factor = 30.0, settle_restitution = 0.3;
  bool expand_to_fluidized = true;      // dilate the settled bed to the drag law's fluidized voidage (see expand)
  bool check_dt = true;                 // false: skip the set-up dt guards of the coupled scene
                                        // (contact/Rayleigh time, drag relaxation; experiments only)
  int threads = 1;                      // OpenMP chunks of the DEM force loops (0: all available)

  real ambient_pressure() const { return gas_density * gas_constant * temperature; }
  real inlet_velocity() const { return velocity_factor * minimum_fluidization_velocity; }
  Vec3 domain_upper() const { return Vec3(real(cells_x) * cell_dx, real(cells_y) * cell_dy, depth); }

  // Table 2 cases 1-4 (12 cells wide, walls) and the quick case.
  static SoundWaveConfig for_case(const std::string& name) {
    SoundWaveConfig c;
    c.case_name = name;
    const Index n[4] = {107800, 215320, 322480, 430360};
    const Index rows[4] = {208, 312, 416, 520};
    if (name == "quick") return c;
    for (int k = 0; k < 4; ++k)
      if (name == std::to_string(k + 1)) {
        c.particles = n[k];
        c.cells_y = rows[k];
        c.cells_x = 12;
        c.periodic_x = false;
        c.record_time = 0.03 + 0.02 * k;  // taller beds ring longer (tau grows ~h^2)
        return c;
      }
    throw InvalidParameter("case '" + name + "'", 0.0, "one of quick, 1, 2, 3, 4");
  }

  void validate() const {
    require_positive("particles", static_cast<double>(particles));
    require_in_range("cells_x", static_cast<double>(cells_x), 1, 4096);
    require_in_range("cells_y", static_cast<double>(cells_y), 4, 65536);
    require_positive("cell_dx", cell_dx);
    require_positive("cell_dy", cell_dy);
    require_positive("depth", depth);
    require_positive("mean_diameter", mean_diameter);
    require_in_range("diameter_half_width", diameter_half_width, 0.0, mean_diameter, false, true);
    if (2.0 * (mean_diameter + diameter_half_width) > std::min(real(cells_x) * cell_dx, depth))
      throw InvalidParameter("mean_diameter", mean_diameter, "below half the bed width and depth");
    material.validate("material");
    require_positive("gas_density", gas_density);
    require_positive("temperature", temperature);
    require_positive("gas_constant", gas_constant);
    require_positive("viscosity", viscosity);
    require_positive("minimum_fluidization_velocity", minimum_fluidization_velocity);
    require_in_range("velocity_factor", velocity_factor, 0.0, 100.0);
    require_positive("ramp_time", ramp_time);
    require_in_range("fluidize_time", fluidize_time, ramp_time, 100.0);
    require_positive("steady_window", steady_window);
    require_in_range("steady_tolerance", steady_tolerance, 0.0, 1.0);
    require_in_range("weight_tolerance", weight_tolerance, 0.0, 1.0);
    require_in_range("lift", lift, 0.0, 0.5 * real(cells_y) * cell_dy);
    require_positive("record_time", record_time);
    require_in_range("probe_every", probe_every, 1, 1000000);
    require_positive("dt", dt);
    require_in_range("settle_gravity_factor", settle_gravity_factor, 1.0, 1000.0);
    require_in_range("settle_restitution", settle_restitution, 0.0, 1.0, true, false);
    require_in_range("threads", threads, 0, 4096);
    require_in_range("voidage_every", voidage_every, 1, 1000);
    require_in_range("drag_every", drag_every, 1, 1000);
  }
};

// Width-averaged probes per cell row: pressure [Pa] and particle vertical velocity [m/s]
// (mean over the particles whose centre lies in the row; NaN for an empty row).
struct SoundWaveProbes {
  std::vector<real> time;     // since the release [s]
  std::vector<real> height;   // row centres above the bottom [m]
  std::vector<std::vector<real>> pressure, particle_velocity;  // [sample][row]
};

// The probes of the rows inside the bed (centre below the fluidized height) as fit inputs.
inline void bed_probe_series(const SoundWaveProbes& probes, real bed_height, analysis::ProbeSeries& pressure,
                       analysis::ProbeSeries& velocity) {
  std::vector<Index> p_rows, u_rows;
  for (std::size_t j = 0; j < probes.height.size(); ++j) {
    if (probes.height[j] >= bed_height) continue;
    p_rows.push_back(static_cast<Index>(j));
    bool finite = true;
    for (const auto& sample : probes.particle_velocity) finite = finite && std::isfinite(sample[j]);
    if (finite) u_rows.push_back(static_cast<Index>(j));
  }
  auto fill = [&](analysis::ProbeSeries& s, const std::vector<Index>& rows, const auto& data) {
    s.time = probes.time;
    s.height.clear();
    for (Index j : rows) s.height.push_back(probes.height[static_cast<std::size_t>(j)]);
    s.value.resize(static_cast<Index>(probes.time.size()), static_cast<Index>(rows.size()));
    for (std::size_t i = 0; i < probes.time.size(); ++i)
      for (std::size_t k = 0; k < rows.size(); ++k) s.value(static_cast<Index>(i), static_cast<Index>(k)) = data[i][static_cast<std::size_t>(rows[k])];
  };
  fill(pressure, p_rows, probes.pressure);
  fill(velocity, u_rows, probes.particle_velocity);
}

// The analysis inputs (eq. 2, eq. 3) of a bed of this configuration at the given voidage.
inline analysis::BedProperties bed_properties(const SoundWaveConfig& config, real voidage) {
  analysis::BedProperties props;
  props.voidage = voidage;
  props.minimum_fluidization_velocity = config.minimum_fluidization_velocity;
  props.gas.gas_density = config.gas_density;
  props.gas.gas_temperature = config.temperature;
  props.gas.solid_density = config.material.density;
  props.gas.gas_constant = config.gas_constant;
  return props;
}

// Linear theory's quarter-wave mode (analysis/linear_wave_theory.hpp, SPEC §12.3) of a bed of
// this configuration at the given voidage and height [m]: the drag coefficient is the recipe's
// law at the superficial Reynolds number of the inlet velocity, beta = (mu/d^2) 18 eps (1-eps) F.
template <class DragLaw = typename SoundWaveRecipe::drag_law>
analysis::LinearBedModel::Mode linear_theory_mode(const SoundWaveConfig& config, real voidage, real height) {
  require_positive("height", height);
  analysis::LinearBedModel::Params p;
  p.voidage = voidage;
  p.gas_density = config.gas_density;
  p.gas_temperature = config.temperature;
  p.gas_constant = config.gas_constant;
  p.particle_density = config.material.density;
  const real d = config.mean_diameter;
  const real reynolds = config.gas_density * d * config.inlet_velocity() / config.viscosity;
  p.drag_coefficient = config.viscosity / (d * d) * DragLaw{}.dimensionless_beta(voidage, reynolds);
  return analysis::LinearBedModel(p).mode(pi / (2.0 * height));
}

template <class Recipe = SoundWaveRecipe>
class SoundWaveBed {
 public:
  using Scene = CoupledScene<Recipe>;

  explicit SoundWaveBed(const SoundWaveConfig& config) : config_((config.validate(), config)) {
    domain_.lower = Vec3::Zero();
    domain_.upper = config_.domain_upper();
    domain_.periodic = {config_.periodic_x, false, false};
    grid_.cells = {config_.cells_x, config_.cells_y, 1};
    grid_.spacing = Vec3(config_.cell_dx, config_.cell_dy, config_.depth);
    grid_.periodic = {config_.periodic_x, false, false};
  }

  // Stage 1: a settled bed (DEM only). Returns the particles at rest.
  particles::ParticleStore settle(io::Progress& progress, BedBuildReport* report = nullptr) const {
    BedBuildParams bed;
    bed.domain = domain_;
    bed.count = config_.particles;
    bed.mean_diameter = config_.mean_diameter;
    bed.diameter_half_width = config_.diameter_half_width;
    bed.material = config_.material;
    bed.seed = config_.seed;
    bed.dt = config_.dt;
    bed.gravity_factor = config_.settle_gravity_factor;
    bed.restitution = config_.settle_restitution;
    bed.threads = config_.threads;
    return build_settled_bed<Recipe>(bed, progress, report);
  }

  // Stage 1b: the settled bed dilated vertically about the floor to the voidage at which the
  // recipe's drag law carries the bed at the inlet velocity (coupling::fluidized_voidage; SPEC
  // §11: Beetstra at 1.1 U_mf gives 0.430): y -> y0 + s (y - y0), s = (1 - eps_settled)/(1 - eps_f),
  // with eps_settled the bulk voidage (bed_measures.hpp). Why: a settled packing (eps ~0.37 here)
  // is denser than the fluidized bed, and at 1.1 U_mf it expands only at the drag-limited rate of
  // a few mm/s (measured: 2.9 mm/s at the top of the quick bed after 20 ms, dp = 1.43 W), so
  // reaching the fluidized state from it takes ~1 s of gas time. A vertical dilation only opens
  // gaps (no pair comes closer), keeps the packing's lateral structure, and the gas ramp then
  // finds a bed it carries; the fluidize stage checks dp = W. No dilation when the settled bed is
  // already at least as loose, or with expand_to_fluidized = false.
  struct Expansion {
    real settled_voidage = 0.0;  // [-] bulk voidage of the settled bed
    real target_voidage = 0.0;   // [-] fluidized voidage at the inlet velocity
    real dilation = 1.0;         // [-] the vertical stretch s applied
  };
  particles::ParticleStore expand(particles::ParticleStore bed, Expansion* report = nullptr) const {
    Expansion e;
    e.settled_voidage = summarize_bed(bed, domain_).voidage;
    e.target_voidage = e.settled_voidage;
    if (config_.expand_to_fluidized && config_.inlet_velocity() > 0.0) {
      coupling::FluidizationCase fc;
      fc.gas_density = config_.gas_density;
      fc.viscosity = config_.viscosity;
      fc.particle_density = config_.material.density;
      fc.diameter = config_.mean_diameter;
      e.target_voidage = coupling::fluidized_voidage(typename Recipe::drag_law{}, config_.inlet_velocity(), fc);
    }
    if (e.target_voidage > e.settled_voidage) e.dilation = (1.0 - e.settled_voidage) / (1.0 - e.target_voidage);
    const real floor = domain_.lower[1];
    for (Index i = 0; i < bed.size(); ++i) {
      bed.position(1, i) = floor + e.dilation * (bed.position(1, i) - floor);
      if (bed.position(1, i) + bed.radius(i) > domain_.upper[1])
        throw InvalidParameter("particles", static_cast<double>(bed.size()),
                               "few enough that the bed expanded to eps " + std::to_string(e.target_voidage) +
                                   " fits the domain height (raise cells_y)");
    }
    if (report) *report = e;
    return bed;
  }

  // The coupled scene on a settled bed, gas in hydrostatic balance at the ambient pressure on top.
  std::unique_ptr<Scene> make_scene(const particles::ParticleStore& store, real inlet_initial = 0.0) const {
    particles::MaterialTable table;
    table.add(config_.material);
    typename Scene::Params params;
    params.dem.dt = config_.dt;
    params.dem.threads = config_.threads;
    params.dem.dt_guard.enabled = config_.check_dt;
    params.drag_dt_guard.enabled = config_.check_dt;
    params.voidage_every = config_.voidage_every;
    params.drag_every = config_.drag_every;
    params.gas.eos.temperature = config_.temperature;
    params.gas.eos.gas_constant = config_.gas_constant;
    params.gas.viscosity.viscosity = config_.viscosity;
    params.viscosity = config_.viscosity;
    fluid::Boundaries bc;
    if (config_.periodic_x)
      bc.set_axis(0, fluid::Periodic{});
    else
      bc.set_axis(0, fluid::FreeSlipWall{});
    fluid::MassFlowInlet::Params inlet;
    inlet.target_superficial_velocity = config_.inlet_velocity();
    inlet.ramp_rate = config_.inlet_velocity() / config_.ramp_time;
    inlet.initial_superficial_velocity = inlet_initial;
    bc.set(fluid::Face::y_lower, fluid::MassFlowInlet(inlet));
    fluid::RiemannOutlet::Params outlet;
    outlet.ambient_pressure = config_.ambient_pressure();
    // The steady outflow leaves at the inlet's superficial velocity (eps = 1 in the freeboard);
    // with u_inf = 0 the outlet would sit rho a U (~3 Pa) above ambient.
    outlet.far_field_velocity = config_.inlet_velocity();
    bc.set(fluid::Face::y_upper, fluid::RiemannOutlet(outlet));
    auto scene = std::make_unique<Scene>(store, table, domain_, grid_, bc, params);
    scene->gas().set_hydrostatic(config_.ambient_pressure(), Vec3(0.0, domain_.upper[1], 0.0));
    return scene;
  }

  // Stage 2: gas on, the inlet ramped (eq. 14) and held, until the bed is fluidized: the means of
  // the pressure drop over two consecutive `steady_window`s after the ramp differ by less than
  // steady_tolerance (relative) and carry the bed's weight within weight_tolerance, or
  // fluidize_time has passed. A bed packed denser than the fluidized voidage carries its weight
  // (dp > W) but expands at the drag-limited rate of mm/s, far slower than any affordable run:
  // `mean_velocity_y` reports it. Returns what was reached.
  struct FluidizeResult {
    real time = 0.0;            // [s] gas-on time used
    real pressure_drop = 0.0;   // [Pa] mean over the last window
    real weight_ratio = 0.0;    // [-] pressure_drop / bed_weight_per_area
    real last_change = 0.0;     // [-] relative change between the last two windows
    real mean_velocity_y = 0.0; // [m s^-1] mass-weighted mean particle vertical velocity at the end
    bool steady = false;
  };
  FluidizeResult fluidize(Scene& scene, io::Progress& progress) const {
    progress.start_stage("fluidize", config_.fluidize_time);
    progress.set_stage_sim_start(0.0);
    const long long steps = static_cast<long long>(std::llround(config_.fluidize_time / config_.dt));
    const long long window = std::max<long long>(1, std::llround(config_.steady_window / config_.dt));
    const long long ramp_steps = static_cast<long long>(std::ceil(config_.ramp_time / config_.dt));
    FluidizeResult out;
    const real weight = bed_weight_per_area(scene.particles());
    real sum = 0.0, previous = std::nan("");
    long long s = 0;
    for (; s < steps; ++s) {
      scene.step();
      sum += pressure_drop(scene);
      if ((s + 1) % window == 0) {
        const real mean = sum / real(window);
        sum = 0.0;
        out.pressure_drop = mean;
        out.weight_ratio = mean / weight;
        if (s + 1 > ramp_steps + window && std::isfinite(previous)) {
          out.last_change = std::abs(mean - previous) / std::max(std::abs(mean), std::abs(previous));
          if (config_.steady_tolerance > 0.0 && out.last_change < config_.steady_tolerance &&
              out.weight_ratio >= 1.0 - config_.weight_tolerance) {
            out.steady = true;
            ++s;
            break;
          }
        }
        if (s + 1 > ramp_steps) previous = mean;
      }
      if (s % 200 == 0) progress.update(real(s + 1) * config_.dt, 200, "bottom pressure drop " + std::to_string(pressure_drop(scene)) + " Pa");
    }
    out.time = real(s) * config_.dt;
    out.mean_velocity_y = mean_velocity_y(scene.particles());
    return out;
  }
  // Mass-weighted mean vertical particle velocity [m s^-1] (zero for a bed at rest).
  static real mean_velocity_y(const particles::ParticleStore& p) {
    real momentum = 0.0, mass = 0.0;
    for (Index i = 0; i < p.size(); ++i) {
      momentum += p.mass(i) * p.velocity(1, i);
      mass += p.mass(i);
    }
    return mass > 0.0 ? momentum / mass : 0.0;
  }

  // Stage 3: raise every particle by `lift`; the gas keeps its pressure and velocity per cell
  // (or its conserved state, see LiftGas). Its AB3 history restarts: the rates of the old state
  // do not belong to the new one.
  void lift(Scene& scene) const {
    auto& p = scene.particles();
    for (Index i = 0; i < p.size(); ++i)
      if (p.position(1, i) + config_.lift + p.radius(i) > domain_.upper[1])
        throw InvalidParameter("lift", config_.lift, "small enough that the lifted bed stays in the domain");
    ArrayX density;
    Matrix3X velocity;
    scene.gas().fill_density(density);
    scene.gas().fill_velocity(velocity);
    p.position.row(1).array() += config_.lift;
    scene.dem().invalidate_lists();
    scene.update_voidage();
    if (config_.lift_gas == LiftGas::keep_pressure) {
      scene.gas().set_primitive(density, velocity);
      scene.gas().reset_history();
    }
  }

  // Stage 4: record for record_time after the release.
  SoundWaveProbes record(Scene& scene, io::Progress& progress, const std::function<void(const Scene&, long long)>& each_step = {}) const {
    SoundWaveProbes probes;
    for (Index j = 0; j < grid_.cells[1]; ++j) probes.height.push_back((real(j) + 0.5) * grid_.spacing[1]);
    const long long steps = static_cast<long long>(std::llround(config_.record_time / config_.dt));
    progress.start_stage("record", config_.record_time);
    progress.set_stage_sim_start(0.0);
    for (long long s = 0; s <= steps; ++s) {
      if (s % config_.probe_every == 0) sample(scene, real(s) * config_.dt, probes);
      if (each_step) each_step(scene, s);
      if (s == steps) break;
      scene.step();
      if (s % 200 == 0) progress.update(real(s) * config_.dt, 200);
    }
    return probes;
  }

  // Inlet-face minus outlet-face mean pressure [Pa] (of the last gas-rate evaluation): the bed's
  // pressure drop plus the freeboard's small hydrostatic head.
  real pressure_drop(const Scene& scene) const {
    return scene.gas().boundary_pressure(fluid::Face::y_lower).mean() -
           scene.gas().boundary_pressure(fluid::Face::y_upper).mean();
  }
  // The bed's weight per unit cross-section less buoyancy [Pa], the fluidized pressure drop (SPEC §11).
  real bed_weight_per_area(const particles::ParticleStore& p) const {
    real mass = p.mass.sum();
    return mass * standard_gravity * (1.0 - config_.gas_density / config_.material.density) /
           (domain_.length()[0] * domain_.length()[2]);
  }

  const SoundWaveConfig& config() const { return config_; }
  const search::Domain& domain() const { return domain_; }
  const fluid::Grid& grid() const { return grid_; }

 private:
  real row_pressure(const Scene& scene, Index j) const {
    real sum = 0.0;
    for (Index i = 0; i < grid_.cells[0]; ++i) sum += scene.gas().pressure(grid_.linear(i, j, 0));
    return sum / real(grid_.cells[0]);
  }
  void sample(const Scene& scene, real t, SoundWaveProbes& probes) const {
    const Index rows = grid_.cells[1];
    std::vector<real> pressure(static_cast<std::size_t>(rows)), velocity(static_cast<std::size_t>(rows), 0.0);
    std::vector<Index> count(static_cast<std::size_t>(rows), 0);
    for (Index j = 0; j < rows; ++j) pressure[static_cast<std::size_t>(j)] = row_pressure(scene, j);
    const auto& p = scene.particles();
    for (Index i = 0; i < p.size(); ++i) {
      const Index j = grid_.axis_cell(1, p.position(1, i));
      if (j < 0 || j >= rows) continue;
      velocity[static_cast<std::size_t>(j)] += p.velocity(1, i);
      ++count[static_cast<std::size_t>(j)];
    }
    for (Index j = 0; j < rows; ++j)
      velocity[static_cast<std::size_t>(j)] =
          count[static_cast<std::size_t>(j)] > 0 ? velocity[static_cast<std::size_t>(j)] / real(count[static_cast<std::size_t>(j)])
                                                 : std::nan("");
    probes.time.push_back(t);
    probes.pressure.push_back(std::move(pressure));
    probes.particle_velocity.push_back(std::move(velocity));
  }

  SoundWaveConfig config_;
  search::Domain domain_;
  fluid::Grid grid_;
};

}  // namespace fluidbed::scene
