// The files of a sound-wave run's output folder that the analysis reads and writes, and
// that scripts/plot_sound_wave.py plots (format documented in docs/analysis.md):
//   probes.csv  long format, one row per (time, cell row):
//               time_s,height_m,pressure_Pa,particle_velocity_m_s
//               (width-averaged absolute gas pressure; width-averaged vertical particle
//               velocity, "nan" where the row holds no particle)
//   fit.json    the standing-wave fit: separate and joint fits, consistency, amplitude
//               profiles (format "fluidbed standing-wave fit 1").
// Tested in tests/unit/analysis/sound_wave_files_test.cpp (round trips and the plot script).
#pragma once

#include <fluidbed/analysis/standing_wave_fit.hpp>
#include <fluidbed/io/csv.hpp>
#include <fluidbed/io/json.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace fluidbed::analysis {

inline const std::vector<std::string>& probe_csv_columns() {
  static const std::vector<std::string> columns{"time_s", "height_m", "pressure_Pa", "particle_velocity_m_s"};
  return columns;
}

// Appends one probe record (all cell rows at one time) per call.
class ProbeCsvWriter {
 public:
  explicit ProbeCsvWriter(const std::string& path) : csv_(path, probe_csv_columns()) {}
  void write(real time, const std::vector<real>& heights, const std::vector<real>& pressure,
             const std::vector<real>& particle_velocity) {
    if (pressure.size() != heights.size() || particle_velocity.size() != heights.size())
      throw InvalidParameter("probe record length (pressure, velocity)", double(pressure.size()),
                             std::to_string(heights.size()) + " values, one per height");
    for (std::size_t j = 0; j < heights.size(); ++j) csv_.row({time, heights[j], pressure[j], particle_velocity[j]});
  }
  void flush() { csv_.flush(); }

 private:
  io::CsvWriter csv_;
};

struct ProbeTable {
  ProbeSeries pressure;  // every height of the file
  ProbeSeries velocity;  // only the heights whose velocity is finite at every time
};

inline ProbeTable read_probes_csv(const std::string& path) {
  const io::CsvNumeric t = io::read_csv_numeric(path);
  std::vector<real> time, height, p, u;
  for (const auto& name : probe_csv_columns()) {
    const Eigen::VectorXd c = t.column(name);
    std::vector<real>& dst = name == "time_s" ? time : (name == "height_m" ? height : (name == "pressure_Pa" ? p : u));
    dst.assign(c.data(), c.data() + c.size());
  }
  ProbeTable out;
  out.pressure = probe_series_from_long(time, height, p, path + " pressure");
  const ProbeSeries all_u = probe_series_from_long(time, height, u, path + " particle velocity");
  std::vector<Index> keep;
  for (Index j = 0; j < all_u.heights(); ++j)
    if (all_u.value.col(j).allFinite()) keep.push_back(j);
  out.velocity.time = all_u.time;
  out.velocity.value.resize(all_u.samples(), Index(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    out.velocity.height.push_back(all_u.height[std::size_t(keep[k])]);
    out.velocity.value.col(Index(k)) = all_u.value.col(keep[k]);
  }
  return out;
}

inline io::Json to_json(const FieldFit& f, const std::string& amplitude_unit) {
  auto num = [](real x) { return io::Json(x); };
  return io::Json::object({{"shape", f.shape == SpatialShape::cosine ? "cosine" : "sine"},
                           {"amplitude_unit", amplitude_unit},
                           {"amplitude", num(f.amplitude.value)},
                           {"amplitude_sigma", num(f.amplitude.sigma)},
                           {"phase_rad", num(f.phase.value)},
                           {"phase_sigma_rad", num(f.phase.sigma)},
                           {"decay_rate_per_s", num(f.decay_rate.value)},
                           {"decay_rate_sigma_per_s", num(f.decay_rate.sigma)},
                           {"tau_s", num(f.damping_time.value)},
                           {"tau_sigma_s", num(f.damping_time.sigma)},
                           {"omega_rad_s", num(f.omega.value)},
                           {"omega_sigma_rad_s", num(f.omega.sigma)},
                           {"height_m", num(f.height.value)},
                           {"height_sigma_m", num(f.height.sigma)},
                           {"height_fixed", f.height_fixed},
                           {"time_origin_s", num(f.time_origin)},
                           {"bottom_m", num(f.bottom)},
                           {"detrend", detrend_name(f.detrend)},
                           {"residual_rms", num(f.residual_rms)},
                           {"samples", f.samples},
                           {"degrees_of_freedom", f.degrees_of_freedom},
                           {"lag1_autocorrelation", num(f.lag1_autocorrelation)},
                           {"iterations", f.iterations},
                           {"converged", f.converged},
                           {"stop_reason", f.stop_reason}});
}

inline io::Json to_json(const std::vector<ProfilePoint>& profile) {
  io::Json list = io::Json::array();
  for (const auto& p : profile)
    list.push_back(io::Json::object({{"height_m", p.height}, {"amplitude", p.amplitude}, {"sigma", p.sigma}}));
  return list;
}

// The whole fit; profiles are computed from the joint per-field fits.
inline io::Json to_json(const StandingWaveFit& fit, const ProbeSeries& pressure, const ProbeSeries& velocity) {
  const char* model =
      "p'(y,t) = P0 exp(-t'/tau) cos(c y') cos(omega t' + phi_p); u_p'(y,t) = Up0 exp(-t'/tau) sin(c y') "
      "cos(omega t' + phi_u); c = pi/(2h), t' = t - time_origin_s, y' = y - bottom_m; a per-height mean/trend "
      "('detrend') is fitted with the wave and is not part of p', u_p'";
  io::Json joint = io::Json::object({{"pressure", to_json(fit.joint_pressure, "Pa")},
                                     {"velocity", to_json(fit.joint_velocity, "m/s")},
                                     {"reduced_chi_square", fit.reduced_chi_square},
                                     {"converged", fit.joint_converged},
                                     {"iterations", fit.joint_iterations}});
  return io::Json::object(
      {{"format", "fluidbed standing-wave fit 1"},
       {"model", model},
       {"separate", io::Json::object({{"pressure", to_json(fit.pressure, "Pa")},
                                      {"velocity", to_json(fit.velocity, "m/s")}})},
       {"joint", joint},
       {"consistency", io::Json::object({{"decay_rate_z", fit.decay_rate_z},
                                         {"omega_z", fit.omega_z},
                                         {"height_z", fit.height_z},
                                         {"phase_difference_rad", fit.phase_difference.value},
                                         {"phase_difference_sigma_rad", fit.phase_difference.sigma}})},
       {"profile", io::Json::object({{"pressure", to_json(amplitude_profile(pressure, fit.joint_pressure))},
                                     {"velocity", to_json(amplitude_profile(velocity, fit.joint_velocity))}})}});
}

inline void write_fit_json(const std::string& path, const StandingWaveFit& fit, const ProbeSeries& pressure,
                           const ProbeSeries& velocity) {
  io::write_json(path, to_json(fit, pressure, velocity));
}

}  // namespace fluidbed::analysis
