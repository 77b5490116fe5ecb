// Seeded fuzzing of bad input. (1) io::Options fed thousands of malformed command lines: it
// never crashes or hangs; it either succeeds with every value in its declared range and equal to
// the last occurrence on the line, or throws OptionError naming the offending option/argument.
// (2) The scene set-up parameter structs fed random values (NaN, +-Inf, 0, -0, negative, huge,
// tiny, denormal, typical): validate() accepts exactly the sets that satisfy the ranges written
// in the headers' comments (re-stated here as independent predicates), and otherwise throws
// InvalidParameter naming one of the fields that break them.
#include <fluidbed/fluid/gas_solver.hpp>
#include <fluidbed/io/options.hpp>
#include <fluidbed/scene/bed_builder.hpp>
#include <fluidbed/scene/coupled_scene.hpp>
#include <fluidbed/scene/sound_wave_bed.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace fluidbed;

namespace {

using Rng = std::mt19937_64;

template <class T>
const T& pick(Rng& rng, const std::vector<T>& pool) {
  return pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
}

// ---- (1) command lines ----------------------------------------------------------------------

struct RealSpec {
  std::string name;
  double lo, hi;
};
struct IntSpec {
  std::string name;
  long long lo, hi;
};

const std::vector<RealSpec> real_specs = {{"dt", 1e-12, 1e-3}, {"friction", 0.0, 10.0}, {"poisson-ratio", -0.99, 0.49},
                                          {"shift", -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
const std::vector<IntSpec> int_specs = {{"threads", 1, 256}, {"seed", 0, std::numeric_limits<long long>::max()},
                                        {"particles", 0, 10000000}};
const std::vector<std::string> case_choices = {"quick", "1", "2"};

io::Options make_options() {
  io::Options opt("fuzz", "options under fuzzing");
  for (const auto& s : real_specs) opt.add_real(s.name, s.lo > 0 ? s.lo : 0.0, "-", "a real", s.lo, s.hi);
  for (const auto& s : int_specs) opt.add_int(s.name, s.lo, "an integer", s.lo, s.hi);
  opt.add_string("case", "quick", "a choice", case_choices);
  opt.add_string("out", "out", "free text");
  opt.add_flag("quiet", "a flag");
  return opt;
}

std::vector<std::string> value_pool() {
  std::vector<std::string> v = {"", "1e", "e5", "nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999", "-1e999",
                                "1e-400", "4.9e-324", "0", "-0", "+0", "1", "-1", "2", "300", "0.5", "-0.5", "1e-7",
                                "3.25e-7", "0.49", "0.4900001", "-0.99", "-0.991", "10", "10.0000001", "1.5",
                                "0x10", "0x1p-3", " 5", "5 ", "5x", "1,5", "1e-7x", "--", "-", "=", "==",
                                "9223372036854775807", "9223372036854775808", "-9223372036854775809", "quick", "2",
                                "QUICK", "\xc3\xa9", "\xff\xfe\x01", "\x7f", "1\n", "\t1", "٣"};
  v.push_back(std::string(5000, '9'));
  v.push_back("0." + std::string(5000, '0') + "1");
  v.push_back(std::string(3000, 'a'));
  return v;
}

std::vector<std::string> name_pool() {
  std::vector<std::string> n = {"case", "out", "quiet", "help-me", "unknown", "", "-", "DT", "dt ", "x", "\xc3\xa9",
                                std::string(2000, 'n')};
  for (const auto& s : real_specs) n.push_back(s.name);
  for (const auto& s : int_specs) n.push_back(s.name);
  return n;
}

// One random argument: "--name", "--name=value", a bare value, or a junk token.
std::vector<std::string> random_command_line(Rng& rng, const std::vector<std::string>& names,
                                             const std::vector<std::string>& values) {
  std::vector<std::string> args;
  const int count = std::uniform_int_distribution<int>(0, 7)(rng);
  for (int k = 0; k < count; ++k) {
    const int shape = std::uniform_int_distribution<int>(0, 9)(rng);
    if (shape <= 3) {
      args.push_back("--" + pick(rng, names));
      if (std::uniform_int_distribution<int>(0, 4)(rng) > 0) args.push_back(pick(rng, values));
    } else if (shape <= 7) {
      args.push_back("--" + pick(rng, names) + "=" + pick(rng, values));
    } else {
      args.push_back(pick(rng, values));
    }
  }
  return args;
}

// The value the parser should hold for `name` after a successful parse: the text after the last
// "--name=" or after the last "--name" (the next argument), else nothing.
bool last_value(const std::vector<std::string>& args, const std::string& name, std::string& value) {
  bool found = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--" + name && i + 1 < args.size()) {
      value = args[++i];
      found = true;
    } else if (args[i].rfind("--" + name + "=", 0) == 0) {
      value = args[i].substr(name.size() + 3);
      found = true;
    } else if (args[i].rfind("--", 0) == 0 && args[i].find('=') == std::string::npos && args[i] != "--quiet" &&
               i + 1 < args.size()) {
      ++i;  // another option's value
    }
  }
  return found;
}

}  // namespace

