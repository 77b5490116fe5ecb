// The damped standing wave of eqs. (16)-(17) of Khawaja et al. (SPEC §10.1) as a
// least-squares model over probe data, its fit options and result types:
//   pressure            p'(y,t)  = P0  e^{-t'/tau} cos(c y') cos(omega t' + phi_p)
//   particle velocity   u_p'(y,t) = Up0 e^{-t'/tau} sin(c y') cos(omega t' + phi_u)
// with c = pi/(2h) (closed bottom: pressure antinode and velocity node at y' = 0; free top:
// pressure node at y' = h), t' = t - t0 and y' = y - y_bottom. Velocity is positive upwards;
// then a plane standing wave has phi_p - phi_u = +pi/2 (SPEC §10.1). Amplitudes are >= 0,
// phases in (-pi, pi]. Inside the fit the wave is written A e^{-gamma t'} S(c y')
// (a cos(omega t') - b sin(omega t')), a = A cos(phi), b = A sin(phi), gamma = 1/tau, which is
// smooth in every parameter. Used by standing_wave_fit.hpp; tested with it in
// tests/unit/analysis/standing_wave_fit_test.cpp.
#pragma once

#include <fluidbed/analysis/levenberg_marquardt.hpp>
#include <fluidbed/analysis/probe_series.hpp>
#include <fluidbed/core/constants.hpp>
#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace fluidbed::analysis {

enum class SpatialShape {
  cosine,  // pressure: antinode at the bottom, node at y' = h
  sine     // particle velocity: node at the bottom, antinode at y' = h
};

struct StandingWaveFitOptions {
  Detrend detrend = Detrend::linear;  // removed per height, fitted exactly with the wave (probe_series.hpp)
  real time_origin = std::numeric_limits<real>::quiet_NaN();   // t0 [s]; NaN: the first sample (set it to the drop time)
  real bottom = 0.0;                  // y of the closed bottom (distributor) [m]
  real fixed_height = std::numeric_limits<real>::quiet_NaN();  // h [m] held fixed when finite; else fitted
  // Starting values (NaN: found automatically). With refine_guess the automatic search runs
  // near a given value (omega: periodogram within +-30 %; h: profile search within x0.5..x2).
  real omega_guess = std::numeric_limits<real>::quiet_NaN();         // [rad s^-1]
  real damping_time_guess = std::numeric_limits<real>::quiet_NaN();  // [s]
  real height_guess = std::numeric_limits<real>::quiet_NaN();        // [m]
  bool refine_guess = true;
  real omega_min = std::numeric_limits<real>::quiet_NaN();  // periodogram range [rad s^-1]; NaN: pi/T_span
  real omega_max = std::numeric_limits<real>::quiet_NaN();  // NaN: the Nyquist frequency
  LevenbergMarquardtOptions solver;

  void validate() const {
    require_finite("fit bottom", bottom);
    if (!std::isnan(time_origin)) require_finite("fit time origin", time_origin);
    if (!std::isnan(fixed_height)) require_positive("fixed bed height", fixed_height);
    if (!std::isnan(omega_guess)) require_positive("omega guess", omega_guess);
    if (!std::isnan(damping_time_guess)) require_positive("damping time guess", damping_time_guess);
    if (!std::isnan(height_guess)) require_positive("bed height guess", height_guess);
    if (!std::isnan(omega_min)) require_positive("omega_min", omega_min);
    if (!std::isnan(omega_max)) require_positive("omega_max", omega_max);
    if (solver.max_iterations < 1) throw InvalidParameter("solver.max_iterations", solver.max_iterations, "[1, inf)");
  }
};

struct Estimate {
  real value = std::numeric_limits<real>::quiet_NaN();
  real sigma = std::numeric_limits<real>::quiet_NaN();  // one standard deviation (Jacobian estimate)
};

