// Fits the damped standing wave of eqs. (16)-(17) (Khawaja et al.; model and conventions
// in standing_wave_model.hpp) to probe data in space and time by Levenberg-Marquardt, with
// parameter uncertainties cov = s^2 (J^T J)^-1: each field alone (fit_field), or pressure and
// particle velocity jointly with shared tau, omega and h (fit_standing_wave, which also
// reports how consistent the two separate fits are). The bed height h comes from the data
// (the fitted c) unless options.fixed_height is set.
//
// Starting point (no user guess needed): the detrended data matrix is reduced to its leading
// singular pair -- a temporal signal s(t) and a height profile v(y) (a standing wave is
// rank one); omega = periodogram peak of s(t); gamma and a refined omega from a damped-cosine
// fit to s(t); c from a 1-D search of v(y) ~ B S(c y'); then (a, b) by linear least squares.
// Probes above the bed surface do not follow the model: pass only heights inside the bed.
// Tested in tests/unit/analysis/standing_wave_fit_test.cpp (recovery within a few sigma from
// noisy synthetic data, coverage of the sigmas over seeds, wrong-ish starts, joint fit).
#pragma once

#include <fluidbed/analysis/damped_oscillation.hpp>
#include <fluidbed/analysis/standing_wave_model.hpp>

#include <Eigen/Eigenvalues>

#include <vector>

namespace fluidbed::analysis {

namespace detail {

// Best (a, b) for fixed gamma, omega, c over all heights.
inline void linear_amplitudes(const PreparedField& f, std::array<real, 5>& p) {
  const Eigen::MatrixXd V = f.time_basis(1.0, 0.0, p[2], p[3]);  // columns 0, 1 are the (a, b) regressors
  const Eigen::Matrix2d G = (V.leftCols(2).transpose() * V.leftCols(2));
  const Eigen::MatrixXd H = V.leftCols(2).transpose() * f.data;
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (Index j = 0; j < f.data.cols(); ++j) {
    real s, ds;
    f.shape_at(j, p[4], s, ds);
    M += s * s * G;
    rhs += s * H.col(j);
  }
  const Eigen::Vector2d ab = M.ldlt().solve(rhs);
  p[0] = ab(0), p[1] = ab(1);
}

// Profile search: c minimising |v - B S(c y)|^2 over B, on [c_lo, c_hi].
inline real profile_wavenumber(const PreparedField& f, const Eigen::VectorXd& v, real c_lo, real c_hi) {
  auto misfit = [&](real c) {
    Eigen::VectorXd shape(v.size());
    real ds;
    for (Index j = 0; j < v.size(); ++j) f.shape_at(j, c, shape(j), ds);
    const real ss = shape.squaredNorm();
    return ss > 0 ? v.squaredNorm() - std::pow(v.dot(shape), 2) / ss : v.squaredNorm();
  };
  const int nodes = 200;
  real best_c = c_lo, best = std::numeric_limits<real>::infinity();
  for (int k = 0; k <= nodes; ++k) {
    const real c = c_lo * std::pow(c_hi / c_lo, real(k) / nodes);
    const real m = misfit(c);
    if (m < best) best = m, best_c = c;
  }
  const real ratio = std::pow(c_hi / c_lo, 1.0 / nodes);
  return golden_minimum(misfit, std::max(c_lo, best_c / ratio), std::min(c_hi, best_c * ratio));
}

inline std::array<real, 5> initial_guess(const PreparedField& f, const StandingWaveFitOptions& o) {
  std::array<real, 5> p{};
  // Leading singular pair of the (detrended) data.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(f.data.transpose() * f.data);
  Eigen::VectorXd v = eig.eigenvectors().col(f.data.cols() - 1);
  if (v.sum() < 0) v = -v;
  const Eigen::VectorXd signal = f.data * v;
  // Nothing but rounding left after detrending (e.g. constant data): no wave to fit.
  if (!(f.data.norm() > 1e-12 * f.raw_norm))
    throw InvalidParameter("probe fluctuation / probe magnitude after detrending", f.data.norm() / f.raw_norm,
                           "(1e-12, inf): the data hold no fluctuation");
  // omega, gamma.
  real omega = o.omega_guess;
  if (std::isnan(omega) || o.refine_guess) {
    const bool near = !std::isnan(omega);
    omega = dominant_angular_frequency(f.tp, signal, near ? 0.7 * omega : o.omega_min, near ? 1.3 * omega : o.omega_max);
  }
  real gamma;
  if (!std::isnan(o.damping_time_guess) && !o.refine_guess) {
    gamma = 1.0 / o.damping_time_guess;
  } else {
    const DampedCosine dc = fit_damped_cosine(f.tp, signal, 0.0, omega, o.solver);
    gamma = dc.decay_rate;
    if (dc.converged && dc.omega > 0 && (std::isnan(o.omega_guess) || o.refine_guess)) omega = dc.omega;
  }
  p[2] = gamma, p[3] = omega;
  // c (h).
  if (!std::isnan(o.fixed_height)) {
    p[4] = pi / (2.0 * o.fixed_height);
  } else if (!std::isnan(o.height_guess) && !o.refine_guess) {
    p[4] = pi / (2.0 * o.height_guess);
  } else {
    const real y_max = f.y.maxCoeff();
    real c_lo = pi / (40.0 * y_max), c_hi = pi / y_max;
    if (!std::isnan(o.height_guess)) c_lo = pi / (4.0 * o.height_guess), c_hi = pi / o.height_guess;
    p[4] = profile_wavenumber(f, v, c_lo, c_hi);
  }
  linear_amplitudes(f, p);
  return p;
}

struct FieldProblem {
  const PreparedField& field;
  std::array<real, 5> fixed;  // full parameter set; entries not in the vector stay as given
  bool fit_c;
  std::array<real, 5> full(const Eigen::VectorXd& x) const {
    std::array<real, 5> p = fixed;
    for (int k = 0; k < (fit_c ? 5 : 4); ++k) p[std::size_t(k)] = x(k);
    return p;
  }
  void operator()(const Eigen::VectorXd& x, NormalEquations& ne) const {
    field.accumulate(full(x), {0, 1, 2, 3, fit_c ? 4 : -1}, 1.0, ne);
  }
  real cost(const Eigen::VectorXd& x) const { return field.cost(full(x), 1.0); }
};

// A 4x4 (c held fixed) or 5x5 covariance as 5x5 with zero c row and column.
inline Eigen::MatrixXd embed_covariance(const Eigen::MatrixXd& cov) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(5, 5);
  out.topLeftCorner(cov.rows(), cov.cols()) = cov;
  return out;
}

inline void validate_inputs(const ProbeSeries& s, const StandingWaveFitOptions& o, const std::string& name) {
  o.validate();
  s.validate(name);
  if (s.samples() < 8) throw InvalidParameter(name + ": samples in time", double(s.samples()), "[8, inf)");
  if (std::isnan(o.fixed_height) && s.heights() < 3)
    throw InvalidParameter(name + ": heights (to fit h; else set fixed_height)", double(s.heights()), "[3, inf)");
  if (s.height.front() < o.bottom)
    throw InvalidParameter(name + ": lowest probe height [m]", s.height.front(), "[bottom, inf)");
  if (std::isnan(o.fixed_height) && !(s.height.back() > o.bottom))
    throw InvalidParameter(name + ": highest probe height [m]", s.height.back(), "(bottom, inf)");
}

}  // namespace detail