TEST_CASE("Options survive thousands of malformed command lines", "[io][fuzz]") {
  Rng rng(20260613);
  const auto names = name_pool();
  const auto values = value_pool();
  int accepted = 0, rejected = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const std::vector<std::string> args = random_command_line(rng, names, values);
    std::vector<const char*> argv = {"fuzz"};
    for (const auto& a : args) argv.push_back(a.c_str());
    io::Options opt = make_options();
    std::string line;
    for (const auto& a : args) line += " [" + a.substr(0, 40) + "]";
    INFO("command line:" << line);
    bool parsed = false;
    try {
      parsed = opt.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const io::OptionError& e) {
      // The message names the option (--name) or quotes the stray argument.
      const std::string what = e.what();
      bool named = false;
      for (const auto& a : args) {
        const std::string option = a.rfind("--", 0) == 0 ? a.substr(0, a.find('=')) : a;
        named = named || what.find("'" + option + "'") != std::string::npos;
      }
      INFO("message: " << what.substr(0, 200));
      CHECK(named);
      ++rejected;
      continue;
    }
    // Anything but OptionError (logic_error, bad_alloc...) escapes and fails the case.
    if (!parsed) continue;  // --help seen
    ++accepted;
    for (const auto& s : real_specs) {
      const double v = opt.real(s.name);
      REQUIRE(std::isfinite(v));
      REQUIRE(v >= s.lo);
      REQUIRE(v <= s.hi);
      std::string text;
      if (last_value(args, s.name, text)) REQUIRE(v == std::strtod(text.c_str(), nullptr));
    }
    for (const auto& s : int_specs) {
      const long long v = opt.integer(s.name);
      REQUIRE(v >= s.lo);
      REQUIRE(v <= s.hi);
      std::string text;
      if (last_value(args, s.name, text)) REQUIRE(v == std::strtoll(text.c_str(), nullptr, 10));
    }
    REQUIRE(std::find(case_choices.begin(), case_choices.end(), opt.string("case")) != case_choices.end());
  }
  // The generator reaches both outcomes often (a fuzz that only ever fails to parse tests little).
  CHECK(accepted > 300);
  CHECK(rejected > 3000);
}

// ---- (2) parameter structs ------------------------------------------------------------------

namespace {

// A field of a parameter struct: how to set it from a double and the range its header documents
// (evaluated on the whole struct, for cross-field limits). `name` is what InvalidParameter says.
struct Field {
  std::string name;
  std::function<void(double)> set;
  std::function<bool()> valid;
  bool integer = false;
};

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }
bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

double random_real(Rng& rng, double typical) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  static const std::vector<double> specials = {nan, -nan, inf, -inf, 0.0, -0.0, 1e300, -1e300, 1e-300, 4.9e-324,
                                               -1.0, 1.0, 0.5, 1000.0, 1e-9};
  const int shape = std::uniform_int_distribution<int>(0, 3)(rng);
  if (shape == 0) return pick(rng, specials);
  // Near the typical value, either sign, over several decades.
  const double scale = std::pow(10.0, std::uniform_real_distribution<double>(-3.0, 3.0)(rng));
  return (shape == 1 ? -1.0 : 1.0) * typical * (shape == 3 ? std::uniform_real_distribution<double>(0.5, 1.5)(rng) : scale);
}
double random_integer(Rng& rng, double typical) {
  static const std::vector<double> specials = {-1e9, -1, 0, 1, 2, 3, 4, 999, 1000, 1001, 4096, 4097, 65536, 65537, 1e6, 1e7};
  if (std::uniform_int_distribution<int>(0, 1)(rng) == 0) return pick(rng, specials);
  return std::round(typical * std::pow(10.0, std::uniform_real_distribution<double>(-2.0, 2.0)(rng)));
}

