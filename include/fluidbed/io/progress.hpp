// A progress line for long runs: stage, simulated time, steps per second and ETA, printed to
// stderr at most every `interval` seconds of wall time.
#pragma once

#include <fluidbed/core/types.hpp>

#include <chrono>
#include <cstdio>
#include <string>

namespace fluidbed::io {

class Progress {
 public:
  explicit Progress(bool enabled = true, double interval_seconds = 5.0) : enabled_(enabled), interval_(interval_seconds) {}

  void start_stage(const std::string& stage, real end_time) {
    stage_ = stage;
    end_time_ = end_time;
    stage_start_ = last_ = std::chrono::steady_clock::now();
    stage_steps_ = 0;
  }
  // Call every step (cheap); prints when the interval has passed.
  void update(real sim_time, long long steps_in_stage_increment = 1, const std::string& extra = "") {
    stage_steps_ += steps_in_stage_increment;
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    const double rate = elapsed > 0 ? stage_steps_ / elapsed : 0.0;
    const double sim_rate = elapsed > 0 ? (sim_time - stage_sim_start_) / elapsed : 0.0;
    const double eta = sim_rate > 0 ? (end_time_ - sim_time) / sim_rate : 0.0;
    std::fprintf(stderr, "[%s] t = %.5f s / %.5f s, %.0f steps/s, ETA %.0f s%s%s\n", stage_.c_str(), sim_time, end_time_,
                 rate, eta > 0 ? eta : 0.0, extra.empty() ? "" : ", ", extra.c_str());
  }
  void set_stage_sim_start(real t) { stage_sim_start_ = t; }
  double stage_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start_).count();
  }

 private:
  bool enabled_;
  double interval_;
  std::string stage_;
  real end_time_ = 0.0, stage_sim_start_ = 0.0;
  long long stage_steps_ = 0;
  std::chrono::steady_clock::time_point stage_start_, last_;
};

}  // namespace fluidbed::io
