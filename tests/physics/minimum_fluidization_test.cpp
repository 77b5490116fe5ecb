// Minimum fluidization (SPEC §11), the force partition of model A at minimum fluidization
// (SPEC §3.1, using InterphaseForces on a uniform cell) and the Ergun pressure drop of a fixed
// bed through the whole chain: ExactOverlap weights -> voidage field -> drag reaction on the gas.
#include <fluidbed/coupling/interphase_forces.hpp>
#include <fluidbed/coupling/minimum_fluidization.hpp>
#include <fluidbed/drag/drag_law.hpp>
#include <fluidbed/voidage/exact_overlap.hpp>
#include <fluidbed/voidage/voidage_field.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::coupling;

namespace {

bool within_print(double value, double printed, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::fabs(printed))) - (digits - 1));
  return std::fabs(value - printed) <= 0.5 * unit + 1e-12 * std::fabs(printed);
}

// eps at which U_mf(eps) equals U (U_mf grows with eps for every law here).
template <class Law>
double voidage_for(const Law& law, double U, const FluidizationCase& fc) {
  auto f = [&](double e) { return minimum_fluidization_velocity(law, e, fc) - U; };
  return coupling::detail::bracketed_root(f, 0.2, 0.8, 1e-12);
}

}  // namespace

TEST_CASE("U_mf table of SPEC §11 for four drag laws (d 150 um, rho_p 1000)", "[physics]") {
  const FluidizationCase fc;  // SPEC §11: rho_g 1.13, mu 1.8e-5, g 9.81, d 150 um, rho_p 1000
  const double eps[5] = {0.38, 0.40, 0.42, 0.425, 0.45};
  const double ergun[5] = {0.00722, 0.00870, 0.01041, 0.01088, 0.01349};
  const double beetstra[5] = {0.00598, 0.00719, 0.00859, 0.00898, 0.01110};
  const double di_felice[5] = {0.00715, 0.00906, 0.01135, 0.01198, 0.01559};
  const double wen_yu[5] = {0.00739, 0.00934, 0.01166, 0.01231, 0.01595};
  for (int i = 0; i < 5; ++i) {
    INFO("eps_mf = " << eps[i]);
    // Printed to 3 significant digits (4 for the 0.01xxx entries): half a unit of the last digit.
    const int digits_e = ergun[i] < 0.01 ? 3 : 4;
    CHECK(within_print(minimum_fluidization_velocity(drag::Ergun{}, eps[i], fc), ergun[i], digits_e));
    CHECK(within_print(minimum_fluidization_velocity(drag::Beetstra{}, eps[i], fc), beetstra[i], beetstra[i] < 0.01 ? 3 : 4));
    CHECK(within_print(minimum_fluidization_velocity(drag::DiFelice{}, eps[i], fc), di_felice[i], di_felice[i] < 0.01 ? 3 : 4));
    CHECK(within_print(minimum_fluidization_velocity(drag::WenYu{}, eps[i], fc), wen_yu[i], wen_yu[i] < 0.01 ? 3 : 4));
    // The root satisfies the criterion beta U/eps^2 = (1-eps)(rho_p - rho_g) g to round-off.
    const double U = minimum_fluidization_velocity(drag::Beetstra{}, eps[i], fc);
    const double b = drag::beta(drag::Beetstra{}, eps[i], 1.13 * 150e-6 * U / 1.8e-5, 1.8e-5, 150e-6);
    CHECK(b * U / (eps[i] * eps[i]) == Approx((1 - eps[i]) * (1000 - 1.13) * 9.81).epsilon(1e-12));
  }
  // Wen & Yu's own correlation: Ar = 115.3, Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7 = 0.06975.
  CHECK(within_print(fc.archimedes(), 115.3, 4));
  const double re_mf = std::sqrt(33.7 * 33.7 + 0.0408 * fc.archimedes()) - 33.7;
  CHECK(within_print(re_mf, 0.06975, 4));
  CHECK(within_print(re_mf * 1.8e-5 / (1.13 * 150e-6), 0.00741, 3));
  // Table 1's 0.0085 m/s: Ergun needs eps_mf = 0.3975, Beetstra 0.4187 (printed to 4 decimals).
  CHECK(std::fabs(voidage_for(drag::Ergun{}, 0.0085, fc) - 0.3975) <= 5e-5);
  CHECK(std::fabs(voidage_for(drag::Beetstra{}, 0.0085, fc) - 0.4187) <= 5e-5);
  // fluidized_voidage is the same inverse: SPEC §11's homogeneous expansion at 1.1 U_mf with
  // Beetstra, eps = 0.430 (printed to 3 decimals), and the Table 1 pair above.
  CHECK(std::fabs(fluidized_voidage(drag::Beetstra{}, 1.1 * 0.0085, fc) - 0.430) <= 5e-4);
  CHECK(std::fabs(fluidized_voidage(drag::Ergun{}, 0.0085, fc) - 0.3975) <= 5e-5);
  CHECK_THROWS_WITH(fluidized_voidage(drag::Beetstra{}, 1e-5, fc), Catch::Matchers::Contains("superficial velocity"));
  CHECK_THROWS_AS(fluidized_voidage(drag::Beetstra{}, 5.0, fc), InvalidParameter);  // above v_t: no bed
  // Homogeneous expansion at 1.1 U_mf with Beetstra: eps = 0.430 (SPEC §1, §11).
  CHECK(std::fabs(voidage_for(drag::Beetstra{}, 1.1 * 0.0085, fc) - 0.430) <= 5e-4);
}

