// Scalar, vector and array types shared by every part of fluidbed (SI units throughout).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace fluidbed {

using real = double;
using Index = std::int64_t;

using Vec3 = Eigen::Matrix<real, 3, 1>;
using Mat3 = Eigen::Matrix<real, 3, 3>;
// Vector fields over N entities: column n is entity n, so its x, y, z sit together.
using Matrix3X = Eigen::Matrix<real, 3, Eigen::Dynamic>;
// Scalar fields over N entities.
using ArrayX = Eigen::Array<real, Eigen::Dynamic, 1>;
using ArrayXi = Eigen::Array<Index, Eigen::Dynamic, 1>;

}  // namespace fluidbed
