// Settling a bed under gravity until it is at rest: runs any scene's step() and watches the
// rms particle speed. SPEC §14: a bed of e = 0.986 particles in vacuum rings for a long time;
// a settle stage may use a documented, temporary extra dissipation (the driver picks a lower
// restitution for this stage) before the production contact model takes over.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/io/progress.hpp>
#include <fluidbed/scene/bed_measures.hpp>

#include <string>

namespace fluidbed::scene {

struct SettleParams {
  real max_time = 0.5;               // give up (not settled) after this simulated time [s]
  real min_time = 0.002;             // never stop before this [s]
  real rms_speed_tolerance = 2e-3;   // at rest when the rms particle speed is below this [m s^-1]
  long long check_every_steps = 500; // how often the speed is measured

  void validate() const {
    require_positive("settle.max_time", max_time);
    require_non_negative("settle.min_time", min_time);
    require_positive("settle.rms_speed_tolerance", rms_speed_tolerance);
    require_positive("settle.check_every_steps", static_cast<double>(check_every_steps));
  }
};

struct SettleResult {
  bool settled = false;
  real simulated_time = 0.0;  // [s] spent in this stage
  real rms_speed = 0.0;       // [m s^-1] at the end
  long long steps = 0;
};

template <class Scene>
SettleResult settle(Scene& scene, const SettleParams& params, io::Progress& progress, const std::string& stage = "settle") {
  params.validate();
  SettleResult out;
  const real t0 = scene.time();
  progress.start_stage(stage, t0 + params.max_time);
  progress.set_stage_sim_start(t0);
  while (scene.time() - t0 < params.max_time) {
    scene.step();
    ++out.steps;
    if (out.steps % params.check_every_steps == 0) {
      out.rms_speed = rms_speed(scene.particles());
      progress.update(scene.time(), params.check_every_steps, "rms speed " + std::to_string(out.rms_speed) + " m/s");
      if (scene.time() - t0 >= params.min_time && out.rms_speed < params.rms_speed_tolerance) {
        out.settled = true;
        break;
      }
    }
  }
  out.rms_speed = rms_speed(scene.particles());
  out.simulated_time = scene.time() - t0;
  return out;
}

}  // namespace fluidbed::scene