// Perturbs 1-3 fields of a fresh struct (made valid by `reset`) per trial and checks the oracle.
void fuzz_struct(const std::string& what, Rng& rng, int trials, const std::function<void()>& reset,
                 const std::vector<Field>& fields, const std::vector<double>& typical,
                 const std::function<void()>& validate) {
  REQUIRE(fields.size() == typical.size());
  int accepted = 0, rejected = 0;
  for (int trial = 0; trial < trials; ++trial) {
    reset();
    REQUIRE_NOTHROW(validate());  // the defaults are valid
    std::string changes;
    const int count = std::uniform_int_distribution<int>(1, 3)(rng);
    for (int k = 0; k < count; ++k) {
      const std::size_t f = std::uniform_int_distribution<std::size_t>(0, fields.size() - 1)(rng);
      const double v = fields[f].integer ? random_integer(rng, typical[f]) : random_real(rng, typical[f]);
      fields[f].set(v);
      std::ostringstream text;
      text.precision(6);
      text << " " << fields[f].name << "=" << v;
      changes += text.str();
    }
    std::set<std::string> broken;
    for (const auto& field : fields)
      if (!field.valid()) broken.insert(field.name);
    INFO(what << ":" << changes);
    try {
      validate();
      INFO("accepted although these break their documented range:" << [&] {
        std::string s;
        for (const auto& b : broken) s += " " + b;
        return s;
      }());
      CHECK(broken.empty());
      ++accepted;
    } catch (const InvalidParameter& e) {
      INFO("rejected: " << e.what());
      CHECK(broken.count(e.parameter()) == 1);
      ++rejected;
    }
  }
  CHECK(accepted > trials / 20);
  CHECK(rejected > trials / 5);
}

std::vector<Field> material_fields(particles::Material& m, const std::string& prefix) {
  return {{prefix + ".density", [&m](double v) { m.density = v; }, [&m] { return finite_positive(m.density); }},
          {prefix + ".young_modulus", [&m](double v) { m.young_modulus = v; }, [&m] { return finite_positive(m.young_modulus); }},
          {prefix + ".poisson_ratio", [&m](double v) { m.poisson_ratio = v; },
           [&m] { return std::isfinite(m.poisson_ratio) && m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5; }},
          {prefix + ".restitution", [&m](double v) { m.restitution = v; },
           [&m] { return std::isfinite(m.restitution) && m.restitution > 0.0 && m.restitution <= 1.0; }},
          {prefix + ".friction", [&m](double v) { m.friction = v; }, [&m] { return finite_non_negative(m.friction); }}};
}
const std::vector<double> material_typical = {1000.0, 1.2e8, 0.3, 0.9, 0.1};

}  // namespace

TEST_CASE("Material validate accepts exactly its documented ranges under fuzzing", "[io][fuzz]") {
  Rng rng(1);
  particles::Material m;
  fuzz_struct("Material", rng, 3000, [&] { m = particles::Material{}; }, material_fields(m, "material"), material_typical,
              [&] { m.validate("material"); });
}

TEST_CASE("DemEngine Params validate accepts exactly its documented ranges under fuzzing", "[io][fuzz]") {
  using Params = scene::DemEngine<scene::PaperDemRecipe>::Params;
  Rng rng(2);
  Params p;
  std::vector<Field> fields = {
      {"dt", [&](double v) { p.dt = v; }, [&] { return finite_positive(p.dt); }},
      {"skin", [&](double v) { p.skin = v; }, [&] { return finite_non_negative(p.skin); }},
      {"max_speed", [&](double v) { p.max_speed = v; }, [&] { return finite_positive(p.max_speed); }},
      {"sort_every_rebuilds", [&](double v) { p.sort_every_rebuilds = int(std::clamp(v, -1e9, 1e9)); },
       [&] { return p.sort_every_rebuilds >= 0; }, true},
      {"check_every_steps", [&](double v) { p.check_every_steps = int(std::clamp(v, -1e9, 1e9)); },
       [&] { return p.check_every_steps >= 0; }, true},
      {"threads", [&](double v) { p.threads = int(std::clamp(v, -1e9, 1e9)); }, [&] { return p.threads >= 0; }, true},
      {"prefetch_ahead", [&](double v) { p.prefetch_ahead = Index(std::clamp(v, -1e15, 1e15)); },
       [&] { return p.prefetch_ahead >= -1; }, true},
      {"dt_guard.max_rayleigh_fraction", [&](double v) { p.dt_guard.max_rayleigh_fraction = v; },
       [&] { return std::isfinite(p.dt_guard.max_rayleigh_fraction) && p.dt_guard.max_rayleigh_fraction > 0.0 &&
                    p.dt_guard.max_rayleigh_fraction <= 1.0; }},
      {"dt_guard.impact_speed", [&](double v) { p.dt_guard.impact_speed = v; },
       [&] { return finite_positive(p.dt_guard.impact_speed); }},
      {"dt_guard.min_steps_per_contact", [&](double v) { p.dt_guard.min_steps_per_contact = v; },
       [&] { return finite_positive(p.dt_guard.min_steps_per_contact); }}};
  for (int a = 0; a < 3; ++a)
    fields.push_back({"gravity", [&p, a](double v) { p.gravity[a] = v; }, [&p] { return p.gravity.allFinite(); }});
  fuzz_struct("DemEngine::Params", rng, 4000, [&] { p = Params{}; }, fields,
              {3.25e-7, 3e-6, 50.0, 10, 200, 2, -1, 0.3, 0.5, 10.0, 9.81, 9.81, 9.81}, [&] { p.validate(); });
}

