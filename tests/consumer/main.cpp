// A consumer built against the installed package: uses the integrator on y' = -y.
#include <fluidbed/integrate/adams_bashforth.hpp>
#include <cmath>
#include <cstdio>

int main() {
  fluidbed::integrate::AdamsBashforth<3> stepper(1);
  Eigen::ArrayXd y(1), rate(1);
  y << 1.0;
  const double dt = 1e-3;
  for (int n = 0; n < 1000; ++n) {
    rate = -y;
    stepper.advance(y, rate, dt);
  }
  const double error = std::abs(y(0) - std::exp(-1.0));
  std::printf("y(1) = %.12f, error %.3e\n", y(0), error);
  return error < 1e-5 ? 0 : 1;
}
