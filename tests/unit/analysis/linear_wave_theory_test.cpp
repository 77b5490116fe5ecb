// Linear two-phase theory of the standing wave (analysis/linear_wave_theory.hpp) against SPEC §2,
// §3.3 and §12.3, plus the exact strong-drag closed forms.
#include <fluidbed/analysis/damping.hpp>
#include <fluidbed/analysis/linear_wave_theory.hpp>
#include <fluidbed/analysis/sound_speed.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::analysis;
using Catch::Matchers::WithinRel;

namespace {

// Beetstra, van der Hoef & Kuipers (2007) eq. 16 in SPEC §4's F form, written here from the SPEC
// so that this test does not depend on the drag headers: beta = 18 mu eps (1-eps) F / d^2.
double beetstra_beta(double eps, double Re, double mu, double d) {
  const double phi = 1.0 - eps;
  const double F = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi)) +
                   0.413 * Re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * phi * eps + 8.4 * std::pow(Re, -0.343)) /
                       (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(Re, -(1.0 + 4.0 * phi) / 2.0));
  return 18.0 * mu * eps * phi * F / (d * d);
}

// The SPEC §12.3 inputs: Table 1 gas (rho_g 1.13, T 298.15, R 287), rho_p 1000, eps 0.40, d 150 um,
// mu 1.8e-5, Beetstra beta at the superficial Re of U = U_mf = 0.0085 m/s (Re = 0.080; beta is flat in Re there).
LinearBedModel::Params spec_bed(Coupling coupling = Coupling::model_a) {
  LinearBedModel::Params p;
  p.voidage = 0.40;
  p.gas_density = 1.13;
  p.gas_temperature = 298.15;
  p.gas_constant = 287.0;
  p.particle_density = 1000.0;
  p.drag_coefficient = beetstra_beta(0.40, 1.13 * 150e-6 * 0.0085 / 1.8e-5, 1.8e-5, 150e-6);
  p.coupling = coupling;
  return p;
}

}  // namespace

TEST_CASE("the local Beetstra beta matches SPEC §4", "[analysis][linear_theory]") {
  // F_Beetstra(0.4, 0.1) = 37.8460 (4 decimals), beta(0.4, Re 0.08) = 1.308e5 (4 digits).
  const double mu = 1.8e-5, d = 150e-6;
  CHECK_THAT(beetstra_beta(0.4, 0.1, mu, d) * d * d / (18.0 * mu * 0.4 * 0.6), WithinRel(37.8460, 2e-6));
  CHECK_THAT(spec_bed().drag_coefficient, WithinRel(1.308e5, 4e-4));
}

TEST_CASE("linear theory gives the SPEC §12.3 frequencies and SPEC §2 damping", "[analysis][linear_theory]") {
  const LinearBedModel bed(spec_bed());
  // SPEC §12.3: 625.5, 319.4, 213.8, 160.5 rad/s (printed to 0.1: tolerance 0.05).
  const double h[] = {0.049, 0.098, 0.147, 0.196}, omega[] = {625.5, 319.4, 213.8, 160.5};
  for (int i = 0; i < 4; ++i) {
    const auto m = bed.quarter_wave(h[i]);
    INFO("h = " << h[i] << ": omega = " << m.omega);
    CHECK(m.oscillatory);
    CHECK(std::abs(m.omega - omega[i]) <= 0.05);
    // The strong-drag diffusion limit 1/tau = (p eps/beta) k^2/2 holds to O((omega tau)^-2).
    CHECK_THAT(m.decay_rate, WithinRel(bed.drag_decay_rate(m.wavenumber), 0.01));
  }
  // SPEC §2: tau = 0.00660 s at h = 0.049 against eq. 3's 0.00697 s, evaluated with the same drag law
  // (U_mf from the fluidization balance at this beta, 0.007192 m/s) and the damped omega.
  const double umf = bed.equivalent_minimum_fluidization_velocity();
  CHECK_THAT(umf, WithinRel(0.00719, 1e-3));  // SPEC §11, Beetstra at eps 0.40
  const auto short_bed = bed.quarter_wave(0.049), tall_bed = bed.quarter_wave(0.196);
  CHECK(std::abs(short_bed.damping_time - 0.00660) <= 5e-6);
  CHECK(std::abs(drag_damping_time(short_bed.omega, umf) - 0.00697) <= 5e-6);
  const double diff_short = std::abs(drag_damping_time(short_bed.omega, umf) / short_bed.damping_time - 1.0);
  const double diff_tall = std::abs(drag_damping_time(tall_bed.omega, umf) / tall_bed.damping_time - 1.0);
  CHECK(diff_short < 0.06);  // "within 6 %"
  CHECK(diff_short > 0.05);
  CHECK(diff_tall < 0.002);  // "within 0.2 %"
  // SPEC §3.3 first row: phase speed 20.03 m/s at h = 0.196 (eq. 2: 20.06).
  CHECK(std::abs(tall_bed.phase_speed - 20.03) <= 0.005);
  // Exact limit: without damping the quarter wave is omega = u_s k with u_s of eq. 2.
  const MixtureSoundSpeed eq2({1.13, 298.15, 1000.0, 287.0});
  CHECK_THAT(bed.strong_drag_speed(), WithinRel(eq2(0.40), 1e-13));
  CHECK_THAT(std::abs(tall_bed.rate), WithinRel(eq2(0.40) * tall_bed.wavenumber, 1e-3));
}

