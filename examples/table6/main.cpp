// Recomputes the paper's Table 6 (particle viscosity from eq. 23 for the Roy et al. 1990 rows and
// the CFD-DEM rows) and Tables 4-5 (speed of sound, damping time; SPEC §10.2) from their inputs,
// and flags every printed value that its inputs do not reproduce (SPEC §0 items 12-15).
//   table6                      print the tables (data from the source tree's data/)
//   table6 --check              also exit 1 unless exactly the SPEC's known discrepancies are flagged
//   table6 --out DIR            also write DIR/table6_recomputed.csv
#include <fluidbed/analysis/damping.hpp>
#include <fluidbed/analysis/sound_speed.hpp>
#include <fluidbed/io/csv.hpp>
#include <fluidbed/io/options.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::analysis;

namespace {

// The data folder of the source tree this driver was compiled from (overridable by --data-dir).
std::string default_data_dir() {
  std::string here = __FILE__;  // .../examples/table6/main.cpp
  for (int up = 0; up < 3; ++up) here = here.substr(0, here.find_last_of('/'));
  return here + "/data";
}

std::set<std::string> flags;  // "table:row:column" of each disagreement
void flag(const std::string& key, const std::string& why) {
  flags.insert(key);
  std::printf("    ! %s: %s\n", key.c_str(), why.c_str());
}

void table6(const io::CsvText& t, double tolerance, io::CsvWriter* out) {
  auto col = [&](const char* n) { return t.column_index(n); };
  std::printf("Table 6: particle viscosity, eq. (23) as printed mu_p = rho_p/(tau c^2), c = pi/(2h)\n");
  std::printf("%-12s %6s %8s %7s | %8s %8s %7s | %9s %9s %8s %6s\n", "material", "h (m)", "T (s)", "tau (s)",
              "paper", "eq.23", "diff", "2x(corr)", "drag-sub", "eq.3 tau", "4h/T");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    ViscosityRow row{t.rows[r][col("material")],   t.number(r, col("height_m")),
                     t.number(r, col("period_s")), t.number(r, col("damping_time_s")),
                     t.number(r, col("particle_density_kg_m3")), t.number(r, col("U_mf_m_s")),
                     t.number(r, col("particle_viscosity_Pa_s"))};
    const ViscosityCheck c = check_viscosity_row(row, tolerance);
    std::printf("%-12s %6.3f %8.5f %7.4f | %8.1f %8.1f %7.2f | %9.1f %9.1f %8.3f %6.2f\n", row.label.c_str(),
                row.bed_height, row.period, row.damping_time, row.reported_viscosity, c.printed, c.difference,
                c.corrected, c.drag_subtracted, c.eq3_damping_time, 4.0 * row.bed_height / row.period);
    if (!c.agrees) {
      char why[200];
      std::snprintf(why, sizeof why, "paper %.1f Pa s needs tau = %.4f s (given %.4f) or h = %.4f m (given %.3f)",
                    row.reported_viscosity, c.damping_time_needed, row.damping_time, c.height_needed, row.bed_height);
      flag("table6:" + row.label + "@" + io::format_number(row.bed_height), why);
    }
    if (out)
      out->text_row({row.label, io::format_number(row.bed_height), io::format_number(row.period),
                     io::format_number(row.damping_time), io::format_number(row.reported_viscosity),
                     io::format_number(c.printed), io::format_number(c.corrected), io::format_number(c.drag_subtracted),
                     io::format_number(c.eq3_damping_time), c.agrees ? "ok" : "disagrees"});
  }
}