TEST_CASE("GasSolver and CoupledScene Params validate accept exactly their documented ranges under fuzzing",
          "[io][fuzz]") {
  using Scene = scene::CoupledScene<scene::SoundWaveRecipe>;
  Rng rng(3);
  Scene::Params p;
  std::vector<Field> fields = {
      {"eos.temperature", [&](double v) { p.gas.eos.temperature = v; }, [&] { return finite_positive(p.gas.eos.temperature); }},
      {"eos.gas_constant", [&](double v) { p.gas.eos.gas_constant = v; }, [&] { return finite_positive(p.gas.eos.gas_constant); }},
      {"substeps", [&](double v) { p.gas.substeps = int(std::clamp(v, -1e9, 1e9)); },
       [&] { return within(p.gas.substeps, 1, 1000); }, true},
      {"viscosity", [&](double v) { p.viscosity = v; }, [&] { return finite_positive(p.viscosity); }},
      {"voidage_every", [&](double v) { p.voidage_every = int(std::clamp(v, -1e9, 1e9)); },
       [&] { return within(p.voidage_every, 1, 1000); }, true},
      {"drag_every", [&](double v) { p.drag_every = int(std::clamp(v, -1e9, 1e9)); },
       [&] { return within(p.drag_every, 1, 1000); }, true},
      {"gas_substeps", [&](double v) { p.gas_substeps = int(std::clamp(v, -1e9, 1e9)); },
       [&] { return within(p.gas_substeps, 0, 1000); }, true},
      {"gas_cfl_fraction", [&](double v) { p.gas_cfl_fraction = v; },
       [&] { return std::isfinite(p.gas_cfl_fraction) && p.gas_cfl_fraction > 0.0 && p.gas_cfl_fraction <= 1.0; }},
      {"gas_speed_margin", [&](double v) { p.gas_speed_margin = v; }, [&] { return within(p.gas_speed_margin, 1.0, 100.0); }},
      {"voidage floor", [&](double v) { p.voidage.floor = v; },
       [&] { return std::isfinite(p.voidage.floor) && p.voidage.floor > 0.0 && p.voidage.floor < 1.0; }},
      {"dt", [&](double v) { p.dem.dt = v; }, [&] { return finite_positive(p.dem.dt); }}};
  for (int a = 0; a < 3; ++a)
    fields.push_back({std::string("gravity.") + "xyz"[a], [&p, a](double v) { p.gas.gravity[a] = v; },
                      [&p, a] { return std::isfinite(p.gas.gravity[a]); }});
  // The gas viscosity shares the coupled one's name "viscosity" in messages (see the report).
  fields.push_back({"viscosity", [&](double v) { p.gas.viscosity.viscosity = v; },
                    [&] { return finite_positive(p.gas.viscosity.viscosity); }});
  fuzz_struct("CoupledScene::Params", rng, 4000, [&] { p = Scene::Params{}; }, fields,
              {298.0, 287.0, 1, 1.8e-5, 1, 10, 0, 0.9, 1.6, 0.25, 3.25e-7, 9.81, 9.81, 9.81, 1.8e-5}, [&] { p.validate(); });
}

