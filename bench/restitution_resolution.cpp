// Numerical restitution of one normal wall impact against the number of time steps per
// contact (SPEC §6.4): LSD and Hertz (Tsuji dashpot), e = 1 / 0.986 / 0.9, integrated with AB3
// (double and float rings), velocity Verlet and explicit Euler. The paper's particle (d 150 um,
// Table 1) hits a rigid wall at 0.1716 m/s (a 1.5 mm drop) with free flight before and after
// the contact; the multistep start is AB1 -> AB2 -> AB3 as in a run. Each entry is the mean
// over 8 contact-onset phases (onset at k dt + phase dt), with the spread max - min alongside.
// Steps per contact use the elastic Hertz t_c (SPEC §5.1) and the damped LSD t_c (SPEC §5.3).
// Usage: bench_restitution_resolution [--euler-sweep]   (prints a table and a final JSON line)
#include <fluidbed/contact/collision.hpp>
#include <fluidbed/contact/contact_model.hpp>
#include <fluidbed/core/constants.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::contact;

namespace {

constexpr double radius = 75e-6, impact_speed = 0.1716, lsd_stiffness = 700.0;
const int phases = 8;

struct Stat {
  double mean = 0.0, spread = 0.0;
};

template <class Model, class Motion>
Stat measure(const Model& model, double restitution, double steps) {
  const particles::Material material = particles::paper_material();
  particles::PairMaterial pair = particles::mix_with_rigid_wall(material);
  pair.restitution = restitution;
  const auto c = model.coefficients(pair);
  const double mass = material.density * sphere_volume(radius);
  const double contact_time = std::is_same_v<typename Model::NormalRole, NormalHooke>
                                  ? linear_contact_time(lsd_stiffness, mass, restitution)
                                  : model.contact_time(c, radius, mass, impact_speed);
  const double dt = contact_time / steps;
  double lo = 1e300, hi = -1e300, sum = 0.0;
  for (int p = 0; p < phases; ++p) {
    CollisionSetup s;
    s.with_wall = true;
    s.first.radius = radius;
    s.first.mass = mass;
    s.first.position = Vec3(0.0, 0.0, radius + impact_speed * dt * (10.0 + double(p) / phases));
    s.first.velocity = Vec3(0.0, 0.0, -impact_speed);
    s.dt = dt;
    const CollisionResult r = simulate_collision<Model, Motion>(model, c, s);
    const double e = r.separated ? r.restitution : -1.0;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    sum += e;
  }
  return Stat{sum / phases, hi - lo};
}

template <class Motion>
void table(std::string& json, const std::vector<double>& resolutions, const char* label = Motion::name) {
  LinearSpringDashpot::Params lp;
  lp.normal.stiffness = lsd_stiffness;
  const LinearSpringDashpot lsd(lp);
  const HertzFrictionless hertz;
  std::printf("\n%s\n%-6s %-7s", label, "model", "e");
  for (double n : resolutions) std::printf(" %17.0f", n);
  std::printf("\n");
  for (int m = 0; m < 2; ++m)
    for (double e : {1.0, 0.986, 0.9}) {
      std::printf("%-6s %-7.3f", m == 0 ? "LSD" : "Hertz", e);
      for (double n : resolutions) {
        const Stat st = m == 0 ? measure<LinearSpringDashpot, Motion>(lsd, e, n)
                               : measure<HertzFrictionless, Motion>(hertz, e, n);
        std::printf("  %.5f (+-%.4f)", st.mean, 0.5 * st.spread);
        char entry[200];
        std::snprintf(entry, sizeof entry,
                      "%s{\"integrator\":\"%s\",\"model\":\"%s\",\"e\":%.3f,\"steps\":%.0f,\"e_num\":%.6f,\"spread\":%.6f}",
                      json.empty() ? "" : ",", label, m == 0 ? "LSD" : "Hertz", e, n, st.mean, st.spread);
        json += entry;
      }
      std::printf("\n");
    }
}

}  // namespace

int main(int argc, char** argv) {
  const bool euler_sweep = argc > 1 && std::strcmp(argv[1], "--euler-sweep") == 0;
  std::printf("Numerical restitution vs steps per contact (SPEC §6.4), wall impact at %.4f m/s,\n", impact_speed);
  std::printf("mean over %d onset phases (+- half the spread)\n", phases);
  const std::vector<double> spec_resolutions{10, 17, 20, 30, 50, 100};
  std::string json;
  table<integrate::MultistepMotion<3>>(json, spec_resolutions);
  // SPEC §6.4's AB3 table, for comparison, and the linear estimate of AB3's own dissipation,
  // |r| = 1 - (3/8)(omega dt)^4 per step over N steps of omega dt = pi/N (SPEC §6.1).
  std::printf("SPEC §6.4 (AB3): LSD 1.0:    0.977   0.9955  0.9974  0.9994  0.99995 1.00002\n");
  std::printf("                 LSD 0.986:  0.962   0.9813  0.9832  0.9853  0.9859  0.9860\n");
  std::printf("                 Hertz 1.0:  0.944   0.9867  0.9915  0.9972  0.9993  0.9999\n");
  std::printf("                 Hertz 0.986:0.930   0.9728  0.9776  0.9833  0.9853  0.9859\n");
  std::printf("                 Hertz 0.9:  0.849   0.8886  0.8930  0.8984  0.8989  0.8999\n");
  std::printf("AB3 linear estimate (1 - 3/8 (pi/N)^4)^N:");
  for (double n : spec_resolutions) std::printf(" %.5f", std::pow(1.0 - 0.375 * std::pow(pi / n, 4), n));
  std::printf("\n");
  // The paper recipe's AB3 keeps its past rates as float: the same table, to show that the
  // rounding (~1e-7) is far below AB3's own error at these resolutions.
  table<integrate::AB3FloatRingMotion>(json, spec_resolutions, "AB3-float-ring");
  table<integrate::VelocityVerletMotion>(json, spec_resolutions);
  table<integrate::ExplicitEulerMotion>(json, spec_resolutions);
  if (euler_sweep) table<integrate::ExplicitEulerMotion>(json, {500, 1000, 2000, 5000, 10000, 20000});
  std::printf("\n{\"benchmark\":\"restitution_resolution\",\"impact_speed\":%.4f,\"results\":[%s]}\n", impact_speed,
              json.c_str());
  return 0;
}
