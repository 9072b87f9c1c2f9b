#pragma once
// sin and cos of one angle, and tan, for plain and AutoDiff scalars. Eigen's AutoDiff overloads
// evaluate cos for the derivative of sin and sin for that of cos (and cos for that of tan), so
// eq. (1), which needs the sine and cosine of three angles, paid for each angle twice; here each
// angle costs one sin and one cos of its value, and the derivatives follow by the chain rule from
// those same values. The model linearisations spend a fifth of their time in these functions.

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace furrow::model {

template <class Scalar>
struct SinCos {
  Scalar sin;
  Scalar cos;
};

inline SinCos<double> sin_cos(double angle_rad) {
  return {std::sin(angle_rad), std::cos(angle_rad)};
}

template <int Directions>
SinCos<Eigen::AutoDiffScalar<Eigen::Matrix<double, Directions, 1>>> sin_cos(
    const Eigen::AutoDiffScalar<Eigen::Matrix<double, Directions, 1>>& angle_rad) {
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, Directions, 1>>;
  const double s = std::sin(angle_rad.value());
  const double c = std::cos(angle_rad.value());
  return {Dual(s, angle_rad.derivatives() * c), Dual(c, angle_rad.derivatives() * -s)};
}

inline double tangent(double angle_rad) {
  return std::tan(angle_rad);
}

/// d tan(a) = (1 + tan(a)^2) da: the derivative from the value, without a cosine.
template <int Directions>
Eigen::AutoDiffScalar<Eigen::Matrix<double, Directions, 1>> tangent(
    const Eigen::AutoDiffScalar<Eigen::Matrix<double, Directions, 1>>& angle_rad) {
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, Directions, 1>>;
  const double t = std::tan(angle_rad.value());
  return Dual(t, angle_rad.derivatives() * (1.0 + t * t));
}

}  // namespace furrow::model
