// On the simulated vehicle (hal/sim: its own trailer geometry, lagged actuators, the paper's
// sensor noise), driving a slalom of both steering axes at 1 m/s, the NMHE learns the traction
// step to wet ground and tracks the state, with every estimate within its bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

constexpr double kWetFromS = 20.0;
constexpr int kTicks = 300;  // 60 s.

struct Errors {
  double worst_mu = 0.0, worst_kappa = 0.0, worst_eta = 0.0;
  double mean_mu = 0.0, mean_kappa = 0.0, mean_eta = 0.0;
  double worst_position_m = 0.0, worst_yaw_rad = 0.0, worst_speed_mps = 0.0;
  int samples = 0;
};

/// Errors over [from_s, to_s).
Errors errors_between(const std::vector<testing::DriveRecord>& records, double from_s,
                      double to_s) {
  Errors e;
  for (const auto& r : records) {
    if (r.time_s < from_s - 1e-9 || r.time_s >= to_s - 1e-9) continue;
    const auto& p = r.estimate.parameters;
    const auto& t = r.truth.parameters;
    const double mu = std::abs(p(0) - t(0)), kappa = std::abs(p(1) - t(1)),
                 eta = std::abs(p(2) - t(2));
    e.worst_mu = std::max(e.worst_mu, mu);
    e.worst_kappa = std::max(e.worst_kappa, kappa);
    e.worst_eta = std::max(e.worst_eta, eta);
    e.mean_mu += mu;
    e.mean_kappa += kappa;
    e.mean_eta += eta;
    const auto& x = r.estimate.state;
    const auto& xt = r.truth.state;
    namespace st = model::state;
    e.worst_position_m =
        std::max({e.worst_position_m, std::hypot(x(st::xt) - xt(st::xt), x(st::yt) - xt(st::yt)),
                  std::hypot(x(st::xi) - xt(st::xi), x(st::yi) - xt(st::yi))});
    e.worst_yaw_rad = std::max({e.worst_yaw_rad, std::abs(x(st::psit) - xt(st::psit)),
                                std::abs(x(st::psii) - xt(st::psii))});
    e.worst_speed_mps = std::max(e.worst_speed_mps, std::abs(x(st::v) - xt(st::v)));
    ++e.samples;
  }
  if (e.samples > 0) {
    e.mean_mu /= e.samples;
    e.mean_kappa /= e.samples;
    e.mean_eta /= e.samples;
  }
  return e;
}

void print(const char* label, const Errors& e) {
  std::printf(
      "%s: worst |dmu| %.3f |dkappa| %.3f |deta| %.3f, mean %.3f %.3f %.3f, position %.3f m, "
      "yaw %.3f rad, speed %.3f m/s (%d samples)\n",
      label, e.worst_mu, e.worst_kappa, e.worst_eta, e.mean_mu, e.mean_kappa, e.mean_eta,
      e.worst_position_m, e.worst_yaw_rad, e.worst_speed_mps, e.samples);
}

