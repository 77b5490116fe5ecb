// The conserved -> primitive kernel: values, the bad-state flag, and the bit-pattern max/min.
#include <fluidbed/fluid/gas_fields.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::fluid;

namespace {
struct Line {
  std::vector<double> eps, mass, mx, my, mz, rho, ux, uy, uz, e;
  explicit Line(int n) : eps(n, 0.5), mass(n, 0.6), mx(n, 0.0), my(n, 0.0), mz(n, 0.0), rho(n), ux(n), uy(n), uz(n), e(n) {}
  int run(double& speed2, double& rho_min) {
    std::int64_t s = 0, r = std::numeric_limits<std::int64_t>::max();
    const int bad = unpack_conserved(Index(eps.size()), eps.data(), mass.data(), mx.data(), my.data(), mz.data(), rho.data(),
                                     ux.data(), uy.data(), uz.data(), e.data(), s, r);
    std::memcpy(&speed2, &s, sizeof s);
    std::memcpy(&rho_min, &r, sizeof r);
    return bad;
  }
};
}  // namespace

TEST_CASE("unpack gives rho = (eps rho)/eps, u = (eps rho u)/(eps rho), max |u|^2 and min rho", "[fluid][fields]") {
  Line line(37);  // odd length: vector body and remainder
  for (int i = 0; i < 37; ++i) {
    line.eps[i] = 0.4 + 0.01 * i;
    line.mass[i] = 0.5 + 0.003 * i;
    line.mx[i] = line.mass[i] * (0.1 * i - 1.0);
    line.my[i] = -line.mass[i] * 0.2;
    line.mz[i] = line.mass[i] * 0.05 * i;
  }
  double speed2 = 0, rho_min = 0;
  CHECK(line.run(speed2, rho_min) == 0);
  double expect_speed2 = 0, expect_rho = 1e300;
  for (int i = 0; i < 37; ++i) {
    CHECK(line.rho[i] == Approx(line.mass[i] / line.eps[i]).epsilon(1e-15));
    CHECK(line.ux[i] == Approx(0.1 * i - 1.0).margin(1e-15));
    CHECK(line.e[i] == line.eps[i]);
    const double u2 = std::pow(0.1 * i - 1.0, 2) + 0.04 + std::pow(0.05 * i, 2);
    expect_speed2 = std::max(expect_speed2, u2);
    expect_rho = std::min(expect_rho, line.mass[i] / line.eps[i]);
  }
  CHECK(speed2 == Approx(expect_speed2).epsilon(1e-14));
  CHECK(rho_min == Approx(expect_rho).epsilon(1e-15));
}

TEST_CASE("unpack flags bad voidage, density and velocity", "[fluid][fields]") {
  double s, r;
  for (int which = 0; which < 5; ++which) {
    Line line(20);
    if (which == 0) line.eps[7] = 0.0;
    if (which == 1) line.eps[7] = 1.0000001;
    if (which == 2) line.mass[19] = -1e-9;
    if (which == 3) line.my[3] = std::nan("");
    if (which == 4) line.mz[0] = std::numeric_limits<double>::infinity();
    CHECK(line.run(s, r) != 0);
  }
  Line ok(20);
  ok.eps.assign(20, 1.0);  // eps = 1 is allowed
  CHECK(ok.run(s, r) == 0);
}
