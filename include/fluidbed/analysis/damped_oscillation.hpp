// One-signal tools that give the standing-wave fit its starting point, usable on their own:
// the dominant angular frequency of a sampled signal (peak of the periodogram
// |sum_i x_i exp(-i omega t_i)|^2, any sampling, refined by golden-section search), and a
// least-squares fit of a damped cosine x(t) = exp(-gamma t') (a cos(omega t') - b sin(omega t')),
// t' = t - t0 (decay rate from a grid + golden search with omega fixed, then
// Levenberg-Marquardt on all four parameters). Amplitude sqrt(a^2+b^2), phase atan2(b, a).
// Tested in tests/unit/analysis/damped_oscillation_test.cpp.
#pragma once

#include <fluidbed/analysis/levenberg_marquardt.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace fluidbed::analysis {

namespace detail {

// Golden-section search for the minimum of f on [lo, hi].
template <class F>
real golden_minimum(const F& f, real lo, real hi, int iterations = 60) {
  const real g = 0.5 * (std::sqrt(5.0) - 1.0);
  real x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < iterations && hi - lo > 1e-14 * (std::abs(lo) + std::abs(hi)); ++i) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  return f1 < f2 ? x1 : x2;
}

inline real median_spacing(const Eigen::VectorXd& t) {
  std::vector<real> dt(static_cast<std::size_t>(t.size() - 1));
  for (Index i = 0; i + 1 < t.size(); ++i) dt[std::size_t(i)] = t(i + 1) - t(i);
  std::nth_element(dt.begin(), dt.begin() + long(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

}  // namespace detail

// |sum_i x_i exp(-i omega t_i)|^2.
inline real periodogram(const Eigen::VectorXd& t, const Eigen::VectorXd& x, real omega) {
  std::complex<real> sum = 0.0;
  for (Index i = 0; i < t.size(); ++i) sum += x(i) * std::polar(1.0, -omega * t(i));
  return std::norm(sum);
}

// The omega in [omega_min, omega_max] maximising the periodogram: a grid with spacing
// 2 pi / (oversampling * T_span), then golden-section refinement around the best node.
// NaN bounds default to [pi / T_span, pi / median(dt)] (half a cycle in the record, Nyquist).
inline real dominant_angular_frequency(const Eigen::VectorXd& t, const Eigen::VectorXd& x,
                                       real omega_min = std::nan(""), real omega_max = std::nan(""),
                                       int oversampling = 10) {
  if (t.size() != x.size() || t.size() < 4)
    throw InvalidParameter("samples for a periodogram", double(t.size()), "[4, inf) with equal lengths");
  const real span = t(t.size() - 1) - t(0);
  require_positive("time span", span);
  if (std::isnan(omega_min)) omega_min = pi / span;
  if (std::isnan(omega_max)) omega_max = pi / detail::median_spacing(t);
  require_positive("omega_min", omega_min);
  if (!(omega_max > omega_min)) throw InvalidParameter("omega_max", omega_max, "(omega_min, inf)");
  if (oversampling < 1) throw InvalidParameter("oversampling", oversampling, "[1, inf)");
  // Long records are bin-averaged to at most 4096 samples for the grid scan (a low-pass that
  // barely touches the frequencies below the new Nyquist limit); the refinement uses all samples.
  const Index bins = std::min<Index>(t.size(), 4096);
  Eigen::VectorXd tb = Eigen::VectorXd::Zero(bins), xb = Eigen::VectorXd::Zero(bins);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(bins);
  for (Index i = 0; i < t.size(); ++i) {
    const Index k = std::min<Index>(bins - 1, i * bins / t.size());
    tb(k) += t(i), xb(k) += x(i), count(k) += 1.0;
  }
  tb = tb.cwiseQuotient(count), xb = xb.cwiseQuotient(count);
  if (bins < t.size()) omega_max = std::min(omega_max, pi / detail::median_spacing(tb));
  if (!(omega_max > omega_min)) throw InvalidParameter("omega_max after binning", omega_max, "(omega_min, inf)");
  const real step = 2.0 * pi / (oversampling * span);
  const Index nodes = static_cast<Index>(std::ceil((omega_max - omega_min) / step)) + 1;
  // Sums by recurrence over the nodes for each sample: z_k = exp(-i (omega_min + k step) t).
  std::vector<std::complex<real>> sums(static_cast<std::size_t>(nodes), 0.0);
  const real t_ref = t(0);  // shift time: keeps phases small, |P| unchanged
  for (Index i = 0; i < bins; ++i) {
    const real ti = tb(i) - t_ref;
    std::complex<real> z = xb(i) * std::polar(1.0, -omega_min * ti);
    const std::complex<real> rot = std::polar(1.0, -step * ti);
    for (Index k = 0; k < nodes; ++k) {
      sums[std::size_t(k)] += z;
      z *= rot;
    }
  }
  Index best = 0;
  for (Index k = 1; k < nodes; ++k)
    if (std::norm(sums[std::size_t(k)]) > std::norm(sums[std::size_t(best)])) best = k;
  const real lo = std::max(omega_min, omega_min + (real(best) - 1.0) * step);
  const real hi = std::min(omega_max, omega_min + (real(best) + 1.0) * step);
  return detail::golden_minimum([&](real w) { return -periodogram(t, x, w); }, lo, hi);
}

struct DampedCosine {
  real a = 0.0, b = 0.0;       // x = exp(-gamma t') (a cos(omega t') - b sin(omega t'))
  real decay_rate = 0.0;       // gamma [1/s]
  real omega = 0.0;            // [rad/s]
  real time_origin = 0.0;      // t0 [s]
  real ssr = 0.0;              // sum of squared residuals
  bool converged = false;
  real amplitude() const { return std::hypot(a, b); }
  real phase() const { return std::atan2(b, a); }
  real operator()(real t) const {
    const real tp = t - time_origin;
    return std::exp(-decay_rate * tp) * (a * std::cos(omega * tp) - b * std::sin(omega * tp));
  }
};

namespace detail {

// Best (a, b) for fixed gamma, omega; returns the residual sum of squares.
inline real damped_cosine_linear(const Eigen::VectorXd& tp, const Eigen::VectorXd& x, real gamma, real omega, real& a,
                                 real& b) {
  const Eigen::ArrayXd e = (-gamma * tp.array()).exp();
  const Eigen::VectorXd u = (e * (omega * tp.array()).cos()).matrix(), v = (-e * (omega * tp.array()).sin()).matrix();
  const real uu = u.squaredNorm(), vv = v.squaredNorm(), uv = u.dot(v), ux = u.dot(x), vx = v.dot(x);
  const real det = uu * vv - uv * uv;
  if (!(det > 1e-300)) {
    a = b = 0.0;
    return x.squaredNorm();
  }
  a = (vv * ux - uv * vx) / det;
  b = (uu * vx - uv * ux) / det;
  return (x - a * u - b * v).squaredNorm();
}

struct DampedCosineProblem {
  const Eigen::VectorXd& tp;
  const Eigen::VectorXd& x;
  Eigen::VectorXd residual(const Eigen::VectorXd& p, Eigen::MatrixXd* jac) const {
    const Eigen::ArrayXd e = (-p(2) * tp.array()).exp(), c = (p(3) * tp.array()).cos(), s = (p(3) * tp.array()).sin();
    const Eigen::ArrayXd m = e * (p(0) * c - p(1) * s);
    if (jac) {
      jac->resize(tp.size(), 4);
      jac->col(0) = (e * c).matrix();
      jac->col(1) = (-e * s).matrix();
      jac->col(2) = (-tp.array() * m).matrix();
      jac->col(3) = (-tp.array() * e * (p(0) * s + p(1) * c)).matrix();
    }
    return m.matrix() - x;
  }
  void operator()(const Eigen::VectorXd& p, NormalEquations& ne) const {
    Eigen::MatrixXd jac;
    const Eigen::VectorXd r = residual(p, &jac);
    ne.add_block(r, jac);
  }
  real cost(const Eigen::VectorXd& p) const { return residual(p, nullptr).squaredNorm(); }
};

}  // namespace detail

// Fits a damped cosine to (t, x) with the time origin t0, starting from omega_guess.
inline DampedCosine fit_damped_cosine(const Eigen::VectorXd& t, const Eigen::VectorXd& x, real time_origin,
                                      real omega_guess, const LevenbergMarquardtOptions& options = {}) {
  if (t.size() != x.size() || t.size() < 5)
    throw InvalidParameter("samples for a damped-cosine fit", double(t.size()), "[5, inf) with equal lengths");
  require_positive("omega guess", omega_guess);
  require_finite("time origin", time_origin);
  const Eigen::VectorXd tp = t.array() - time_origin;
  const real span = t(t.size() - 1) - t(0);
  require_positive("time span", span);
  // Decay rate: the grid 0 and 0.02/T ... 200/T (geometric), then golden search between neighbours.
  std::vector<real> grid{0.0};
  for (int k = 0; k <= 60; ++k) grid.push_back(0.02 / span * std::pow(1e4, k / 60.0));
  real a = 0.0, b = 0.0;
  std::size_t best = 0;
  real best_ssr = std::numeric_limits<real>::infinity();
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const real s = detail::damped_cosine_linear(tp, x, grid[k], omega_guess, a, b);
    if (s < best_ssr) best_ssr = s, best = k;
  }
  const real lo = grid[best == 0 ? 0 : best - 1], hi = grid[std::min(best + 1, grid.size() - 1)];
  const real gamma = detail::golden_minimum(
      [&](real g) { return detail::damped_cosine_linear(tp, x, g, omega_guess, a, b); }, lo, hi);
  detail::damped_cosine_linear(tp, x, gamma, omega_guess, a, b);
  Eigen::VectorXd p(4);
  p << a, b, gamma, omega_guess;
  detail::DampedCosineProblem problem{tp, x};
  const LevenbergMarquardtResult r = levenberg_marquardt(problem, p, options);
  DampedCosine out;
  out.a = r.x(0), out.b = r.x(1), out.decay_rate = r.x(2), out.omega = r.x(3);
  if (out.omega < 0) out.omega = -out.omega, out.b = -out.b;  // cos(-w t + f) = cos(w t - f)
  out.time_origin = time_origin;
  out.ssr = r.ssr;
  out.converged = r.converged;
  return out;
}

}  // namespace fluidbed::analysis
