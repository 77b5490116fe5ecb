// Probe data for the wave analysis -- one quantity sampled at the same times at several
// heights (e.g. width-averaged gas pressure per cell row) -- and the per-height mean/trend
// removal used by the fits: x -> P x with P = I - Q Q^T, Q an orthonormal basis of {1} or
// {1, t} over the sample times. Applying P to the data *and* to the model inside the fit is
// exactly the least-squares fit of a free offset (and slope) per height (variable
// projection, Golub & Pereyra 1973), so the trend costs no bias, only degrees of freedom.
// Tested in tests/unit/analysis/probe_series_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace fluidbed::analysis {

struct ProbeSeries {
  std::vector<real> time;    // sample times [s], strictly increasing
  std::vector<real> height;  // probe heights [m] (cell-row centres), strictly increasing
  Eigen::MatrixXd value;     // value(i, j) at time[i], height[j] (rows = time, cols = height)

  Index samples() const { return static_cast<Index>(time.size()); }
  Index heights() const { return static_cast<Index>(height.size()); }

  // Sizes agree, axes strictly increasing and finite, every value finite.
  void validate(const std::string& name = "probe series") const {
    if (value.rows() != samples())
      throw InvalidParameter(name + ": value rows (one per time)", double(value.rows()), std::to_string(samples()));
    if (value.cols() != heights())
      throw InvalidParameter(name + ": value columns (one per height)", double(value.cols()), std::to_string(heights()));
    check_axis(name + ".time", time);
    check_axis(name + ".height", height);
    for (Index j = 0; j < value.cols(); ++j)
      for (Index i = 0; i < value.rows(); ++i)
        if (!std::isfinite(value(i, j)))
          throw InvalidParameter(name + ".value at time " + std::to_string(time[std::size_t(i)]) + " s, height " +
                                     std::to_string(height[std::size_t(j)]) + " m",
                                 value(i, j), "a finite number (restrict the heights to where the probe is defined)");
  }

  // The samples with t_begin <= t <= t_end and y_min <= y <= y_max.
  ProbeSeries window(real t_begin, real t_end, real y_min = -std::numeric_limits<real>::infinity(),
                     real y_max = std::numeric_limits<real>::infinity()) const {
    std::vector<Index> rows, cols;
    for (Index i = 0; i < samples(); ++i)
      if (time[std::size_t(i)] >= t_begin && time[std::size_t(i)] <= t_end) rows.push_back(i);
    for (Index j = 0; j < heights(); ++j)
      if (height[std::size_t(j)] >= y_min && height[std::size_t(j)] <= y_max) cols.push_back(j);
    ProbeSeries out;
    out.value.resize(Index(rows.size()), Index(cols.size()));
    for (Index i : rows) out.time.push_back(time[std::size_t(i)]);
    for (Index j : cols) out.height.push_back(height[std::size_t(j)]);
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (std::size_t c = 0; c < cols.size(); ++c) out.value(Index(r), Index(c)) = value(rows[r], cols[c]);
    return out;
  }

 private:
  static void check_axis(const std::string& name, const std::vector<real>& axis) {
    if (axis.empty()) throw InvalidParameter(name + " length", 0.0, "[1, inf)");
    for (std::size_t i = 0; i < axis.size(); ++i) {
      require_finite(name, axis[i]);
      if (i > 0 && !(axis[i] > axis[i - 1]))
        throw InvalidParameter(name + "[" + std::to_string(i) + "]", axis[i],
                               "greater than the previous entry " + std::to_string(axis[i - 1]));
    }
  }
};

// Builds a series from long-format columns (one row per time and height, any order), as in
// probes.csv. Every (time, height) pair must appear exactly once; times and heights are
// matched exactly (write them with full precision).
inline ProbeSeries probe_series_from_long(const std::vector<real>& time, const std::vector<real>& height,
                                          const std::vector<real>& value, const std::string& name = "probe series") {
  if (time.size() != height.size() || time.size() != value.size())
    throw InvalidParameter(name + ": column lengths (time, height, value)", double(value.size()),
                           "equal lengths " + std::to_string(time.size()) + ", " + std::to_string(height.size()));
  std::map<real, Index> t_index, y_index;
  for (real t : time) t_index.emplace(t, 0);
  for (real y : height) y_index.emplace(y, 0);
  ProbeSeries out;
  for (auto& kv : t_index) kv.second = Index(out.time.size()), out.time.push_back(kv.first);
  for (auto& kv : y_index) kv.second = Index(out.height.size()), out.height.push_back(kv.first);
  out.value = Eigen::MatrixXd::Constant(out.samples(), out.heights(), std::numeric_limits<real>::quiet_NaN());
  Eigen::MatrixXi seen = Eigen::MatrixXi::Zero(out.samples(), out.heights());
  for (std::size_t k = 0; k < time.size(); ++k) {
    const Index i = t_index[time[k]], j = y_index[height[k]];
    if (seen(i, j)++)
      throw InvalidParameter(name + ": repeated sample at height " + std::to_string(height[k]) + " m, time [s]", time[k],
                             "each (time, height) once");
    out.value(i, j) = value[k];
  }
  if (seen.sum() != out.samples() * out.heights())
    throw InvalidParameter(name + ": samples present", double(seen.sum()),
                           std::to_string(out.samples() * out.heights()) + " (a full time x height grid)");
  return out;
}

// What is removed from each height's time series before (and inside) a fit.
enum class Detrend {
  none,    // nothing (the data are fluctuations already)
  mean,    // a constant per height
  linear   // a constant and a slope per height (default: absorbs slow drift after the drop)
};

inline const char* detrend_name(Detrend d) {
  return d == Detrend::none ? "none" : (d == Detrend::mean ? "mean" : "linear");
}

// P = I - Q Q^T over the given sample times.
class TimeProjector {
 public:
  TimeProjector(const std::vector<real>& time, Detrend detrend) : detrend_(detrend) {
    const Index n = static_cast<Index>(time.size());
    const int k = removed_per_height();
    if (n <= k) throw InvalidParameter("samples per height for detrending", double(n), "(" + std::to_string(k) + ", inf)");
    basis_.resize(n, k);
    if (k >= 1) basis_.col(0).setConstant(1.0 / std::sqrt(real(n)));
    if (k == 2) {
      const Eigen::Map<const Eigen::VectorXd> t(time.data(), n);
      Eigen::VectorXd centred = t.array() - t.mean();
      basis_.col(1) = centred / centred.norm();
    }
  }
  int removed_per_height() const { return detrend_ == Detrend::none ? 0 : (detrend_ == Detrend::mean ? 1 : 2); }
  Detrend detrend() const { return detrend_; }

  // Applies P to every column of x (in place).
  template <class Derived>
  void apply(Eigen::MatrixBase<Derived>& x) const {
    if (basis_.cols() == 0) return;
    const Eigen::MatrixXd coefficients = basis_.transpose() * x;
    x -= basis_ * coefficients;
  }
  template <class Derived>
  void apply(Eigen::MatrixBase<Derived>&& x) const {
    apply(x);
  }
  // The removed part Q Q^T x (the fitted mean/trend of a residual).
  Eigen::MatrixXd trend(const Eigen::MatrixXd& x) const {
    if (basis_.cols() == 0) return Eigen::MatrixXd::Zero(x.rows(), x.cols());
    return basis_ * (basis_.transpose() * x);
  }

 private:
  Detrend detrend_;
  Eigen::MatrixXd basis_;
};

}  // namespace fluidbed::analysis
