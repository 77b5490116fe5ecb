// The O(N^2) reference broad phase: every pair (i, j), i < j, with
// |minimum_image(x_j - x_i)| < r_i + r_j + skin. For tests and small benchmarks only.
// Tested in tests/unit/search/brute_force_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/search/domain.hpp>

#include <string>
#include <utility>
#include <vector>

namespace fluidbed::search {

inline std::vector<std::pair<Index, Index>> brute_force_pairs(const Matrix3X& position, const ArrayX& radius,
                                                              const Domain& domain, real skin) {
  domain.validate();
  require_non_negative("skin", skin);
  if (radius.size() != position.cols())
    throw InvalidParameter("radius.size()", static_cast<double>(radius.size()),
                           "equal to position.cols() = " + std::to_string(position.cols()));
  std::vector<std::pair<Index, Index>> pairs;
  const Index n = position.cols();
  for (Index i = 0; i < n; ++i) {
    for (Index j = i + 1; j < n; ++j) {
      const Vec3 d = domain.minimum_image(position.col(j) - position.col(i));
      const real cut = radius(i) + radius(j) + skin;
      if (d.squaredNorm() < cut * cut) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

}  // namespace fluidbed::search
