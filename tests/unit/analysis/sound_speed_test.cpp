// Speed of sound three ways (analysis/sound_speed.hpp) against SPEC §1 and §10.2.
#include <fluidbed/analysis/sound_speed.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::analysis;
using Catch::Matchers::WithinRel;

namespace {
MixtureSoundSpeed::Params paper_gas() { return {1.13, 298.15, 1000.0, 287.0}; }
}  // namespace

TEST_CASE("eq. 2 reproduces the SPEC §1 reference table", "[analysis][sound_speed]") {
  // SPEC prints 3-4 decimals: the tolerance is half a unit of the last printed digit.
  const MixtureSoundSpeed bed(paper_gas());
  CHECK(std::abs(bed(0.40) - 20.0645) <= 5e-5);
  CHECK(std::abs(bed(0.425) - 19.883) <= 5e-4);
  CHECK(std::abs(bed(0.50) - 19.655) <= 5e-4);
  CHECK(std::abs(mixture_sound_speed(0.4, {1.24, 298.0, 3500.0, 287.0}) - 11.2349) <= 5e-5);
  CHECK(std::abs(mixture_sound_speed(0.4, {1.20, 298.15, 1000.0, 287.0}) - 20.676) <= 5e-4);
  // p = 1e5 Pa exactly with rho_g = 1.13: T chosen so that rho_g R T = 1e5.
  CHECK(std::abs(mixture_sound_speed(0.4, {1.13, 1e5 / (1.13 * 287.0), 1000.0, 287.0}) - 20.405) <= 5e-4);
  // eps = 1: the isothermal gas speed sqrt(R T) = 292.52 m/s (SPEC §9).
  CHECK(std::abs(bed(1.0) - 292.52) <= 5e-3);
}

TEST_CASE("eq. 2 minimum and the voidages for a given speed", "[analysis][sound_speed]") {
  const MixtureSoundSpeed bed(paper_gas());
  // The exact minimum sits at eps* = rho_s/(2(rho_s - rho_g)) ~ 0.5006; eq. 2 there equals the closed form.
  CHECK_THAT(bed.minimum(), WithinRel(bed(bed.minimum_voidage()), 1e-13));
  CHECK(bed(bed.minimum_voidage() - 1e-3) > bed.minimum());
  CHECK(bed(bed.minimum_voidage() + 1e-3) > bed.minimum());
  // 2 sqrt(p/rho_s) is the rho_g << rho_s limit: relative difference (1 - rho_g/rho_s)^(1/2) - 1 ~ -5.7e-4.
  CHECK_THAT(bed.minimum(), WithinRel(2.0 * std::sqrt(bed.pressure() / 1000.0), 6e-4));
  CHECK_THAT(bed.minimum(), WithinRel(19.655, 1e-3));
  // SPEC §0 item 16: 16.0 m/s at 1 atm for rho_s = 1580 (Bi et al.'s 10 m/s is impossible).
  const MixtureSoundSpeed powder({1.2, 101325.0 / (1.2 * 287.0), 1580.0, 287.0});
  CHECK_THAT(powder.minimum(), WithinRel(16.0, 3e-3));
  // SPEC §1: 20.7 m/s with rho_g 1.13 needs eps = 0.34356 or 0.65757.
  const auto eps = bed.voidages_for(20.7);
  CHECK(std::abs(eps[0] - 0.34356) <= 5e-6);
  CHECK(std::abs(eps[1] - 0.65757) <= 5e-6);
  CHECK_THAT(bed(eps[0]), WithinRel(20.7, 1e-12));
  CHECK_THROWS_AS(bed.voidages_for(15.0), InvalidParameter);  // below the minimum
  CHECK_THROWS_AS(bed(0.0), InvalidParameter);
  CHECK_THROWS_AS(bed(1.2), InvalidParameter);
  CHECK_THROWS_AS(MixtureSoundSpeed({-1.0, 298.15, 1000.0, 287.0}), InvalidParameter);
}

