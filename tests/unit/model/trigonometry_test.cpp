// sin_cos and tangent give the values of std::sin, std::cos, std::tan and, for AutoDiff
// scalars, the derivatives of Eigen's own AutoDiff overloads in every direction.

#include "furrow/model/trigonometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace furrow::model {
namespace {

using Dual3 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 3, 1>>;
using DualN = Eigen::AutoDiffScalar<Eigen::VectorXd>;

constexpr double kAngles[] = {-3.0, -1.2, -0.61, -1e-3, 0.0, 0.3, 0.785, 1.4, 2.9};

TEST(Trigonometry, PlainValuesAreTheStandardFunctions) {
  for (const double a : kAngles) {
    const SinCos<double> sc = sin_cos(a);
    EXPECT_EQ(sc.sin, std::sin(a)) << a;
    EXPECT_EQ(sc.cos, std::cos(a)) << a;
    EXPECT_EQ(tangent(a), std::tan(a)) << a;
  }
}

TEST(Trigonometry, DualNumbersCarryTheChainRuleOfEigensAutoDiff) {
  const Eigen::Vector3d seed(1.0, -0.5, 2.0);  // da in three directions.
  for (const double a : kAngles) {
    const Dual3 angle(a, seed);
    const SinCos<Dual3> sc = sin_cos(angle);
    const Dual3 t = tangent(angle);
    using std::cos;
    using std::sin;
    using std::tan;
    const Dual3 eigen_sin = sin(angle), eigen_cos = cos(angle), eigen_tan = tan(angle);
    EXPECT_EQ(sc.sin.value(), eigen_sin.value()) << a;
    EXPECT_EQ(sc.cos.value(), eigen_cos.value()) << a;
    EXPECT_EQ(t.value(), eigen_tan.value()) << a;
    EXPECT_LT((sc.sin.derivatives() - eigen_sin.derivatives()).cwiseAbs().maxCoeff(), 1e-15) << a;
    EXPECT_LT((sc.cos.derivatives() - eigen_cos.derivatives()).cwiseAbs().maxCoeff(), 1e-15) << a;
    // 1 + tan^2 against 1 / cos^2: the same to a few ulps of the derivative's size.
    EXPECT_LT((t.derivatives() - eigen_tan.derivatives()).cwiseAbs().maxCoeff(),
              1e-14 * eigen_tan.derivatives().cwiseAbs().maxCoeff())
        << a;
  }
}

TEST(Trigonometry, DynamicDirectionCountsWorkAlike) {
  const DualN angle(0.7, Eigen::VectorXd::LinSpaced(5, -1.0, 1.0));
  const SinCos<DualN> sc = sin_cos(angle);
  ASSERT_EQ(sc.sin.derivatives().size(), 5);
  EXPECT_LT((sc.sin.derivatives() - std::cos(0.7) * angle.derivatives()).cwiseAbs().maxCoeff(),
            1e-16);
  EXPECT_LT((sc.cos.derivatives() + std::sin(0.7) * angle.derivatives()).cwiseAbs().maxCoeff(),
            1e-16);
}

}  // namespace
}  // namespace furrow::model