// One field's wave. Covariance order: (amplitude, phase, decay_rate, omega, height).
struct FieldFit {
  SpatialShape shape = SpatialShape::cosine;
  Estimate amplitude;     // P0 [Pa] or Up0 [m s^-1]
  Estimate phase;         // phi [rad]
  Estimate decay_rate;    // gamma = 1/tau [s^-1]
  Estimate damping_time;  // tau [s] (sigma = sigma_gamma / gamma^2)
  Estimate omega;         // [rad s^-1]
  Estimate height;        // h [m] (sigma 0 when held fixed)
  real wavenumber = 0.0;  // c = pi/(2h) [m^-1]
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(5, 5);
  real time_origin = 0.0;     // t0 [s]
  real bottom = 0.0;          // [m]
  bool height_fixed = false;
  Detrend detrend = Detrend::linear;
  real residual_rms = 0.0;        // sqrt(S / dof), the noise level the sigmas assume
  Index samples = 0;              // N
  Index degrees_of_freedom = 0;   // N - fitted parameters - removed trend parameters
  real lag1_autocorrelation = 0;  // of the residuals along time; sigmas assume ~0. For AR(1)
                                  // residuals multiply them by sqrt((1+r)/(1-r)).
  int iterations = 0;
  bool converged = false;
  std::string stop_reason;

  real shape_value(real y) const {
    const real arg = wavenumber * (y - bottom);
    return shape == SpatialShape::cosine ? std::cos(arg) : std::sin(arg);
  }
  // The fitted fluctuation (without the per-height mean/trend).
  real operator()(real t, real y) const {
    const real tp = t - time_origin;
    return amplitude.value * std::exp(-decay_rate.value * tp) * shape_value(y) * std::cos(omega.value * tp + phase.value);
  }
};

namespace detail {

inline real wrap_phase(real phi) {
  real w = std::remainder(phi, 2.0 * pi);  // [-pi, pi]
  if (w <= -pi) w += 2.0 * pi;
  return w;
}

// Probe data ready for fitting: shifted axes and projected (detrended) values.
struct PreparedField {
  Eigen::VectorXd tp;    // t - t0
  Eigen::VectorXd y;     // heights - bottom
  Eigen::MatrixXd data;  // P applied to every column
  real raw_norm = 0.0;   // |values| before detrending
  TimeProjector projector;
  SpatialShape shape;