// Fits one field. Throws InvalidParameter for unusable input; a fit that does not converge
// is returned with converged = false and the stop reason.
inline FieldFit fit_field(const ProbeSeries& series, SpatialShape shape, const StandingWaveFitOptions& options = {}) {
  const std::string name = shape == SpatialShape::cosine ? "pressure probes" : "particle velocity probes";
  detail::validate_inputs(series, options, name);
  const real t0 = std::isnan(options.time_origin) ? series.time.front() : options.time_origin;
  const detail::PreparedField field(series, shape, t0, options.bottom, options.detrend);
  const std::array<real, 5> start = detail::initial_guess(field, options);
  const bool fit_c = std::isnan(options.fixed_height);
  const detail::FieldProblem problem{field, start, fit_c};
  Eigen::VectorXd x(fit_c ? 5 : 4);
  for (Index k = 0; k < x.size(); ++k) x(k) = start[std::size_t(k)];
  const LevenbergMarquardtResult r = levenberg_marquardt(problem, x, options.solver);
  FieldFit fit;
  fit.shape = shape;
  fit.time_origin = t0;
  fit.bottom = options.bottom;
  fit.height_fixed = !fit_c;
  fit.detrend = options.detrend;
  const std::array<real, 5> p = problem.full(r.x);
  detail::report_field(fit, p, detail::embed_covariance(r.covariance(field.eliminated())));
  fit.samples = r.residuals;
  fit.degrees_of_freedom = r.residuals - r.x.size() - field.eliminated();
  fit.residual_rms = std::sqrt(r.ssr / real(std::max<Index>(1, fit.degrees_of_freedom)));
  fit.lag1_autocorrelation = detail::lag1_autocorrelation(field.residuals(p));
  fit.iterations = r.iterations;
  fit.converged = r.converged;
  fit.stop_reason = r.stop_reason;
  return fit;
}

inline FieldFit fit_pressure(const ProbeSeries& p, const StandingWaveFitOptions& o = {}) {
  return fit_field(p, SpatialShape::cosine, o);
}
inline FieldFit fit_particle_velocity(const ProbeSeries& u, const StandingWaveFitOptions& o = {}) {
  return fit_field(u, SpatialShape::sine, o);
}