TEST(NmheLearnsTraction, ConvergesToWetGroundWithinTenSecondsOfTheStep) {
  NmheOptions options;  // The paper's values.
  Nmhe nmhe(options, model::VehicleConstants{});
  const auto records = testing::drive(nmhe, testing::wet_ground_parameters(kWetFromS), kTicks);
  ASSERT_EQ(records.size(), static_cast<std::size_t>(kTicks));
  int failed = 0;
  for (const auto& r : records) {
    failed += r.status.code == runtime::TickCode::failed;
    ASSERT_TRUE(testing::within_bounds(r.estimate, NmheOptions{}.drawbar_limit_rad))
        << "t = " << r.time_s;
  }
  EXPECT_EQ(failed, 0);
  const Errors dry = errors_between(records, 10.0, kWetFromS);
  const Errors wet = errors_between(records, kWetFromS + 10.0, 60.0);
  print("dry 10-20 s", dry);
  print("wet 30-60 s", wet);
  const Errors settling = errors_between(records, kWetFromS, kWetFromS + 10.0);
  print("wet 20-30 s", settling);

  // mu is observable whenever the vehicle moves (GNSS track against wheel speed): within
  // 0.08 (10 % of the wet value; EKF-style mu = 1 would be off by 0.2) from 10 s after the
  // step to the end, and on dry ground once the window is full and the speed is up.
  // Measured: worst 0.042 wet, 0.025 dry; mean 0.014 wet.
  EXPECT_LT(wet.worst_mu, 0.08);
  EXPECT_LT(dry.worst_mu, 0.08);
  EXPECT_LT(wet.mean_mu, 0.03);
  // Positions (0.03 m GNSS noise): measured worst 0.062 m wet, 0.076 m in the 10 s after the
  // step, 0.046 m dry; speed 0.033 m/s (sigma 0.1 m/s).
  EXPECT_LT(wet.worst_position_m, 0.12);
  EXPECT_LT(settling.worst_position_m, 0.15);
  EXPECT_LT(dry.worst_position_m, 0.12);
  EXPECT_LT(wet.worst_speed_mps, 0.06);
  // The yaw angles are not measured; they follow from the GNSS tracks, the measured hitch
  // angle (beta = psi^t - link yaw) and the model: measured worst 0.100 rad.
  EXPECT_LT(wet.worst_yaw_rad, 0.15);
  // eta: the trailer steers on every slalom half-period, measured mean error 0.050 and worst
  // 0.134 after settling. kappa is seen only through the tractor's yaw rate, which the sim's
  // lagged steering and eq. (1)'s tan(kappa delta^t) share with mu, and its random walk is
  // slow (1e-4 per period) and held while the window's mean steering passes through zero:
  // mean 0.233, it moves from 1 towards 0.7 over the 40 s (docs/nmhe.md).
  EXPECT_LT(wet.mean_eta, 0.12);
  EXPECT_LT(wet.worst_eta, 0.35);
  EXPECT_LT(wet.mean_kappa, 0.25);
}

TEST(NmheLearnsTraction, PreparedRecursionGivesTheInteriorPointsEstimates) {
  // Both paths solve the same QPs to a KKT residual below qp.tolerance (1e-7), the recursion
  // exactly where it applies; the bounds of kappa and eta are active on many ticks.
  NmheOptions options;
  // The eta-follows-kappa rule re-anchors eta's prior from the iterate on every tick eta is held
  // and kappa excited (a threshold of the iterate's excitation), which lets the two paths'
  // difference at the QP tolerance grow to 7e-3 in eta over the run; the rule is tested in
  // nmhe_lets_an_unexcited_eta_follow_kappa_test, and here the two QP paths are compared.
  options.unexcited_eta_follows_kappa_s = 0.0;
  Nmhe by_recursion(options, model::VehicleConstants{});
  options.qp_prepared_recursion = false;
  Nmhe by_backend(options, model::VehicleConstants{});
  const auto a = testing::drive(by_recursion, testing::wet_ground_parameters(kWetFromS), kTicks);
  const auto b = testing::drive(by_backend, testing::wet_ground_parameters(kWetFromS), kTicks);
  ASSERT_EQ(a.size(), b.size());
  double state_gap = 0.0;
  double parameter_gap = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    state_gap =
        std::max(state_gap, (a[k].estimate.state - b[k].estimate.state).cwiseAbs().maxCoeff());
    parameter_gap = std::max(
        parameter_gap, (a[k].estimate.parameters - b[k].estimate.parameters).cwiseAbs().maxCoeff());
  }
  std::printf(
      "recursion vs interior point: state gap %.2e, parameter gap %.2e, %ld of %d QPs "
      "on the backend\n",
      state_gap, parameter_gap, by_recursion.counters().backend_qp_solves, kTicks);
  print("recursion, wet 30-60 s", errors_between(a, kWetFromS + 10.0, 60.0));
  print("interior point, wet 30-60 s", errors_between(b, kWetFromS + 10.0, 60.0));
  // The interior point stops at a KKT residual of 1e-7; in the weakly observable directions
  // (kappa, eta) that leaves primal errors far above 1e-7, which the next windows carry on.
  // Measured gaps 2.2e-6 (state) and 7.6e-5 (traction); the bounds allow over 10x that and
  // stay two orders below the accuracy bounds of the test above.
  EXPECT_LT(state_gap, 1e-4);
  EXPECT_LT(parameter_gap, 3e-3);
  EXPECT_EQ(by_backend.counters().backend_qp_solves, kTicks);
}

}  // namespace
}  // namespace furrow::nmhe
