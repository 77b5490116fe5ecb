// Levenberg-Marquardt solver (analysis/levenberg_marquardt.hpp): a classic non-linear problem, and a linear
// problem whose solution and covariance are known in closed form.
#include <fluidbed/analysis/levenberg_marquardt.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed;
using namespace fluidbed::analysis;

namespace {

// Rosenbrock as least squares: r = (10 (x2 - x1^2), 1 - x1), minimum S = 0 at (1, 1).
struct Rosenbrock {
  Eigen::Vector2d r(const Eigen::VectorXd& x) const { return {10.0 * (x(1) - x(0) * x(0)), 1.0 - x(0)}; }
  void operator()(const Eigen::VectorXd& x, NormalEquations& ne) const {
    Eigen::MatrixXd J(2, 2);
    J << -20.0 * x(0), 10.0, -1.0, 0.0;
    ne.add_block(r(x), J);
  }
  double cost(const Eigen::VectorXd& x) const { return r(x).squaredNorm(); }
};

// Straight line y = p0 + p1 t through fixed data, residual-by-residual accumulation.
struct Line {
  Eigen::VectorXd t, y;
  void operator()(const Eigen::VectorXd& p, NormalEquations& ne) const {
    for (Index i = 0; i < t.size(); ++i) ne.add(p(0) + p(1) * t(i) - y(i), Eigen::Vector2d(1.0, t(i)));
  }
  double cost(const Eigen::VectorXd& p) const { return ((p(0) + p(1) * t.array()) - y.array()).matrix().squaredNorm(); }
};

}  // namespace

TEST_CASE("LM finds the Rosenbrock minimum from the standard start", "[analysis][lm]") {
  Eigen::VectorXd x0(2);
  x0 << -1.2, 1.0;
  const auto r = levenberg_marquardt(Rosenbrock{}, x0);
  CHECK(r.converged);
  // Zero-residual problem: Gauss-Newton converges quadratically, so 1e-8 is loose.
  CHECK(std::abs(r.x(0) - 1.0) < 1e-8);
  CHECK(std::abs(r.x(1) - 1.0) < 1e-8);
  CHECK(r.ssr < 1e-16);
}

TEST_CASE("LM on a linear problem gives the least-squares solution and covariance", "[analysis][lm]") {
  Line line;
  line.t = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
  line.y.resize(11);
  // Deterministic 'noise' with zero mean and no correlation with t would still leave a residual; any values do.
  const double wiggle[11] = {0.3, -0.1, 0.2, -0.4, 0.1, 0.0, -0.2, 0.5, -0.3, 0.1, -0.2};
  for (int i = 0; i < 11; ++i) line.y(i) = 2.0 - 3.0 * line.t(i) + wiggle[i];
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2);
  const auto r = levenberg_marquardt(line, x0);
  CHECK(r.converged);
  // Closed form by QR of the design matrix X = [1, t].
  Eigen::MatrixXd X(11, 2);
  X.col(0).setOnes();
  X.col(1) = line.t;
  const Eigen::VectorXd exact = X.colPivHouseholderQr().solve(line.y);
  CHECK((r.x - exact).norm() < 1e-10);
  const double s2 = (X * exact - line.y).squaredNorm() / (11 - 2);
  const Eigen::MatrixXd cov = s2 * (X.transpose() * X).inverse();
  CHECK((r.covariance() - cov).norm() < 1e-10 * cov.norm());
  // Eliminated parameters reduce the degrees of freedom: s^2 scales by (11-2)/(11-2-3).
  CHECK((r.covariance(3) - cov * 9.0 / 6.0).norm() < 1e-10 * cov.norm());
}

TEST_CASE("a parameter the data do not see has infinite variance", "[analysis][lm]") {
  struct Blind {
    void operator()(const Eigen::VectorXd& x, NormalEquations& ne) const {
      Eigen::MatrixXd J(3, 2);
      J << 1.0, 0.0, 1.0, 0.0, 1.0, 0.0;
      ne.add_block((x(0) - Eigen::Vector3d(1.0, 2.0, 3.0).array()).matrix(), J);
    }
    double cost(const Eigen::VectorXd& x) const { return (x(0) - Eigen::Vector3d(1.0, 2.0, 3.0).array()).square().sum(); }
  };
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2);
  const auto r = levenberg_marquardt(Blind{}, x0);
  CHECK(std::abs(r.x(0) - 2.0) < 1e-10);
  CHECK(std::isinf(r.covariance()(1, 1)));
}
