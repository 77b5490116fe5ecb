// A small dense Levenberg-Marquardt least-squares solver that works from accumulated normal
// equations, so a problem with millions of residuals never stores its Jacobian: minimises
// S(x) = sum_i r_i(x)^2 with steps (J^T J + lambda diag(J^T J)) dx = -J^T r (Marquardt 1963,
// scale-invariant damping) and Nielsen's (1999) update of lambda from the gain ratio.
// At the minimum, cov(x) = s^2 (J^T J)^-1 with s^2 = S / (N - n_eff) (Gauss-Newton estimate for
// independent residuals of equal variance; n_eff counts any parameters eliminated by the caller).
// Tested in tests/unit/analysis/levenberg_marquardt_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace fluidbed::analysis {

// The normal equations of a problem at one point: JtJ = J^T J, Jtr = J^T r, ssr = r^T r.
struct NormalEquations {
  Eigen::MatrixXd JtJ;
  Eigen::VectorXd Jtr;
  real ssr = 0.0;
  Index residuals = 0;

  explicit NormalEquations(Index parameters = 0)
      : JtJ(Eigen::MatrixXd::Zero(parameters, parameters)), Jtr(Eigen::VectorXd::Zero(parameters)) {}

  // Adds one residual r with gradient row g (dr/dx).
  template <class Row>
  void add(real residual, const Row& gradient) {
    JtJ.selfadjointView<Eigen::Lower>().rankUpdate(gradient.matrix());
    Jtr += residual * gradient.matrix();
    ssr += residual * residual;
    ++residuals;
  }
  // Adds a block of residuals r (m) with Jacobian J (m x n).
  void add_block(const Eigen::VectorXd& residual, const Eigen::MatrixXd& jacobian) {
    JtJ.selfadjointView<Eigen::Lower>().rankUpdate(jacobian.transpose());
    Jtr.noalias() += jacobian.transpose() * residual;
    ssr += residual.squaredNorm();
    residuals += residual.size();
  }
  Eigen::MatrixXd full() const { return JtJ.selfadjointView<Eigen::Lower>(); }
};

struct LevenbergMarquardtOptions {
  int max_iterations = 200;
  real relative_step_tolerance = 1e-10;  // stop when |D dx| <= tol (|D x| + tol), D = sqrt(diag JtJ)
  real relative_cost_tolerance = 1e-14;  // stop when an accepted step lowers S by less than tol * S
  real initial_damping = 1e-3;           // lambda_0 (relative to diag JtJ)
};

struct LevenbergMarquardtResult {
  Eigen::VectorXd x;
  real ssr = 0.0;                 // S at x
  Index residuals = 0;            // N
  int iterations = 0;
  bool converged = false;
  std::string stop_reason;
  Eigen::MatrixXd JtJ;            // at x (full symmetric)

  // s^2 (J^T J)^-1 with s^2 = S / (N - n - eliminated). Rank-deficient directions give inf.
  Eigen::MatrixXd covariance(Index eliminated_parameters = 0) const {
    const Index n = x.size();
    const real dof = static_cast<real>(residuals - n - eliminated_parameters);
    const real s2 = dof > 0 ? ssr / dof : std::numeric_limits<real>::infinity();
    // Jacobi-scaled inverse: JtJ = D M D, M has unit diagonal.
    Eigen::VectorXd d = JtJ.diagonal().cwiseMax(0.0).cwiseSqrt();
    Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<real>::infinity());
    if ((d.array() <= 0.0).any()) return cov;
    const Eigen::VectorXd dinv = d.cwiseInverse();
    const Eigen::MatrixXd M = dinv.asDiagonal() * JtJ * dinv.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    const real smallest = eig.eigenvalues().minCoeff();
    if (!(smallest > 1e-14 * eig.eigenvalues().maxCoeff())) return cov;
    cov = dinv.asDiagonal() * eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
          eig.eigenvectors().transpose() * dinv.asDiagonal();
    return s2 * cov;
  }
};

// `problem(x, normal)` fills `normal` (JtJ lower triangle, Jtr, ssr, residuals) at x;
// `problem.cost(x)` returns S(x) alone (cheaper: no Jacobian). r must be model - data or
// data - model consistently with its gradient.
template <class Problem>
LevenbergMarquardtResult levenberg_marquardt(const Problem& problem, Eigen::VectorXd x,
                                             const LevenbergMarquardtOptions& options = {}) {
  const Index n = x.size();
  LevenbergMarquardtResult result;
  NormalEquations ne(n);
  problem(x, ne);
  real lambda = options.initial_damping, nu = 2.0;
  int it = 0;
  for (; it < options.max_iterations; ++it) {
    const Eigen::MatrixXd JtJ = ne.full();
    Eigen::VectorXd d = JtJ.diagonal().cwiseMax(0.0).cwiseSqrt();
    for (Index i = 0; i < n; ++i)
      if (!(d(i) > 0.0)) d(i) = 1.0;  // a parameter the data do not see: keep it fixed
    if (!std::isfinite(ne.ssr)) {
      result.stop_reason = "non-finite residuals";
      break;
    }
    const Eigen::VectorXd g = ne.Jtr.cwiseQuotient(d);  // scaled gradient
    if (g.lpNorm<Eigen::Infinity>() <= 1e-15 * std::sqrt(ne.ssr + 1e-300)) {
      result.converged = true;
      result.stop_reason = "gradient vanishes";
      break;
    }
    Eigen::MatrixXd M = d.cwiseInverse().asDiagonal() * JtJ * d.cwiseInverse().asDiagonal();
    bool accepted = false, small_step = false;
    real new_ssr = 0.0;
    Eigen::VectorXd x_new;
    for (int tries = 0; tries < 60 && !accepted; ++tries) {
      Eigen::MatrixXd A = M;
      A.diagonal().array() += lambda;
      const Eigen::VectorXd z = A.ldlt().solve(-g);
      const Eigen::VectorXd dx = z.cwiseQuotient(d);
      small_step = z.norm() <= options.relative_step_tolerance * (x.cwiseProduct(d).norm() +
                                                                  options.relative_step_tolerance);
      x_new = x + dx;
      new_ssr = problem.cost(x_new);
      // Predicted decrease of the quadratic model: -(2 z.g + z^T M z).
      const real predicted = -(2.0 * z.dot(g) + z.dot(M * z));
      const real rho = predicted > 0 ? (ne.ssr - new_ssr) / predicted : -1.0;
      if (std::isfinite(new_ssr) && new_ssr < ne.ssr && rho > 0) {
        accepted = true;
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
      } else {
        if (small_step) break;
        lambda *= nu;
        nu *= 2.0;
      }
    }
    if (!accepted) {
      result.converged = small_step;
      result.stop_reason = small_step ? "step below tolerance" : "no downhill step found";
      break;
    }
    const real old_ssr = ne.ssr;
    x = x_new;
    ne = NormalEquations(n);
    problem(x, ne);
    if (small_step || old_ssr - ne.ssr <= options.relative_cost_tolerance * old_ssr) {
      result.converged = true;
      result.stop_reason = small_step ? "step below tolerance" : "cost change below tolerance";
      ++it;
      break;
    }
  }
  if (it >= options.max_iterations && result.stop_reason.empty()) result.stop_reason = "iteration limit";
  result.x = x;
  result.ssr = ne.ssr;
  result.residuals = ne.residuals;
  result.iterations = it;
  result.JtJ = ne.full();
  return result;
}

}  // namespace fluidbed::analysis