  PreparedField(const ProbeSeries& s, SpatialShape field_shape, real t0, real bottom, Detrend detrend)
      : projector(s.time, detrend), shape(field_shape) {
    tp = Eigen::Map<const Eigen::VectorXd>(s.time.data(), s.samples()).array() - t0;
    y = Eigen::Map<const Eigen::VectorXd>(s.height.data(), s.heights()).array() - bottom;
    data = s.value;
    raw_norm = data.norm();
    projector.apply(data);
  }
  Index eliminated() const { return data.cols() * projector.removed_per_height(); }
  // S(c y_j) and dS/dc at height j.
  void shape_at(Index j, real c, real& s, real& ds) const {
    const real arg = c * y(j);
    if (shape == SpatialShape::cosine) s = std::cos(arg), ds = -y(j) * std::sin(arg);
    else s = std::sin(arg), ds = y(j) * std::cos(arg);
  }
  // Columns: dm/da, dm/db, dm/dgamma, dm/domega (each over S_j), then the temporal model T;
  // all projected. The model at height j is S_j T.
  Eigen::MatrixXd time_basis(real a, real b, real gamma, real omega) const {
    const Eigen::ArrayXd t = tp.array(), e = (-gamma * t).exp(), c = (omega * t).cos(), s = (omega * t).sin();
    const Eigen::ArrayXd T = e * (a * c - b * s);
    Eigen::MatrixXd V(tp.size(), 5);
    V.col(0) = (e * c).matrix();
    V.col(1) = (-e * s).matrix();
    V.col(2) = (-t * T).matrix();
    V.col(3) = (-t * e * (a * s + b * c)).matrix();
    V.col(4) = T.matrix();
    projector.apply(V);
    return V;
  }
  // Residual matrix (model - data), nt x nh.
  Eigen::MatrixXd residuals(const std::array<real, 5>& p) const {
    const Eigen::MatrixXd V = time_basis(p[0], p[1], p[2], p[3]);
    Eigen::MatrixXd r = -data;
    real s, ds;
    for (Index j = 0; j < data.cols(); ++j) shape_at(j, p[4], s, ds), r.col(j) += s * V.col(4);
    return r;
  }
  // Adds weight^2 x this field's normal equations; parameter k of (a, b, gamma, omega, c) goes
  // to global index index[k] (-1: held fixed).
  void accumulate(const std::array<real, 5>& p, const std::array<Index, 5>& index, real weight,
                  NormalEquations& ne) const {
    const Eigen::MatrixXd V = time_basis(p[0], p[1], p[2], p[3]);
    const Eigen::MatrixXd G = V.transpose() * V;
    const Eigen::MatrixXd H = V.transpose() * data;
    const real w2 = weight * weight;
    for (Index j = 0; j < data.cols(); ++j) {
      real s, ds;
      shape_at(j, p[4], s, ds);
      const std::array<real, 5> scale{s, s, s, s, ds};  // J_j column k = scale[k] V.col(k)
      for (int k = 0; k < 5; ++k) {
        if (index[k] < 0) continue;
        ne.Jtr(index[k]) += w2 * scale[k] * (s * G(k, 4) - H(k, j));
        for (int l = 0; l < 5; ++l)
          if (index[l] >= 0 && index[l] <= index[k]) ne.JtJ(index[k], index[l]) += w2 * scale[k] * scale[l] * G(k, l);
      }
      ne.ssr += w2 * (s * V.col(4) - data.col(j)).squaredNorm();
    }
    ne.residuals += data.size();
  }
  real cost(const std::array<real, 5>& p, real weight) const { return weight * weight * residuals(p).squaredNorm(); }
};

// Lag-1 autocorrelation of residuals along time, pooled over heights.
inline real lag1_autocorrelation(const Eigen::MatrixXd& r) {
  if (r.rows() < 2) return 0.0;
  const real num = (r.topRows(r.rows() - 1).array() * r.bottomRows(r.rows() - 1).array()).sum();
  const real den = r.squaredNorm();
  return den > 0 ? num / den : 0.0;
}

// Fills the reported estimates of `fit` from internal (a, b, gamma, omega, c) and their
// covariance (5x5; the c row/column zero when fixed).
inline void report_field(FieldFit& fit, std::array<real, 5> p, Eigen::MatrixXd cov) {
  // Canonical signs: omega > 0 (b -> -b), c > 0 (sine: a, b -> -a, -b).
  Eigen::VectorXd sign = Eigen::VectorXd::Ones(5);
  if (p[3] < 0) p[3] = -p[3], p[1] = -p[1], sign(3) = -sign(3), sign(1) = -sign(1);
  if (p[4] < 0) {
    p[4] = -p[4], sign(4) = -sign(4);
    if (fit.shape == SpatialShape::sine) p[0] = -p[0], p[1] = -p[1], sign(0) = -sign(0), sign(1) = -sign(1);
  }
  cov = sign.asDiagonal() * cov * sign.asDiagonal();
  const real A = std::hypot(p[0], p[1]);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(5, 5);  // d(A, phi, gamma, omega, h)/d(a, b, gamma, omega, c)
  if (A > 0) T(0, 0) = p[0] / A, T(0, 1) = p[1] / A, T(1, 0) = -p[1] / (A * A), T(1, 1) = p[0] / (A * A);
  T(2, 2) = 1.0, T(3, 3) = 1.0, T(4, 4) = -pi / (2.0 * p[4] * p[4]);
  fit.covariance = T * cov * T.transpose();
  auto sd = [&](int k) { return std::sqrt(std::max(0.0, fit.covariance(k, k))); };
  fit.amplitude = {A, sd(0)};
  fit.phase = {wrap_phase(std::atan2(p[1], p[0])), sd(1)};
  fit.decay_rate = {p[2], sd(2)};
  fit.damping_time = {1.0 / p[2], sd(2) / (p[2] * p[2])};
  fit.omega = {p[3], sd(3)};
  fit.wavenumber = p[4];
  fit.height = {pi / (2.0 * p[4]), sd(4)};
}

}  // namespace detail

}  // namespace fluidbed::analysis