void tables4_5(const io::CsvText& t, double table6_periods[4]) {
  auto num = [&](std::size_t r, const char* n) { return t.number(r, t.column_index(n)); };
  const double rho_p = 1000.0, eps = 0.40, paper_us = 20.7, umf = 0.0085;
  const MixtureSoundSpeed eq2({1.13, 298.15, rho_p, gas_constant_air});
  std::printf("\nTable 4: speed of sound (eq. 2 with Table 1 values: %.4f m/s at eps 0.40, %.3f at 0.425; paper 20.7)\n",
              eq2(0.40), eq2(0.425));
  std::printf("%4s %6s | %13s %13s | %8s %13s %13s %9s\n", "case", "h (m)", "2wh/pi (%)", "paper (%)", "P0/rpU",
              "eq.22@0.40(%)", "paper (%)", "eps impl.");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string id = t.rows[r][t.column_index("case")];
    const double h = num(r, "height_m"), w = num(r, "omega_rad_s"), P0 = num(r, "P0_Pa"), U = num(r, "Up0_m_s");
    const double us_w = speed_from_frequency(w, h), us_22 = speed_from_impedance(P0, U, eps, rho_p);
    const double eps_implied = voidage_from_impedance(P0, U, rho_p, num(r, "us_eq22_m_s"));
    std::printf("%4s %6.3f | %6.3f (%4.1f) %6.1f (%4.1f) | %8.3f %6.3f (%4.1f) %6.1f (%4.1f) %9.4f\n", id.c_str(), h,
                us_w, percent_difference(us_w, paper_us), num(r, "us_fit_m_s"), num(r, "us_fit_percent"),
                P0 / (rho_p * U), us_22, percent_difference(us_22, paper_us), num(r, "us_eq22_m_s"),
                num(r, "us_eq22_percent"), eps_implied);
    if (std::abs(us_w - num(r, "us_fit_m_s")) > 0.05 + 1e-9)
      flag("table4:" + id + ":from_omega", "2 omega h/pi = " + io::format_number(std::round(us_w * 1000) / 1000) +
                                                " rounds differently from the printed " +
                                                io::format_number(num(r, "us_fit_m_s")));
    if (std::abs(eps_implied - eps) > 0.005)
      flag("table4:" + id + ":eq22", "the printed value needs eps = " + io::format_number(std::round(eps_implied * 1e4) / 1e4) +
                                         " (eq. 22 at eps 0.40 gives " + io::format_number(std::round(us_22 * 1e3) / 1e3) + ")");
  }
  std::printf("\nTable 5: damping time (eq. 3, g 9.81, U_mf 0.0085) and Table 6's period 2 pi/omega\n");
  std::printf("%4s %10s %8s | %9s %9s %8s %8s | %9s %9s\n", "case", "eq.3 tau", "paper", "tau fit", "Table 3", "% paper",
              "% recomp", "2pi/w", "Table 6");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string id = t.rows[r][t.column_index("case")];
    const double w = num(r, "omega_rad_s"), tau3 = drag_damping_time(w, umf), paper3 = num(r, "tau_eq3_s");
    const double fit = num(r, "tau_fit_s"), percent = percent_difference(fit, paper3);
    std::printf("%4s %10.6f %8.4f | %9.4f %9.4f %8.1f %8.1f | %9.6f %9.5f\n", id.c_str(), tau3, paper3, fit, num(r, "tau_s"),
                num(r, "tau_percent"), percent, period_from_frequency(w), table6_periods[r]);
    if (std::abs(tau3 - paper3) > 5e-5 + 1e-12) flag("table5:" + id + ":eq3", "eq. 3 gives " + io::format_number(tau3));
    if (std::abs(percent - num(r, "tau_percent")) > 0.05 + 1e-9) flag("table5:" + id + ":percent", "recomputed differently");
    if (fit != num(r, "tau_s"))
      flag("table5:" + id + ":tau", "Table 5's tau " + io::format_number(fit) + " s is not Table 3's " +
                                         io::format_number(num(r, "tau_s")) + " s (Table 6 uses Table 3's)");
    if (std::abs(period_from_frequency(w) - table6_periods[r]) > 5e-5)
      flag("table6:period:" + id, "2 pi/omega differs from Table 6's period");
  }
}

}  // namespace

int main(int argc, char** argv) {
  io::Options opt("table6", "Recomputes the paper's Tables 4-6 from their inputs and flags what does not reproduce.");
  opt.add_string("data-dir", default_data_dir(), "folder with roy1990_table6.csv and khawaja_tables3_5.csv");
  opt.add_string("out", "", "folder for table6_recomputed.csv (empty: none)");
  opt.add_real("tolerance", 0.1, "Pa s", "Table 6 agreement tolerance (SPEC §10.3)", 0.0, 1e3);
  opt.add_flag("check", "exit 1 unless exactly the discrepancies of SPEC §0 items 12-15 are flagged");
  try {
    if (!opt.parse(argc, argv)) {
      std::cout << opt.help();
      return 0;
    }
    const std::string dir = opt.string("data-dir");
    const io::CsvText t6 = io::read_csv_text(dir + "/roy1990_table6.csv");
    const io::CsvText t35 = io::read_csv_text(dir + "/khawaja_tables3_5.csv");
    std::unique_ptr<io::CsvWriter> out;
    if (!opt.string("out").empty())
      out = std::make_unique<io::CsvWriter>(opt.string("out") + "/table6_recomputed.csv",
                                            std::vector<std::string>{"material", "height_m", "period_s", "damping_time_s",
                                                                     "paper_Pa_s", "eq23_printed_Pa_s", "corrected_Pa_s",
                                                                     "drag_subtracted_Pa_s", "eq3_tau_s", "status"});
    table6(t6, opt.real("tolerance"), out.get());
    double periods[4] = {0, 0, 0, 0};
    for (std::size_t r = 0, k = 0; r < t6.rows.size() && k < 4; ++r)
      if (t6.rows[r][t6.column_index("material")] == "CFD-DEM") periods[k++] = t6.number(r, t6.column_index("period_s"));
    tables4_5(t35, periods);
    if (out) out->flush();
    std::printf("\n%zu disagreement(s) flagged.\n", flags.size());
    if (opt.flag("check")) {
      const std::set<std::string> expected{"table6:CFD-DEM@0.049", "table6:CFD-DEM@0.196", "table4:2:from_omega",
                                           "table4:4:from_omega", "table4:3:eq22", "table5:1:tau"};
      if (flags != expected) {
        std::printf("check FAILED: the flags differ from SPEC §0 items 12-15\n");
        return 1;
      }
      std::printf("check passed: exactly SPEC §0 items 12 (case 1 tau), 13 (case 4 mu_p), 14 (Table 4 case 3) and "
                  "15 (Table 4 cases 2, 4) are flagged.\n");
    }
  } catch (const std::exception& error) {
    std::cerr << "table6: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
