// Statistical consistency of the EKF on synthetic truth from its own model: the estimation
// errors must match the covariance it reports (NEES) and the innovations the covariance it
// predicts (NIS), each inside its two-sided 95 % chi-square band.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <boost/math/distributions/chi_squared.hpp>
#include <cstdint>
#include <iostream>
#include <vector>

#include "furrow/ekf/ekf.hpp"
#include "synthetic_vehicle.hpp"

namespace furrow::ekf {
namespace {

struct Band {
  double lower;
  double upper;
};

/// Two-sided 95 % band of the mean of `samples` independent chi-square(dof) variables:
/// the sum is chi-square(samples * dof).
Band mean_chi_square_band(int dof, int samples) {
  const boost::math::chi_squared sum(static_cast<double>(dof) * samples);
  return {boost::math::quantile(sum, 0.025) / samples, boost::math::quantile(sum, 0.975) / samples};
}

double nees(const model::StateVector& estimate, const model::StateVector& truth,
            const StateMatrix& covariance) {
  const model::StateVector error = estimate - truth;
  return error.dot(covariance.ldlt().solve(error));
}

struct MonteCarloStatistics {
  std::vector<double> nees_sum_at_checkpoint;
  double nis_gnss_sum = 0.0;
  double nis_speed_sum = 0.0;
  int nis_samples = 0;
};

constexpr int kRuns = 200;
constexpr int kSteps = 150;                 // 30 s at 0.2 s.
constexpr int kCheckpoints[] = {100, 150};  // 20 s and 30 s: initial transient long gone.
constexpr int kNisBurnInSteps = 50;         // NIS collected after 10 s.

MonteCarloStatistics run_monte_carlo() {
  MonteCarloStatistics statistics;
  statistics.nees_sum_at_checkpoint.assign(std::size(kCheckpoints), 0.0);
  for (int run = 0; run < kRuns; ++run) {
    testing::SyntheticVehicleOptions truth_options;
    truth_options.seed = 1000 + static_cast<std::uint64_t>(run);
    truth_options.initial_yaw_rad = 0.3 + 0.01 * run;
    testing::SyntheticVehicle vehicle(truth_options);
    // The filter is told the truth's process noise; measurement noise is the paper's in both.
    EkfOptions options;
    options.process_position_m_per_sqrt_s = truth_options.process_position_m_per_sqrt_s;
    options.process_yaw_rad_per_sqrt_s = truth_options.process_yaw_rad_per_sqrt_s;
    options.process_speed_mps_per_sqrt_s = truth_options.process_speed_mps_per_sqrt_s;
    Ekf filter(options, model::VehicleConstants{});
    runtime::Estimate estimate;
    EXPECT_TRUE(
        filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
    for (int step = 1; step <= kSteps; ++step) {
      vehicle.advance();
      EXPECT_TRUE(
          filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
      for (std::size_t c = 0; c < std::size(kCheckpoints); ++c) {
        if (step == kCheckpoints[c]) {
          statistics.nees_sum_at_checkpoint[c] +=
              nees(filter.state(), vehicle.truth(), filter.covariance());
        }
      }
      if (step > kNisBurnInSteps) {
        statistics.nis_gnss_sum += filter.counters().nis_gnss;
        statistics.nis_speed_sum += filter.counters().nis_speed;
        ++statistics.nis_samples;
      }
    }
  }
  return statistics;
}

const MonteCarloStatistics& statistics() {
  static const MonteCarloStatistics computed = run_monte_carlo();
  return computed;
}

TEST(EkfConsistency, RunAveragedNeesLiesInsideItsTwoSided95PercentBand) {
  // 200 runs, 7 states: the run average of NEES ~ chi2(1400) / 200, band [6.49, 7.53].
  const Band band = mean_chi_square_band(model::kStateSize, kRuns);
  EXPECT_NEAR(band.lower, 6.49, 0.01);
  EXPECT_NEAR(band.upper, 7.53, 0.01);
  for (std::size_t c = 0; c < std::size(kCheckpoints); ++c) {
    const double average = statistics().nees_sum_at_checkpoint[c] / kRuns;
    std::cout << "average NEES at step " << kCheckpoints[c] << ": " << average << '\n';
    EXPECT_GT(average, band.lower) << "step " << kCheckpoints[c];
    EXPECT_LT(average, band.upper) << "step " << kCheckpoints[c];
  }
}

TEST(EkfConsistency, AveragedGnssNisLiesInsideItsTwoSided95PercentBand) {
  // Innovations of a consistent filter are white: 200 runs x 100 steps of a 4-dof NIS give
  // mean ~ chi2(80000) / 20000, band [3.961, 4.039].
  const Band band = mean_chi_square_band(4, statistics().nis_samples);
  const double average = statistics().nis_gnss_sum / statistics().nis_samples;
  std::cout << "average GNSS NIS: " << average << " over " << statistics().nis_samples << '\n';
  EXPECT_GT(average, band.lower);
  EXPECT_LT(average, band.upper);
}

TEST(EkfConsistency, AveragedSpeedNisLiesInsideItsTwoSided95PercentBand) {
  // 20000 samples of a 1-dof NIS: band [0.980, 1.020].
  const Band band = mean_chi_square_band(1, statistics().nis_samples);
  const double average = statistics().nis_speed_sum / statistics().nis_samples;
  std::cout << "average speed NIS: " << average << '\n';
  EXPECT_GT(average, band.lower);
  EXPECT_LT(average, band.upper);
}

}  // namespace
}  // namespace furrow::ekf
