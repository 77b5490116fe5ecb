// A closed-open tube of isothermal gas (closed at x = 0, pressure release at x = L) started in
// its quarter-wave mode p' = A cos(pi x / 2L): prints the frequency measured at the closed
// end and the sound speed 4 L f against a/(4L) and a = sqrt(R T) (SPEC §9), and writes the
// pressure probe as CSV (time [s], pressure at the closed end [Pa], at mid-length [Pa]).
//   gas_column_acoustics --length 0.196 --cells 200 --temperature 298.15 --periods 10 --output probe.csv
#include <fluidbed/core/constants.hpp>
#include <fluidbed/fluid/gas_solver.hpp>
#include <fluidbed/io/options.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {

// Mean frequency from the upward zero crossings of p - mean(p), linearly interpolated.
double zero_crossing_frequency(const std::vector<double>& t, const std::vector<double>& p, int& periods) {
  double mean = 0.0;
  for (double v : p) mean += v;
  mean /= double(p.size());
  std::vector<double> crossings;
  for (std::size_t n = 1; n < p.size(); ++n)
    if (p[n - 1] < mean && p[n] >= mean) {
      const double w = (mean - p[n - 1]) / (p[n] - p[n - 1]);
      crossings.push_back(t[n - 1] + w * (t[n] - t[n - 1]));
    }
  periods = int(crossings.size()) - 1;
  if (periods < 1) throw RunAborted(0, "pressure probe", "zero crossings", double(crossings.size()), "run longer");
  return double(periods) / (crossings.back() - crossings.front());
}

}  // namespace

int main(int argc, char** argv) {
  io::Options options("gas_column_acoustics", "Quarter-wave resonance of a closed-open tube of isothermal gas.");
  options.add_real("length", 1.0, "m", "tube length L", 1e-4, 1e3);
  options.add_int("cells", 200, "cells along the tube", 8, 1000000);
  options.add_real("temperature", 298.15, "K", "gas temperature T", 1.0, 1e4);
  options.add_real("pressure", 1.0e5, "Pa", "ambient (outlet) pressure", 1.0, 1e8);
  options.add_real("amplitude", 1e-4, "", "initial p'/p", 1e-9, 0.1);
  options.add_real("end-time", 0.0, "s", "simulated time (0: --periods quarter-wave periods)", 0.0, 1e3);
  options.add_real("periods", 10.0, "", "periods to run when --end-time is 0", 1.5, 1e5);
  options.add_real("cfl", 0.25, "", "acoustic CFL number (|u|+a) dt/dx", 1e-3, 0.2727);
  options.add_string("output", "gas_column_probe.csv", "CSV file of the pressure probes");
  try {
    if (!options.parse(argc, argv)) {
      std::cout << options.help();
      return 0;
    }
    const double L = options.real("length"), p0 = options.real("pressure");
    const Index cells = options.integer("cells");
    Grid grid;
    grid.cells = {cells, 1, 1};
    grid.spacing = Vec3(L / double(cells), 1e-3, 1e-3);
    GasSolver<>::Params params;
    params.eos.temperature = options.real("temperature");
    params.gravity.setZero();
    Boundaries ends;
    ends.set(Face::x_lower, FreeSlipWall{}).set(Face::x_upper, PressureOutlet({p0}));
    GasSolver<> gas(grid, ends, params);
    const double a = gas.eos().sound_speed(), expected = a / (4.0 * L);
    ArrayX rho(cells);
    for (Index i = 0; i < cells; ++i) {
      const double x = (double(i) + 0.5) * grid.spacing[0];
      rho[i] = gas.eos().density(p0 * (1.0 + options.real("amplitude") * std::cos(pi * x / (2.0 * L))));
    }
    gas.set_primitive(rho, Matrix3X::Zero(3, cells));
    const double dt = gas.max_stable_dt(options.real("cfl"));
    const double end = options.real("end-time") > 0.0 ? options.real("end-time") : options.real("periods") / expected;
    std::ofstream csv(options.string("output"));
    if (!csv) throw std::runtime_error("cannot write " + options.string("output"));
    csv << "time_s,pressure_closed_end_Pa,pressure_mid_Pa\n";
    csv.precision(12);
    std::vector<double> t, p;
    while (gas.time() < end) {
      gas.step(dt);
      t.push_back(gas.time());
      p.push_back(gas.pressure(0));
      csv << gas.time() << ',' << gas.pressure(0) << ',' << gas.pressure(cells / 2) << '\n';
    }
    int periods = 0;
    const double f = zero_crossing_frequency(t, p, periods);
    std::printf("closed-open tube L = %.6g m, %lld cells, T = %.6g K, dt = %.4g s, %lld steps\n", L,
                static_cast<long long>(cells), params.eos.temperature, dt, static_cast<long long>(gas.step_count()));
    std::printf("measured frequency   %.6f Hz over %d periods\n", f, periods);
    std::printf("a/(4L)               %.6f Hz  (a = sqrt(R T) = %.4f m/s)\n", expected, a);
    std::printf("sound speed 4 L f    %.4f m/s  (%+.4f %% from sqrt(R T))\n", 4.0 * L * f, 100.0 * (4.0 * L * f / a - 1.0));
    std::printf("probe written to     %s\n", options.string("output").c_str());
    std::printf("{\"example\":\"gas_column_acoustics\",\"frequency_Hz\":%.8g,\"expected_Hz\":%.8g,\"sound_speed\":%.8g}\n", f,
                expected, 4.0 * L * f);
  } catch (const std::exception& e) {
    std::cerr << "gas_column_acoustics: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
