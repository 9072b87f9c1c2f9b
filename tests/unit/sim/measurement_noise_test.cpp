// GaussianSource and MeasurementNoise: a reproducible standard normal stream and the additive
// per-output noise that always consumes the same number of variates.
#include "furrow/sim/measurement_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/sim/gaussian_source.hpp"

namespace furrow::sim {
namespace {

TEST(GaussianSource, IsAStandardNormalStream) {
  GaussianSource source(5);
  const int n = 200000;
  double sum = 0, sum_squares = 0, sum_fourth = 0;
  int beyond_two_sigma = 0;
  for (int k = 0; k < n; ++k) {
    const double z = source.next();
    sum += z;
    sum_squares += z * z;
    sum_fourth += z * z * z * z;
    beyond_two_sigma += std::abs(z) > 2.0;
  }
  // Spreads for n = 2e5: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032, fourth moment
  // sqrt(96/n) = 0.022, tail fraction sqrt(p(1-p)/n) = 4.7e-4 with p = 0.0455. Four-sigma bounds.
  EXPECT_NEAR(sum / n, 0.0, 0.009);
  EXPECT_NEAR(sum_squares / n, 1.0, 0.013);
  EXPECT_NEAR(sum_fourth / n, 3.0, 0.09);
  EXPECT_NEAR(static_cast<double>(beyond_two_sigma) / n, 0.0455, 0.0019);
}

TEST(GaussianSource, ReseedingRestartsTheSequence) {
  GaussianSource source(11);
  double first[5];
  for (double& z : first) z = source.next();
  source.reseed(11);
  for (const double z : first) EXPECT_EQ(source.next(), z);
  GaussianSource other(12);
  EXPECT_NE(other.next(), first[0]);
}

TEST(MeasurementNoise, DrawsNineVariatesPerCallWhateverTheSigmas) {
  NoiseSigmas sigmas;
  sigmas.position_m = 0.0;  // A zero sigma still consumes its variate.
  MeasurementNoise noise(sigmas, 3);
  GaussianSource reference_source(3);
  for (int call = 0; call < 3; ++call) {
    model::OutputVector y = model::OutputVector::Constant(10.0);
    noise.apply(y);
    const double expected_sigmas[] = {0, 0, 0, 0, 0.1, 0.0175, 0.0175, 3.0, 0.0175};
    for (int j = 0; j < model::kOutputSize; ++j) {
      EXPECT_EQ(y(j), 10.0 + expected_sigmas[j] * reference_source.next())
          << "call " << call << " output " << j;
    }
  }
}

}  // namespace
}  // namespace furrow::sim
