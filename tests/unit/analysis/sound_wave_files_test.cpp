// Output-folder files of the sound-wave study (analysis/sound_wave_files.hpp): probes.csv and fit.json
// round trips, and the plot script run on them (skipped with a warning where no Python with matplotlib
// exists: scripts/find_python_with_matplotlib.sh decides).
#include <fluidbed/analysis/sound_wave_files.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/stat.h>

using namespace fluidbed;
using namespace fluidbed::analysis;

namespace {

const std::string source_dir = FLUIDBED_SOURCE_DIR;

std::string make_dir(const std::string& name) {
  const std::string dir = std::string(FLUIDBED_BINARY_DIR) + "/" + name;
  ::mkdir(dir.c_str(), 0755);
  return dir;
}

// A plane standing wave in a 0.05 m bed, probes every 2.4 mm up to 0.06 m (the velocity is undefined
// above the bed surface, as in a run), small deterministic noise.
void write_synthetic_probes(const std::string& path, double h) {
  const double P0 = 3000.0, omega = 640.0, tau = 0.006, phi = 0.3, Up0 = P0 / (600.0 * 2.0 * omega * h / pi);
  ProbeCsvWriter w(path);
  std::vector<double> heights;
  for (int j = 0; j < 25; ++j) heights.push_back(0.0012 + 0.0024 * j);
  for (int i = 0; i < 250; ++i) {
    const double t = 1e-4 * i;
    std::vector<double> p, u;
    for (std::size_t j = 0; j < heights.size(); ++j) {
      const double y = heights[j], c = pi / (2.0 * h), env = std::exp(-t / tau);
      // Pseudo-noise in [-1, 1] (a hash of i, j; no tone in it).
      const double hash = std::sin(12.9898 * i + 78.233 * double(j)) * 43758.5453;
      const double wiggle = 2.0 * (hash - std::floor(hash)) - 1.0;
      p.push_back(1e5 + 500.0 * (1.0 - y / h) + P0 * env * std::cos(c * y) * std::cos(omega * t + phi) + 30.0 * wiggle);
      u.push_back(y < h ? Up0 * env * std::sin(c * y) * std::cos(omega * t + phi - pi / 2) + 1e-3 * wiggle
                        : std::nan(""));
    }
    w.write(t, heights, p, u);
  }
  w.flush();
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::string(magic, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

}  // namespace

TEST_CASE("probes.csv round trip and fit.json", "[analysis][sound_wave_files]") {
  const std::string dir = make_dir("sound_wave_files_test");
  write_synthetic_probes(dir + "/probes.csv", 0.05);
  const ProbeTable probes = read_probes_csv(dir + "/probes.csv");
  CHECK(probes.pressure.samples() == 250);
  CHECK(probes.pressure.heights() == 25);
  // Rows above 0.05 m hold no particle (nan): the velocity series keeps the 21 rows below.
  CHECK(probes.velocity.heights() == 21);
  CHECK(probes.velocity.height.back() < 0.05);
  CHECK(probes.pressure.time[1] == 1e-4);  // full-precision numbers: exact

  // Fit the rows inside the bed (the wave model does not hold in the freeboard).
  const ProbeSeries p = probes.pressure.window(0.0, 1.0, 0.0, 0.05);
  const StandingWaveFit fit = fit_standing_wave(p, probes.velocity);
  CHECK(fit.joint_converged);
  CHECK(std::abs(fit.joint_pressure.omega.value / 640.0 - 1.0) < 0.01);
  CHECK(std::abs(fit.joint_pressure.height.value / 0.05 - 1.0) < 0.02);
  write_fit_json(dir + "/fit.json", fit, p, probes.velocity);
  const io::Json j = io::read_json(dir + "/fit.json");
  CHECK(j["format"].as_string() == "fluidbed standing-wave fit 1");
  CHECK(j["joint"]["pressure"]["omega_rad_s"].as_number() == fit.joint_pressure.omega.value);
  CHECK(j["joint"]["velocity"]["shape"].as_string() == "sine");
  CHECK(j["separate"]["pressure"]["detrend"].as_string() == "linear");
  CHECK(j["profile"]["pressure"].size() == std::size_t(p.heights()));
  CHECK(std::abs(j["consistency"]["phase_difference_rad"].as_number() - pi / 2) < 0.1);
  CHECK_THROWS_AS(ProbeCsvWriter(dir + "/x.csv").write(0.0, {0.1, 0.2}, {1.0}, {1.0, 2.0}), InvalidParameter);
}

TEST_CASE("the plot script makes the three figures", "[analysis][sound_wave_files][plot]") {
  const std::string dir = make_dir("sound_wave_plot_test");
  write_synthetic_probes(dir + "/probes.csv", 0.05);
  const ProbeTable probes = read_probes_csv(dir + "/probes.csv");
  const ProbeSeries p = probes.pressure.window(0.0, 1.0, 0.0, 0.05);
  write_fit_json(dir + "/fit.json", fit_standing_wave(p, probes.velocity), p, probes.velocity);
  for (const char* f : {"fig5_pressure_vs_time.png", "fig6_particle_velocity_vs_time.png", "fig7_amplitude_vs_height.png"})
    std::remove((dir + "/" + f).c_str());

  std::string python;
  if (FILE* pipe = popen(("bash '" + source_dir + "/scripts/find_python_with_matplotlib.sh' 2>/dev/null").c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) python += buffer;
    if (pclose(pipe) != 0) python.clear();
  }
  while (!python.empty() && (python.back() == '\n' || python.back() == '\r')) python.pop_back();
  if (python.empty()) {
    WARN("skipped: no Python with matplotlib (scripts/find_python_with_matplotlib.sh failed); "
         "install python3-matplotlib to run this check");
    return;
  }
  const std::string command =
      "'" + python + "' '" + source_dir + "/scripts/plot_sound_wave.py' '" + dir + "' --height 0.02 > '" + dir + "/plot.log' 2>&1";
  const int rc = std::system(command.c_str());
  INFO("command: " << command << " (see " << dir << "/plot.log)");
  REQUIRE(rc == 0);
  CHECK(is_png(dir + "/fig5_pressure_vs_time.png"));
  CHECK(is_png(dir + "/fig6_particle_velocity_vs_time.png"));
  CHECK(is_png(dir + "/fig7_amplitude_vs_height.png"));
}