TEST_CASE("U_mf of the 1.2 mm particle (SPEC §11, Müller / case B)", "[physics]") {
  FluidizationCase fc;
  fc.diameter = 1.2e-3;
  CHECK(within_print(minimum_fluidization_velocity(drag::Ergun{}, 0.40, fc), 0.364, 3));
  CHECK(within_print(minimum_fluidization_velocity(drag::Beetstra{}, 0.40, fc), 0.341, 3));
  const double re_mf = std::sqrt(33.7 * 33.7 + 0.0408 * fc.archimedes()) - 33.7;
  CHECK(within_print(re_mf * fc.viscosity / (fc.gas_density * fc.diameter), 0.343, 3));
}

TEMPLATE_TEST_CASE("force partition at minimum fluidization (SPEC §3.1) with InterphaseForces", "[physics]",
                   drag::Beetstra, drag::Ergun, drag::DiFelice, drag::WenYu) {
  INFO(TestType::name);
  const double eps = 0.4, d = 150e-6, rho_p = 1000, rho_g = 1.13, g = 9.81;
  const FluidizationCase fc;
  const double U = minimum_fluidization_velocity(TestType{}, eps, fc);
  // One uniform cell at eps 0.4, the particle at rest inside it, gas at the interstitial U/eps,
  // and the pressure gradient that carries the mixture, -dp/dy = rho_m g.
  fluid::Grid grid;
  grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  const Matrix3X x = grid.cell_centre(0, 0, 0), v = Matrix3X::Zero(3, 1);
  const ArrayX r = ArrayX::Constant(1, d / 2);
  voidage::TransferWeights w;
  voidage::ExactOverlap{}.build(grid, x, r, w);
  const ArrayX voidage = ArrayX::Constant(1, eps), rho = ArrayX::Constant(1, rho_g);
  Matrix3X u(3, 1), grad_p(3, 1);
  u.col(0) = Vec3(0, U / eps, 0);
  const double rho_m = (1 - eps) * rho_p + eps * rho_g;
  grad_p.col(0) = Vec3(0, -rho_m * g, 0);
  const GasAtCells gas{&voidage, &rho, &u, &grad_p, 1.8e-5, grid.cell_volume()};
  Matrix3X f = Matrix3X::Zero(3, 1), cell_f = Matrix3X::Zero(3, 1);
  ParticleCouplingParts parts;
  InterphaseForces<TestType>{}.apply(w, gas, v, r, f, cell_f, &parts);

  const double vp = M_PI * d * d * d / 6, m = rho_p * vp;
  const double buoyant_weight = vp * (rho_p - rho_g) * g;  // m g (1 - rho_g/rho_p)
  const double drag_y = parts.drag(1, 0), pressure_y = parts.pressure_gradient(1, 0);
  // Model A: drag carries eps of the buoyant weight (U is a root to 1e-14, hence 1e-10).
  CHECK(drag_y == Approx(eps * buoyant_weight).epsilon(1e-10));
  // -V_p grad p carries (1 - eps) of it plus the hydrostatic buoyancy V_p rho_g g.
  CHECK(pressure_y == Approx((1 - eps) * buoyant_weight + vp * rho_g * g).epsilon(1e-13));
  // So the particle is in equilibrium with gravity: drag + pressure force = m g.
  CHECK(drag_y + pressure_y == Approx(m * g).epsilon(1e-10));
  // SPEC §3.1's numbers: drag 6.93e-9 N, pressure share (1-eps) W_b = 1.039e-8 N, sum W_b = 1.732e-8 N.
  CHECK(within_print(drag_y, 6.93e-9, 3));
  CHECK(within_print(pressure_y - vp * rho_g * g, 1.039e-8, 4));
  CHECK(within_print(drag_y + pressure_y - vp * rho_g * g, 1.732e-8, 4));
  // The gas receives exactly the opposite drag.
  CHECK(cell_f(1, 0) * grid.cell_volume() == Approx(-drag_y).epsilon(1e-14));
}