TEST_CASE("SoundWaveConfig validate accepts exactly its documented ranges under fuzzing", "[io][fuzz]") {
  Rng rng(4);
  scene::SoundWaveConfig c;
  std::vector<Field> fields = {
      {"particles", [&](double v) { c.particles = Index(std::clamp(v, -1e12, 1e12)); }, [&] { return c.particles > 0; }, true},
      {"cells_x", [&](double v) { c.cells_x = Index(std::clamp(v, -1e12, 1e12)); }, [&] { return within(c.cells_x, 1, 4096); }, true},
      {"cells_y", [&](double v) { c.cells_y = Index(std::clamp(v, -1e12, 1e12)); }, [&] { return within(c.cells_y, 4, 65536); }, true},
      {"cell_dx", [&](double v) { c.cell_dx = v; }, [&] { return finite_positive(c.cell_dx); }},
      {"cell_dy", [&](double v) { c.cell_dy = v; }, [&] { return finite_positive(c.cell_dy); }},
      {"depth", [&](double v) { c.depth = v; }, [&] { return finite_positive(c.depth); }},
      {"mean_diameter", [&](double v) { c.mean_diameter = v; },
       [&] {
         // Positive, and 2 (d + hw) fits the bed width and depth (only checked once both are sane).
         if (!finite_positive(c.mean_diameter)) return false;
         if (!(finite_positive(c.cell_dx) && finite_positive(c.depth) && c.cells_x >= 1)) return true;
         if (!within(c.diameter_half_width, 0.0, c.mean_diameter) || c.diameter_half_width == c.mean_diameter) return true;
         return 2.0 * (c.mean_diameter + c.diameter_half_width) <= std::min(double(c.cells_x) * c.cell_dx, c.depth);
       }},
      {"diameter_half_width", [&](double v) { c.diameter_half_width = v; },
       [&] { return !finite_positive(c.mean_diameter) || (within(c.diameter_half_width, 0.0, c.mean_diameter) &&
                                                          c.diameter_half_width < c.mean_diameter); }},
      {"gas_density", [&](double v) { c.gas_density = v; }, [&] { return finite_positive(c.gas_density); }},
      {"temperature", [&](double v) { c.temperature = v; }, [&] { return finite_positive(c.temperature); }},
      {"gas_constant", [&](double v) { c.gas_constant = v; }, [&] { return finite_positive(c.gas_constant); }},
      {"viscosity", [&](double v) { c.viscosity = v; }, [&] { return finite_positive(c.viscosity); }},
      {"minimum_fluidization_velocity", [&](double v) { c.minimum_fluidization_velocity = v; },
       [&] { return finite_positive(c.minimum_fluidization_velocity); }},
      {"velocity_factor", [&](double v) { c.velocity_factor = v; }, [&] { return within(c.velocity_factor, 0.0, 100.0); }},
      {"ramp_time", [&](double v) { c.ramp_time = v; }, [&] { return finite_positive(c.ramp_time); }},
      {"fluidize_time", [&](double v) { c.fluidize_time = v; },
       [&] { return !finite_positive(c.ramp_time) || within(c.fluidize_time, c.ramp_time, 100.0); }},
      {"lift", [&](double v) { c.lift = v; },
       [&] {
         if (!(within(c.cells_y, 4, 65536) && finite_positive(c.cell_dy))) return true;
         return within(c.lift, 0.0, 0.5 * double(c.cells_y) * c.cell_dy);
       }},
      {"record_time", [&](double v) { c.record_time = v; }, [&] { return finite_positive(c.record_time); }},
      {"probe_every", [&](double v) { c.probe_every = int(std::clamp(v, -1e9, 1e9)); },
       [&] { return within(c.probe_every, 1, 1000000); }, true},
      {"dt", [&](double v) { c.dt = v; }, [&] { return finite_positive(c.dt); }},
      {"settle_gravity_factor", [&](double v) { c.settle_gravity_factor = v; },
       [&] { return within(c.settle_gravity_factor, 1.0, 1000.0); }},
      {"settle_restitution", [&](double v) { c.settle_restitution = v; },
       [&] { return std::isfinite(c.settle_restitution) && c.settle_restitution > 0.0 && c.settle_restitution <= 1.0; }},
      {"steady_tolerance", [&](double v) { c.steady_tolerance = v; }, [&] { return within(c.steady_tolerance, 0.0, 1.0); }},
      {"weight_tolerance", [&](double v) { c.weight_tolerance = v; }, [&] { return within(c.weight_tolerance, 0.0, 1.0); }},
      {"drag_every", [&](double v) { c.drag_every = int(std::clamp(v, -1e9, 1e9)); }, [&] { return within(c.drag_every, 1, 1000); },
       true}};
  std::vector<double> typical = {17967, 2, 208, 0.45e-3, 0.6e-3, 1.25e-3, 150e-6, 6.25e-6, 1.13, 298.0, 287.0, 1.8e-5,
                                 0.0085, 1.1, 0.004, 0.02, 1.5e-3, 0.03, 20, 3.25e-7, 30.0, 0.3, 0.01, 0.05, 10};
  for (auto& f : material_fields(c.material, "material")) fields.push_back(f);
  typical.insert(typical.end(), material_typical.begin(), material_typical.end());
  fuzz_struct("SoundWaveConfig", rng, 6000, [&] { c = scene::SoundWaveConfig{}; }, fields, typical, [&] { c.validate(); });
}

