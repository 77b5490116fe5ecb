// Two identical spheres (or a sphere and a rigid wall) collide once: prints the measured contact
// time, peak normal force, largest overlap and restitution against the analytic values of
// SPEC §5.1-5.3, for a chosen contact model, integrator and time resolution.
//   two_particle_collision --material paper --speed 0.1716 --steps-per-contact 17 --integrator ab3
#include <fluidbed/contact/collision.hpp>
#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/io/options.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

using namespace fluidbed;
using namespace fluidbed::contact;

namespace {

// The paper's particles and the Chung & Ooi (2011) materials (SPEC §5.5, §12.1): E, nu, rho.
particles::Material named_material(const std::string& name) {
  const std::map<std::string, particles::Material> table{
      {"paper", particles::paper_material()},         {"glass", {2800, 48e9, 0.20, 1.0, 0.35}},
      {"limestone", {2500, 20e9, 0.25, 1.0, 0.35}},   {"al-alloy", {2699, 70e9, 0.30, 1.0, 0.0}},
      {"mg-alloy", {1800, 40e9, 0.35, 1.0, 0.0}},     {"al-oxide", {4000, 380e9, 0.23, 1.0, 0.092}},
      {"cast-iron", {7000, 100e9, 0.25, 1.0, 0.0}}};
  return table.at(name);
}

struct Run {
  particles::PairMaterial pair;
  double radius, mass, r_star, m_star, speed, angle, steps, dt, stiffness;
  bool wall;
};

template <class Model, class Motion>
void collide(const Model& model, const Run& run) {
  const auto c = model.coefficients(run.pair);
  const bool linear = std::is_same_v<typename Model::NormalRole, NormalHooke>;
  const double e = Model::has_damping ? run.pair.restitution : 1.0;
  const double vn = run.speed * std::cos(run.angle), vt = run.speed * std::sin(run.angle);
  const double t_c = linear ? linear_contact_time(run.stiffness, run.m_star, e) : model.contact_time(c, run.r_star, run.m_star, vn);
  const double dt = run.dt > 0.0 ? run.dt : t_c / run.steps;
  CollisionSetup s;
  s.dt = dt;
  s.with_wall = run.wall;
  s.first.radius = s.second.radius = run.radius;
  s.first.mass = s.second.mass = run.mass;
  const double gap = 5.5 * vn * dt;
  if (run.wall) {
    s.first.position = Vec3(0.0, 0.0, run.radius + gap);
    s.first.velocity = Vec3(vt, 0.0, -vn);
  } else {
    s.first.position = Vec3(0.0, 0.0, -run.radius - 0.5 * gap);
    s.second.position = Vec3(0.0, 0.0, run.radius + 0.5 * gap);
    s.first.velocity = Vec3(0.5 * vt, 0.0, 0.5 * vn);
    s.second.velocity = -s.first.velocity;
  }
  const CollisionResult r = simulate_collision<Model, Motion>(model, c, s);
  if (!r.separated) throw RunAborted(r.steps, "collision", "contact not ended", r.contact_time);
  const double e_star = run.pair.effective_young_modulus;
  const double overlap = linear ? linear_max_overlap(run.stiffness, run.m_star, vn)
                                : hertz_max_overlap(e_star, run.r_star, run.m_star, vn);
  const double force = linear ? run.stiffness * overlap : hertz_peak_force(e_star, run.r_star, run.m_star, vn);
  std::printf("integrator %s, dt %.4g s = %.1f steps per contact (t_c reference %.4g s)\n", Motion::name, dt, t_c / dt, t_c);
  std::printf("%-22s %14s %14s\n", "quantity", "measured", "analytic");
  std::printf("%-22s %14.6g %14.6g%s\n", "contact time [s]", r.contact_time, t_c, linear ? "" : "  (elastic)");
  std::printf("%-22s %14.6g %14.6g  (elastic)\n", "peak normal force [N]", r.peak_normal_force, force);
  std::printf("%-22s %14.6g %14.6g  (elastic)\n", "max overlap [m]", r.max_overlap, overlap);
  std::printf("%-22s %14.6f %14.6f\n", "restitution [-]", r.restitution, e);
  if (Model::has_friction && vt > 0.0)
    std::printf("%-22s %14.6f   spin %.4g rad/s\n", "tangential e_t [-]", r.first.velocity.x() / (run.wall ? vt : 0.5 * vt),
                r.first.angular_velocity.norm());
}

template <class Model>
void with_integrator(const Model& model, const Run& run, const std::string& integrator) {
  if (integrator == "ab3") collide<Model, integrate::MultistepMotion<3>>(model, run);
  else if (integrator == "verlet") collide<Model, integrate::VelocityVerletMotion>(model, run);
  else collide<Model, integrate::ExplicitEulerMotion>(model, run);
}

}  // namespace