struct StandingWaveFit {
  FieldFit pressure, velocity;              // separate fits
  FieldFit joint_pressure, joint_velocity;  // the joint fit (shared decay_rate, omega, height) per field
  // Joint covariance, order (P0, phi_p, Up0, phi_u, decay_rate, omega, height).
  Eigen::MatrixXd joint_covariance = Eigen::MatrixXd::Zero(7, 7);
  real reduced_chi_square = 0.0;  // weighted S/dof of the joint fit (~1 when both noise levels are right)
  bool joint_converged = false;
  int joint_iterations = 0;
  // Separate-fit differences in units of their combined sigma, (pressure - velocity)/sqrt(sp^2 + su^2).
  real decay_rate_z = 0.0, omega_z = 0.0, height_z = 0.0;
  Estimate phase_difference;  // phi_p - phi_u of the joint fit, wrapped; plane standing wave: +pi/2
};

// Joint fit: residuals weighted by 1/residual_rms of each separate fit, parameters
// (a_p, b_p, a_u, b_u, gamma, omega, c), started from the separate fits.
inline StandingWaveFit fit_standing_wave(const ProbeSeries& pressure, const ProbeSeries& velocity,
                                         const StandingWaveFitOptions& options = {}) {
  StandingWaveFit out;
  StandingWaveFitOptions o = options;
  if (std::isnan(o.time_origin)) o.time_origin = std::min(pressure.time.front(), velocity.time.front());
  out.pressure = fit_pressure(pressure, o);
  out.velocity = fit_particle_velocity(velocity, o);
  const FieldFit &fp = out.pressure, &fu = out.velocity;
  auto z = [](const Estimate& a, const Estimate& b) { return (a.value - b.value) / std::hypot(a.sigma, b.sigma); };
  out.decay_rate_z = z(fp.decay_rate, fu.decay_rate);
  out.omega_z = z(fp.omega, fu.omega);
  out.height_z = fp.height_fixed ? 0.0 : z(fp.height, fu.height);

  const detail::PreparedField P(pressure, SpatialShape::cosine, o.time_origin, o.bottom, o.detrend);
  const detail::PreparedField U(velocity, SpatialShape::sine, o.time_origin, o.bottom, o.detrend);
  const bool fit_c = std::isnan(o.fixed_height);
  const real wp = 1.0 / fp.residual_rms, wu = 1.0 / fu.residual_rms;
  auto inv_var_mean = [](const Estimate& a, const Estimate& b) {
    const real wa = 1.0 / (a.sigma * a.sigma), wb = 1.0 / (b.sigma * b.sigma);
    return std::isfinite(wa + wb) && wa + wb > 0 ? (wa * a.value + wb * b.value) / (wa + wb) : 0.5 * (a.value + b.value);
  };
  Eigen::VectorXd x(7);
  x << fp.amplitude.value * std::cos(fp.phase.value), fp.amplitude.value * std::sin(fp.phase.value),
      fu.amplitude.value * std::cos(fu.phase.value), fu.amplitude.value * std::sin(fu.phase.value),
      inv_var_mean(fp.decay_rate, fu.decay_rate), inv_var_mean(fp.omega, fu.omega),
      pi / (2.0 * (fit_c ? inv_var_mean(fp.height, fu.height) : o.fixed_height));
  const real c_fixed = x(6);
  if (!fit_c) x.conservativeResize(6);
  auto params = [fit_c, c_fixed](const Eigen::VectorXd& v, bool velocity_field) {
    const Index off = velocity_field ? 2 : 0;
    return std::array<real, 5>{v(off), v(off + 1), v(4), v(5), fit_c ? v(6) : c_fixed};
  };
  struct JointProblem {
    const detail::PreparedField &P, &U;
    real wp, wu;
    bool fit_c;
    decltype(params) split;
    void operator()(const Eigen::VectorXd& v, NormalEquations& ne) const {
      const Index c = fit_c ? 6 : -1;
      P.accumulate(split(v, false), {0, 1, 4, 5, c}, wp, ne);
      U.accumulate(split(v, true), {2, 3, 4, 5, c}, wu, ne);
    }
    real cost(const Eigen::VectorXd& v) const { return P.cost(split(v, false), wp) + U.cost(split(v, true), wu); }
  } problem{P, U, wp, wu, fit_c, params};
  const LevenbergMarquardtResult r = levenberg_marquardt(problem, x, o.solver);
  const Index eliminated = P.eliminated() + U.eliminated();
  out.reduced_chi_square = r.ssr / real(std::max<Index>(1, r.residuals - r.x.size() - eliminated));
  out.joint_converged = r.converged;
  out.joint_iterations = r.iterations;
  // Canonical signs (omega > 0, c > 0), applied to the parameters and their covariance.
  Eigen::VectorXd xc = r.x, sign = Eigen::VectorXd::Ones(r.x.size());
  if (xc(5) < 0) sign(1) = sign(3) = sign(5) = -1.0;
  if (fit_c && xc(6) < 0) sign(2) = -sign(2), sign(3) = -sign(3), sign(6) = -1.0;
  xc = xc.cwiseProduct(sign);
  const Eigen::MatrixXd cov = sign.asDiagonal() * r.covariance(eliminated) * sign.asDiagonal();
  // Per-field views: the field's (a, b, gamma, omega, c) block of the joint covariance.
  auto view = [&](const detail::PreparedField& F, const FieldFit& separate, bool velocity_field) {
    const std::array<Index, 5> idx{velocity_field ? 2 : 0, velocity_field ? 3 : 1, 4, 5, fit_c ? 6 : -1};
    Eigen::MatrixXd c5 = Eigen::MatrixXd::Zero(5, 5);
    for (int k = 0; k < 5; ++k)
      for (int l = 0; l < 5; ++l)
        if (idx[std::size_t(k)] >= 0 && idx[std::size_t(l)] >= 0) c5(k, l) = cov(idx[std::size_t(k)], idx[std::size_t(l)]);
    FieldFit f = separate;
    const std::array<real, 5> p = params(xc, velocity_field);
    detail::report_field(f, p, c5);
    const Eigen::MatrixXd res = F.residuals(p);
    f.samples = res.size();
    f.degrees_of_freedom = res.size() - 4 - F.eliminated();  // shares 3 parameters with the other field
    f.residual_rms = std::sqrt(res.squaredNorm() / real(std::max<Index>(1, f.degrees_of_freedom)));
    f.lag1_autocorrelation = detail::lag1_autocorrelation(res);
    f.iterations = r.iterations, f.converged = r.converged, f.stop_reason = r.stop_reason;
    return f;
  };
  out.joint_pressure = view(P, fp, false);
  out.joint_velocity = view(U, fu, true);
  // Joint covariance in (P0, phi_p, Up0, phi_u, gamma, omega, h), same chain rule as report_field.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(7, xc.size());
  for (int f = 0; f < 2; ++f) {
    const real a = xc(2 * f), b = xc(2 * f + 1), A = std::hypot(a, b);
    if (A > 0) {
      T(2 * f, 2 * f) = a / A, T(2 * f, 2 * f + 1) = b / A;
      T(2 * f + 1, 2 * f) = -b / (A * A), T(2 * f + 1, 2 * f + 1) = a / (A * A);
    }
  }
  T(4, 4) = 1.0, T(5, 5) = 1.0;
  if (fit_c) T(6, 6) = -pi / (2.0 * xc(6) * xc(6));
  out.joint_covariance = T * cov * T.transpose();
  const real var = out.joint_covariance(1, 1) + out.joint_covariance(3, 3) - 2.0 * out.joint_covariance(1, 3);
  out.phase_difference = {detail::wrap_phase(out.joint_pressure.phase.value - out.joint_velocity.phase.value),
                          std::sqrt(std::max(0.0, var))};
  return out;
}