TEST_CASE("fixed bed: Ergun pressure drop through weights, voidage and drag reaction (SPEC §11)", "[physics]") {
  // A periodic 3x3x3 grid; 4x4x4 particles per cell on a lattice offset from the faces, so the
  // spheres straddle cell faces and every cell holds exactly 64 particle volumes: with lattice
  // spacing s = (V_p/0.6)^(1/3) the exact-overlap voidage is 0.4 in every cell. (The spheres
  // overlap one another; only the volume fraction matters here.)
  const double d = 150e-6, rho_g = 1.13, mu = 1.8e-5, U = 0.005, eps_target = 0.4;
  const double vp = M_PI * d * d * d / 6, s = std::cbrt(vp / (1 - eps_target));
  fluid::Grid grid;
  grid.cells = {3, 3, 3};
  grid.spacing = Vec3::Constant(4 * s);
  grid.periodic = {true, true, true};
  const Index n = 27 * 64;
  Matrix3X x(3, n);
  Index p = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int k = 0; k < 12; ++k) x.col(p++) = s * Vec3(i + 0.3, j + 0.45, k + 0.1);
  const ArrayX r = ArrayX::Constant(n, d / 2);
  voidage::TransferWeights w;
  voidage::ExactOverlap{}.build(grid, x, r, w);
  ArrayX eps;
  REQUIRE(voidage::voidage_field(grid, w, voidage::sphere_volumes(r), eps).ok());
  for (Index c = 0; c < eps.size(); ++c) REQUIRE(eps(c) == Approx(eps_target).epsilon(1e-12));
  // Gas through the fixed bed at superficial U (interstitial U/eps); the pressure gradient does
  // not enter the reaction, so it is left at zero here.
  const ArrayX rho = ArrayX::Constant(27, rho_g);
  Matrix3X u(3, 27), grad_p = Matrix3X::Zero(3, 27);
  u.colwise() = Vec3(0, U / eps_target, 0);
  const GasAtCells gas{&eps, &rho, &u, &grad_p, mu, grid.cell_volume()};
  Matrix3X f = Matrix3X::Zero(3, n), cell_f = Matrix3X::Zero(3, 27);
  InterphaseForces<drag::Ergun>{}.apply(w, gas, Matrix3X::Zero(3, n), r, f, cell_f);
  // Steady gas momentum (model A): 0 = -eps dp/dy + cell_force_density_y.
  const double classical = 150 * std::pow(1 - eps_target, 2) * mu * U / (std::pow(eps_target, 3) * d * d) +
                           1.75 * (1 - eps_target) * rho_g * U * U / (std::pow(eps_target, 3) * d);
  for (Index c = 0; c < 27; ++c) {
    const double dp_dy = cell_f(1, c) / eps(c);
    CHECK(-dp_dy == Approx(classical).epsilon(1e-11));  // eps exact to 1e-12, the rest round-off
    CHECK(std::fabs(-dp_dy - 3378.09) <= 0.005);        // SPEC §11, printed to 6 digits
  }
}