int main(int argc, char** argv) {
  io::Options opt("two_particle_collision", "One binary collision against the analytic contact mechanics (SPEC §5).");
  opt.add_string("material", "paper", "particle material", {"paper", "glass", "limestone", "al-alloy", "mg-alloy", "al-oxide", "cast-iron"});
  opt.add_real("radius", 75e-6, "m", "sphere radius", 1e-9, 10.0);
  opt.add_real("speed", 0.1716, "m/s", "relative approach speed", 1e-9, 1e3);
  opt.add_real("angle", 0.0, "deg", "incidence angle from the normal", 0.0, 89.0);
  opt.add_real("restitution", 0.986, "-", "normal coefficient of restitution", 1e-6, 1.0);
  opt.add_real("friction", 0.1, "-", "Coulomb friction coefficient", 0.0, 10.0);
  opt.add_real("steps-per-contact", 50.0, "-", "time steps per reference contact time", 2.0, 1e7);
  opt.add_real("dt", 0.0, "s", "time step (0: from --steps-per-contact)", 0.0, 1.0);
  opt.add_real("stiffness", 0.0, "N/m", "LSD spring (0: same contact time as Hertz)", 0.0, 1e15);
  opt.add_string("model", "hertz-mindlin-tsuji", "contact model", {"hertz-mindlin-tsuji", "hertz-frictionless", "lsd"});
  opt.add_string("integrator", "ab3", "time integrator", {"ab3", "verlet", "euler"});
  opt.add_flag("wall", "collide with a rigid plane instead of an identical sphere");
  try {
    if (!opt.parse(argc, argv)) {
      std::cout << opt.help();
      return 0;
    }
    const particles::Material m = named_material(opt.string("material"));
    Run run;
    run.wall = opt.flag("wall");
    run.pair = run.wall ? particles::mix_with_rigid_wall(m) : particles::mix(m, m);
    run.pair.restitution = opt.real("restitution");
    run.pair.friction = opt.real("friction");
    run.radius = opt.real("radius");
    run.mass = m.density * sphere_volume(run.radius);
    run.r_star = run.wall ? run.radius : 0.5 * run.radius;
    run.m_star = run.wall ? run.mass : 0.5 * run.mass;
    run.speed = opt.real("speed");
    run.angle = opt.real("angle") * pi / 180.0;
    run.steps = opt.real("steps-per-contact");
    run.dt = opt.real("dt");
    const double vn = run.speed * std::cos(run.angle);
    const double t_hertz = hertz_contact_time(run.pair.effective_young_modulus, run.r_star, run.m_star, vn);
    run.stiffness = opt.real("stiffness") > 0.0 ? opt.real("stiffness") : run.m_star * std::pow(pi / t_hertz, 2);
    std::printf("%s %s, R %.4g m, m* %.4g kg, E* %.4g Pa, v %.4g m/s at %.1f deg, model %s\n", opt.string("material").c_str(),
                run.wall ? "on a wall" : "pair", run.radius, run.m_star, run.pair.effective_young_modulus, run.speed,
                opt.real("angle"), opt.string("model").c_str());
    const std::string integrator = opt.string("integrator"), model = opt.string("model");
    if (model == "hertz-mindlin-tsuji") with_integrator(HertzMindlinTsuji(), run, integrator);
    else if (model == "hertz-frictionless") with_integrator(HertzFrictionless(), run, integrator);
    else {
      LinearSpringDashpot::Params p;
      p.normal.stiffness = run.stiffness;
      with_integrator(LinearSpringDashpot(p), run, integrator);
    }
  } catch (const std::exception& error) {
    std::cerr << "two_particle_collision: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