TEST_CASE("coupling variants give the SPEC §3.3 phase speeds", "[analysis][linear_theory]") {
  const double eq2 = MixtureSoundSpeed({1.13, 298.15, 1000.0, 287.0})(0.40), eps = 0.40;
  struct Variant { Coupling coupling; double phase_speed, closed_form; };
  // SPEC §3.3 (h = 0.196 m). Phase speeds printed to 0.01 m/s; the printed-drag row is reproduced as
  // 18.355 against SPEC's 18.36 (0.03 %), so that row gets 0.01 (see docs/analysis.md).
  const Variant variants[] = {{Coupling::model_a, 20.03, eq2},
                              {Coupling::printed_drag, 18.36, eq2 * std::sqrt(1.0 - eps * eps)},
                              {Coupling::no_pressure_gradient, 12.64, eq2 * std::sqrt(eps)},
                              {Coupling::paper_literal, 9.76, eq2 * std::sqrt(eps * (1.0 - eps))}};
  for (const auto& v : variants) {
    const LinearBedModel bed(spec_bed(v.coupling));
    const auto m = bed.quarter_wave(0.196);
    INFO("variant " << int(v.coupling) << ": phase speed " << m.phase_speed);
    CHECK(std::abs(m.phase_speed - v.phase_speed) <= (v.coupling == Coupling::printed_drag ? 0.01 : 0.005));
    // The strong-drag closed form is the rho_g -> 0 form of SPEC's to 0.3 % (gas mass 0.08 % of the bed).
    CHECK_THAT(bed.strong_drag_speed(), WithinRel(v.closed_form, 3e-3));
  }
}

TEST_CASE("limits of the dispersion relation", "[analysis][linear_theory]") {
  // No drag: the phases decouple. Gas alone: the cubic's roots are 0 and +-i k a sqrt(...) -> undamped.
  auto p = spec_bed();
  p.drag_coefficient = 0.0;
  const auto m = LinearBedModel(p).mode(10.0);
  CHECK(m.oscillatory);
  CHECK(std::abs(m.decay_rate) < 1e-9 * m.omega);
  // Without drag, model A gas waves travel at a sqrt(1 + rho_p G... ) -- check against the 2x2 determinant
  // directly: s^2 = -(c1/c3) when c2 = c0 = 0.
  const double e = 0.4, phi = 0.6, r0 = 1.13, rp = 1000.0, A = 287.0 * 298.15 * r0 * 100.0;
  const double c1 = A * phi * (r0 * phi + e * rp), c3 = e * r0 * phi * rp;
  CHECK_THAT(m.omega, WithinRel(std::sqrt(c1 / c3), 1e-12));
  // Overdamped in between the decoupled and the strong-drag regimes: for beta = 3e4, k = 100 all three
  // roots are real (-4.906e4, -1.704e4, -319.9 1/s: numpy.roots of the same quartic, a different root finder);
  // the mode is the slowest, omega = 0.
  p.drag_coefficient = 3e4;
  const auto slow = LinearBedModel(p).mode(100.0);
  CHECK_FALSE(slow.oscillatory);
  CHECK(slow.omega == 0.0);
  CHECK_THAT(slow.decay_rate, WithinRel(319.861, 1e-5));
  // Strong drag: still oscillatory, omega -> u_s k = 20.0645 x 100 (eq. 2), damping ~ k^2/beta -> 0.
  p.drag_coefficient = 1e12;
  const auto stiff = LinearBedModel(p).mode(100.0);
  CHECK(stiff.oscillatory);
  CHECK_THAT(stiff.omega, WithinRel(2006.45, 1e-6));
  CHECK_THROWS_AS(LinearBedModel(p).mode(-1.0), InvalidParameter);
  p.voidage = 1.0;
  CHECK_THROWS_AS(LinearBedModel{p}, InvalidParameter);
}