// Per-height amplitude of the fitted temporal wave (for the amplitude-against-height plot):
// A_j = <u, x_j>/<u, u> with u = P[e^{-gamma t'} cos(omega t' + phi)], sigma_j from that
// height's residual. A_j ~ amplitude * S(c y_j') when the model holds.
struct ProfilePoint {
  real height = 0.0;     // [m]
  real amplitude = 0.0;  // [Pa] or [m s^-1], signed
  real sigma = 0.0;
};

inline std::vector<ProfilePoint> amplitude_profile(const ProbeSeries& series, const FieldFit& fit) {
  series.validate("probe series");
  const detail::PreparedField f(series, fit.shape, fit.time_origin, fit.bottom, fit.detrend);
  const real phi = fit.phase.value;
  Eigen::MatrixXd V = f.time_basis(std::cos(phi), std::sin(phi), fit.decay_rate.value, fit.omega.value);
  const Eigen::VectorXd u = V.col(4);
  const real uu = u.squaredNorm();
  const Index dof = f.tp.size() - 1 - f.projector.removed_per_height();
  if (!(uu > 0) || dof < 1) throw InvalidParameter("samples for an amplitude profile", double(f.tp.size()), "more");
  std::vector<ProfilePoint> out;
  for (Index j = 0; j < f.data.cols(); ++j) {
    const real A = u.dot(f.data.col(j)) / uu;
    const real s2 = (f.data.col(j) - A * u).squaredNorm() / real(dof);
    out.push_back({series.height[std::size_t(j)], A, std::sqrt(s2 / uu)});
  }
  return out;
}

}  // namespace fluidbed::analysis
