// Probe tables and the per-height detrending projector (analysis/probe_series.hpp).
#include <fluidbed/analysis/probe_series.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::analysis;

TEST_CASE("long-format probe rows become a time x height table", "[analysis][probe_series]") {
  std::vector<double> t, y, v;
  // Rows in scrambled order: height-major, times descending.
  for (int j = 2; j >= 0; --j)
    for (int i = 3; i >= 0; --i) t.push_back(0.1 * i), y.push_back(0.01 * (j + 0.5)), v.push_back(10.0 * i + j);
  const ProbeSeries s = probe_series_from_long(t, y, v);
  REQUIRE(s.samples() == 4);
  REQUIRE(s.heights() == 3);
  CHECK(s.time[3] == 0.1 * 3);
  CHECK(s.height[0] == 0.01 * 0.5);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) CHECK(s.value(i, j) == 10.0 * i + j);
  CHECK_NOTHROW(s.validate());
  // A missing row and a repeated row are errors.
  auto t2 = t, y2 = y, v2 = v;
  t2.pop_back(), y2.pop_back(), v2.pop_back();
  CHECK_THROWS_AS(probe_series_from_long(t2, y2, v2), InvalidParameter);
  t2 = t, y2 = y, v2 = v;
  t2[1] = t2[0];
  CHECK_THROWS_AS(probe_series_from_long(t2, y2, v2), InvalidParameter);
  // Window: times 0.1..0.2, heights up to 0.02.
  const ProbeSeries w = s.window(0.05, 0.25, 0.0, 0.02);
  CHECK(w.samples() == 2);
  CHECK(w.heights() == 2);
  CHECK(w.value(0, 1) == 11.0);
}

TEST_CASE("the projector removes exactly a mean or a line", "[analysis][probe_series]") {
  std::vector<double> time;
  for (int i = 0; i < 50; ++i) time.push_back(0.01 * i + 0.002 * std::sin(i));  // irregular
  Eigen::MatrixXd x(50, 3);
  for (int i = 0; i < 50; ++i) {
    const double t = time[std::size_t(i)];
    x(i, 0) = 5.0;                               // constant
    x(i, 1) = 2.0 - 7.0 * t;                     // line
    x(i, 2) = std::cos(40.0 * t) + 3.0 * t * t;  // neither
  }
  const TimeProjector mean(time, Detrend::mean), line(time, Detrend::linear), none(time, Detrend::none);
  Eigen::MatrixXd m = x, l = x, n = x;
  mean.apply(m), line.apply(l), none.apply(n);
  CHECK(m.col(0).norm() < 1e-13);
  CHECK(std::abs(m.col(1).sum()) < 1e-12);
  CHECK(l.col(1).norm() < 1e-12);
  CHECK(l.col(2).norm() > 0.1);
  CHECK((n - x).norm() == 0.0);
  // A projector: applying it twice changes nothing, and trend + projected = original.
  Eigen::MatrixXd twice = l;
  line.apply(twice);
  CHECK((twice - l).norm() < 1e-12);
  CHECK((line.trend(x) + l - x).norm() < 1e-12);
  // The removed part is orthogonal to what remains.
  CHECK(std::abs(line.trend(x).col(2).dot(l.col(2))) < 1e-12);
  CHECK(line.removed_per_height() == 2);
  CHECK_THROWS_AS(TimeProjector(std::vector<double>{0.0, 1.0}, Detrend::linear), InvalidParameter);
}
