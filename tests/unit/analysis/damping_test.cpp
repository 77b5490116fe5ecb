// Damping estimators (analysis/damping.hpp): eq. 3 against Table 5 / SPEC §2, eq. 23 in its three
// forms against SPEC §10.3, and every row of the paper's Table 6 read from data/roy1990_table6.csv.
#include <fluidbed/analysis/damping.hpp>
#include <fluidbed/io/csv.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace fluidbed;
using namespace fluidbed::analysis;

TEST_CASE("eq. 3 reproduces Table 5 and the Roy et al. catalyst value", "[analysis][damping]") {
  // SPEC §2 (g 9.81, U_mf 0.0085, omega of Table 3), printed to 6 decimals. Case 2 is 0.02001450 (SPEC
  // rounds it to 0.020015; correct rounding gives 0.020014), so allow one unit of the 6th decimal.
  const double omega[] = {640.5, 339.6, 222.4, 167.1};
  const double tau[] = {0.005627, 0.020015, 0.046667, 0.082666};
  for (int i = 0; i < 4; ++i) CHECK(std::abs(drag_damping_time(omega[i], 0.0085) - tau[i]) <= 1e-6);
  // Table 5's percentages need CFD-DEM tau = 0.0035/0.0129/0.0211/0.0397 against the rounded
  // eq. 3 column 0.0056/0.0200/0.0467/0.0827: 37.5, 35.5, 54.8, 52.0 % (paper; printed to 0.1 %).
  const double rounded[] = {0.0056, 0.0200, 0.0467, 0.0827}, fitted[] = {0.0035, 0.0129, 0.0211, 0.0397};
  const double percent[] = {37.5, 35.5, 54.8, 52.0};
  for (int i = 0; i < 4; ++i) CHECK(std::abs(100.0 * (rounded[i] - fitted[i]) / rounded[i] - percent[i]) < 0.05);
  // SPEC §2: catalyst (U_mf 0.01) at h = 0.4 m, T = 0.11 s -> 0.60 s (measured 0.06 s).
  CHECK(std::abs(drag_damping_time(2.0 * pi / 0.11, 0.01) - 0.60) < 0.005);
  CHECK_THROWS_AS(drag_damping_time(0.0, 0.0085), InvalidParameter);
  CHECK_THROWS_AS(drag_damping_time(100.0, -1.0), InvalidParameter);
}

TEST_CASE("eq. 23 printed, corrected and drag-subtracted forms reproduce SPEC §10.3", "[analysis][damping]") {
  // SPEC §10.3 prints one decimal: tolerance 0.05 Pa s.
  const double h[] = {0.049, 0.098, 0.147, 0.196}, omega[] = {640.5, 339.6, 222.4, 167.1};
  const double tau[] = {0.0055, 0.0129, 0.0211, 0.0397};
  const double printed[] = {176.9, 301.7, 415.1, 392.2}, corrected[] = {353.9, 603.5, 830.1, 784.4};
  const double subtracted[] = {8.0, 214.5, 454.8, 407.7};
  for (int i = 0; i < 4; ++i) {
    INFO("case " << i + 1);
    CHECK(std::abs(particle_viscosity_printed(1000.0, tau[i], h[i]) - printed[i]) <= 0.05);
    CHECK(std::abs(particle_viscosity_corrected(1000.0, tau[i], h[i]) - corrected[i]) <= 0.05);
    CHECK(std::abs(particle_viscosity_drag_subtracted(1000.0, tau[i], h[i], omega[i], 0.0085) - subtracted[i]) <= 0.05);
  }
  // Case 1 with Table 5's tau = 0.0035: 278.0 (printed), 556.1 (corrected), 210.2 (subtracted).
  CHECK(std::abs(particle_viscosity_printed(1000.0, 0.0035, 0.049) - 278.0) <= 0.05);
  CHECK(std::abs(particle_viscosity_corrected(1000.0, 0.0035, 0.049) - 556.1) <= 0.05);
  CHECK(std::abs(particle_viscosity_drag_subtracted(1000.0, 0.0035, 0.049, 640.5, 0.0085) - 210.2) <= 0.05);
  // SPEC §0 item 13: 503.9 Pa s at h = 0.196 needs tau = 0.0309 s, or h = 0.222 m with tau = 0.0397 s.
  CHECK(std::abs(damping_time_for_printed_viscosity(1000.0, 503.9, 0.196) - 0.0309) < 5e-5);
  CHECK(std::abs(height_for_printed_viscosity(1000.0, 503.9, 0.0397) - 0.222) < 5e-4);
  // Drag-subtracted is zero when all damping is drag (tau = eq. 3).
  CHECK(std::abs(particle_viscosity_drag_subtracted(1000.0, drag_damping_time(300.0, 0.0085), 0.1, 300.0, 0.0085)) <
        1e-9);
  CHECK_THROWS_AS(particle_viscosity_printed(1000.0, 0.0, 0.1), InvalidParameter);
  CHECK_THROWS_AS(quarter_wavenumber(0.0), InvalidParameter);
}

TEST_CASE("every Table 6 row checked against its inputs", "[analysis][damping][table6]") {
  const io::CsvText table = io::read_csv_text(std::string(FLUIDBED_SOURCE_DIR) + "/data/roy1990_table6.csv");
  const auto col = [&](const char* name) { return table.column_index(name); };
  int roy_rows = 0, cfd_rows = 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    ViscosityRow row;
    row.label = table.rows[r][col("material")];
    row.bed_height = table.number(r, col("height_m"));
    row.period = table.number(r, col("period_s"));
    row.damping_time = table.number(r, col("damping_time_s"));
    row.particle_density = table.number(r, col("particle_density_kg_m3"));
    row.minimum_fluidization_velocity = table.number(r, col("U_mf_m_s"));
    row.reported_viscosity = table.number(r, col("particle_viscosity_Pa_s"));
    const ViscosityCheck check = check_viscosity_row(row);
    INFO(row.label << " h = " << row.bed_height << ": recomputed " << check.printed << ", paper "
                   << row.reported_viscosity);
    if (row.label != "CFD-DEM") {
      // SPEC §10.3: all 21 Roy et al. rows reproduce to +-0.1 Pa s; the table rounds to 0.1, so 0.05 + a
      // margin for rounding of the inputs is the real bound: require 0.06.
      ++roy_rows;
      CHECK(check.agrees);
      CHECK(std::abs(check.difference) <= 0.06);
      // SPEC §2: eq. 3 predicts roughly 10x the measured damping time (at least 1.9x for every row).
      CHECK(check.eq3_damping_time > 1.9 * row.damping_time);
    } else {
      ++cfd_rows;
      // SPEC §0 items 12 and 13: case 1 (h 0.049) and case 4 (h 0.196) disagree with their inputs.
      const bool expected_bad = std::abs(row.bed_height - 0.049) < 1e-9 || std::abs(row.bed_height - 0.196) < 1e-9;
      CHECK(check.agrees == !expected_bad);
      if (std::abs(row.bed_height - 0.049) < 1e-9) CHECK(std::abs(check.damping_time_needed - 0.0035) < 5e-5);
    }
  }
  CHECK(roy_rows == 21);
  CHECK(cfd_rows == 4);
}