TEST_CASE("speeds from the fitted wave reproduce SPEC §10.2 (Table 3 inputs)", "[analysis][sound_speed]") {
  struct Row { double h, P0, Up0, omega, from_omega, impedance, eq22_040, eps_implied, table4_col3, period; };
  // SPEC §10.2: 2 omega h/pi, P0/(rho_p Up0), eq. 22 at eps 0.40, eps implied by Table 4 col. 3 (paper values
  // 21.8, 21.4, 22.3, 21.3), 2 pi/omega. Rounded to the printed digits: tolerance = half the last digit.
  const Row rows[] = {{0.049, 3893, 0.298, 640.5, 19.980, 13.064, 21.773, 0.4007, 21.8, 0.009810},
                      {0.098, 1962, 0.153, 339.6, 21.187, 12.824, 21.373, 0.4008, 21.4, 0.018502},
                      {0.147, 1371, 0.107, 222.4, 20.813, 12.813, 21.355, 0.4254, 22.3, 0.028252},
                      {0.196, 1025, 0.0804, 167.1, 20.850, 12.749, 21.248, 0.4015, 21.3, 0.037601}};
  for (const auto& r : rows) {
    INFO("h = " << r.h);
    CHECK(std::abs(speed_from_frequency(r.omega, r.h) - r.from_omega) <= 5e-4);
    CHECK(std::abs(r.P0 / (1000.0 * r.Up0) - r.impedance) <= 5e-4);
    CHECK(std::abs(speed_from_impedance(r.P0, r.Up0, 0.40, 1000.0) - r.eq22_040) <= 5e-4);
    CHECK(std::abs(voidage_from_impedance(r.P0, r.Up0, 1000.0, r.table4_col3) - r.eps_implied) <= 5e-5);
    CHECK(std::abs(period_from_frequency(r.omega) - r.period) <= 5e-7);
    CHECK_THAT(quarter_wave_frequency(speed_from_frequency(r.omega, r.h), r.h), WithinRel(r.omega, 1e-14));
  }
  // Table 4 percentages (relative to 20.7): SPEC §0 item 15 gives 2.4 % and 0.7 % for cases 2 and 4.
  CHECK(std::abs(percent_difference(speed_from_frequency(339.6, 0.098), 20.7) - 2.4) < 0.05);
  CHECK(std::abs(percent_difference(speed_from_frequency(167.1, 0.196), 20.7) - 0.7) < 0.05);
  // Including the gas in rho_m lowers eq. 22 by the factor (1-eps) rho_p / rho_m.
  CHECK_THAT(speed_from_impedance(3893, 0.298, 0.4, 1000.0, 1.13),
             WithinRel(21.773 * 600.0 / (600.0 + 0.4 * 1.13), 3e-5));
  CHECK_THROWS_AS(speed_from_frequency(-1.0, 0.1), InvalidParameter);
  CHECK_THROWS_AS(speed_from_impedance(1.0, 0.0, 0.4, 1000.0), InvalidParameter);
}

TEST_CASE("the damped-wave estimator recovers u_s from omega and tau of the damped wave equation", "[analysis][sound_speed]") {
  // p_tt = u_s^2 p_yy + D p_yyt, mode cos(k y): s^2 + D k^2 s + (u_s k)^2 = 0, so
  // s = -D k^2/2 +- i sqrt((u_s k)^2 - (D k^2/2)^2): omega and tau from the roots, u_s back to round-off.
  const double us = 19.87, h = 0.0498, k = pi / (2.0 * h);
  for (double D : {0.0, 0.2, 0.6, 1.1}) {  // [m^2/s]: D k^2/2 from 0 to 0.87 u_s k (omega tau from inf to 0.6)
    const double decay = 0.5 * D * k * k, omega = std::sqrt(us * us * k * k - decay * decay);
    const double tau = decay > 0.0 ? 1.0 / decay : 1e300;
    CHECK_THAT(speed_from_damped_frequency(omega, tau, h), WithinRel(us, 1e-12));
    CHECK(speed_from_frequency(omega, h) <= us);  // the paper's estimator reads low
  }
  CHECK_THROWS_AS(speed_from_damped_frequency(600.0, 0.0, h), InvalidParameter);
}