TEST_CASE("BedBuildParams validate accepts exactly its documented ranges under fuzzing", "[io][fuzz]") {
  Rng rng(5);
  scene::BedBuildParams b;
  auto reset = [&] {
    b = scene::BedBuildParams{};
    b.domain.upper = Vec3(0.9e-3, 0.1, 1.25e-3);
    b.count = 1000;
  };
  const char* axis[3] = {"x", "y", "z"};
  std::vector<Field> fields = {
      {"fill_height", [&](double v) { b.fill_height = v; },
       [&] { return finite_non_negative(b.fill_height) && !(b.fill_height > b.domain.upper[1] - b.domain.lower[1]); }},
      {"particle count", [&](double v) { b.count = Index(std::clamp(v, -1e12, 1e12)); }, [&] { return b.count > 0; }, true},
      {"mean_diameter", [&](double v) { b.mean_diameter = v; }, [&] { return finite_positive(b.mean_diameter); }},
      {"diameter_half_width", [&](double v) { b.diameter_half_width = v; },
       [&] { return !finite_positive(b.mean_diameter) || (within(b.diameter_half_width, 0.0, b.mean_diameter) &&
                                                          b.diameter_half_width < b.mean_diameter); }},
      {"lattice_spacing_factor", [&](double v) { b.lattice_spacing_factor = v; },
       [&] { return within(b.lattice_spacing_factor, 1.0, 3.0); }},
      {"dt", [&](double v) { b.dt = v; }, [&] { return finite_positive(b.dt); }},
      {"gravity_factor", [&](double v) { b.gravity_factor = v; }, [&] { return within(b.gravity_factor, 1.0, 1000.0); }},
      {"settle restitution", [&](double v) { b.restitution = v; },
       [&] { return std::isfinite(b.restitution) && b.restitution > 0.0 && b.restitution <= 1.0; }},
      {"settle damping_time", [&](double v) { b.damping_time = v; }, [&] { return finite_non_negative(b.damping_time); }},
      {"settle.max_time", [&](double v) { b.fast.max_time = v; }, [&] { return finite_positive(b.fast.max_time); }},
      {"settle.rms_speed_tolerance", [&](double v) { b.relax.rms_speed_tolerance = v; },
       [&] { return finite_positive(b.relax.rms_speed_tolerance); }}};
  std::vector<double> typical = {0.01, 1000, 150e-6, 6.25e-6, 1.0, 3.25e-7, 30.0, 0.3, 3e-3, 0.05, 2e-3};
  for (int a = 0; a < 3; ++a) {
    fields.push_back({std::string("domain.lower.") + axis[a], [&b, a](double v) { b.domain.lower[a] = v; },
                      [&b, a] { return std::isfinite(b.domain.lower[a]); }});
    fields.push_back({std::string("domain.upper.") + axis[a], [&b, a](double v) { b.domain.upper[a] = v; },
                      [&b, a] { return std::isfinite(b.domain.upper[a]) && (!std::isfinite(b.domain.lower[a]) ||
                                                                            b.domain.upper[a] > b.domain.lower[a]); }});
    typical.push_back(-1e-3);
    typical.push_back(1e-3);
  }
  for (auto& f : material_fields(b.material, "material")) fields.push_back(f);
  typical.insert(typical.end(), material_typical.begin(), material_typical.end());
  for (int a = 0; a < 3; ++a) {
    fields.push_back({std::string("gravity.") + axis[a], [&b, a](double v) { b.gravity[a] = v; },
                      [&b, a] { return std::isfinite(b.gravity[a]); }});
    typical.push_back(-9.81);
  }
  fuzz_struct("BedBuildParams", rng, 5000, reset, fields, typical, [&] { b.validate(); });
}
