// The "nmhe" plugin class: declared parameters with the paper's defaults, configuration
// errors that name the key, the Estimate it publishes, the start on the first GNSS fix, and a
// failed QP that yields TickStatus::failed with the last good estimate instead of NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "furrow/nmhe/nmhe_estimator.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

runtime::PluginContext context_with_period(double period_s) {
  runtime::PluginContext context;
  context.instance_name = "estimator";
  context.period_s = period_s;
  return context;
}

/// Measurements of the sim's slalom, for feeding an estimator by hand.
std::vector<runtime::Measurement> slalom_measurements(int ticks) {
  static const testing::StartPose start;
  sim::SimulatedVehicle vehicle;
  std::vector<runtime::Measurement> out;
  if (!vehicle.configure(runtime::ParameterSet{}, testing::drive_context(start, 4))) return out;
  if (!vehicle.activate()) return out;
  runtime::Measurement m;
  for (int k = 0; k < ticks; ++k) {
    (void)vehicle.read(0.2 * k, m);
    out.push_back(m);
    (void)vehicle.write(testing::slalom_command(0.2 * k));
  }
  return out;
}

TEST(NmheEstimatorPlugin, DeclaresThePapersSigmasAndTheTractionRandomWalkThatHolds) {
  const runtime::ParameterSchema schema = NmheEstimator::schema();
  const auto real_default = [&](const char* key) {
    const runtime::ParameterSpec* spec = schema.find(key);
    EXPECT_NE(spec, nullptr) << key;
    return spec ? std::get<double>(*spec->default_value) : 0.0;
  };
  EXPECT_DOUBLE_EQ(real_default(keys::kHorizon), 3.0);
  EXPECT_DOUBLE_EQ(real_default(keys::kSigmaPosition), 0.03);
  EXPECT_DOUBLE_EQ(real_default(keys::kSigmaSpeed), 0.1);
  EXPECT_DOUBLE_EQ(real_default(keys::kSigmaTractorSteering), 0.0175);
  EXPECT_DOUBLE_EQ(real_default(keys::kSigmaTrailerSteering), 0.0175);
  EXPECT_DOUBLE_EQ(real_default(keys::kSigmaHydrostat), 3.0);
  EXPECT_DOUBLE_EQ(real_default(keys::kSigmaDrawbar), 0.0175);
  EXPECT_NEAR(real_default(keys::kDrawbarLimit), 20.0 * M_PI / 180.0, 1e-12);
  const runtime::ParameterSpec* d = schema.find(keys::kDUpdate);
  ASSERT_NE(d, nullptr);
  // The paper's D_update except the traction: 0.25 per period (the paper) lets kappa and eta
  // wander over their whole range within one window (docs/nmhe.md, "Arrival cost").
  EXPECT_EQ(std::get<std::vector<double>>(*d->default_value),
            (std::vector<double>{10, 10, 0.1, 10, 10, 0.1, 0.01, 1e-4, 1e-4, 1, 1}));
  EXPECT_DOUBLE_EQ(real_default(keys::kGatingProbability), 0.999);
  EXPECT_DOUBLE_EQ(real_default(keys::kGatingModelError), 0.1);
  const runtime::ParameterSpec* gating = schema.find(keys::kGatingEnabled);
  ASSERT_NE(gating, nullptr);
  EXPECT_TRUE(std::get<bool>(*gating->default_value));
}

TEST(NmheEstimatorPlugin, DefaultWindowIsFifteenIntervalsAtTheFivehertzPeriod) {
  NmheEstimator estimator;
  ASSERT_TRUE(estimator.configure(runtime::ParameterSet{}, context_with_period(0.2)).is_ok());
  ASSERT_NE(estimator.estimator(), nullptr);
  EXPECT_EQ(estimator.estimator()->intervals(), 15);
  // x (with the hitch link's yaw in the trailer-yaw slot), mu, kappa, eta; beta is psi^t minus
  // the link's yaw, so the inputs are the three actuators alone.
  EXPECT_EQ(estimator.estimator()->solver().state_size(), 10);
  EXPECT_EQ(estimator.estimator()->solver().input_size(), 3);
}

TEST(NmheEstimatorPlugin, RejectsAWindowThatIsNotAWholeNumberOfPeriods) {
  NmheEstimator estimator;
  runtime::ParameterSet parameters;
  parameters.set(keys::kHorizon, 3.1);
  const runtime::Status status = estimator.configure(parameters, context_with_period(0.2));
  ASSERT_FALSE(status.is_ok());
  EXPECT_EQ(status.message(),
            "nmhe: horizon_s: 3.1 s must be a whole number (1..200) of control periods "
            "run.period_s = 0.2 s");
}

TEST(NmheEstimatorPlugin, RejectsANonPositiveDUpdateEntryByIndex) {
  NmheEstimator estimator;
  runtime::ParameterSet parameters;
  parameters.set(keys::kDUpdate,
                 std::vector<double>{10, 10, 0.1, 10, 10, 0.1, 0.25, 0.0, 0.25, 1, 1});
  const runtime::Status status = estimator.configure(parameters, context_with_period(0.2));
  ASSERT_FALSE(status.is_ok());
  EXPECT_EQ(status.message(), "nmhe: arrival.d_update[7]: value 0 is below the minimum 1e-12");
}

TEST(NmheEstimatorPlugin, WaitsForTheFirstGnssFixThenPublishesALearntTractionEstimate) {
  NmheEstimator estimator;
  ASSERT_TRUE(estimator.configure(runtime::ParameterSet{}, context_with_period(0.2)).is_ok());
  ASSERT_TRUE(estimator.activate().is_ok());
  const auto samples = slalom_measurements(30);
  ASSERT_EQ(samples.size(), 30u);
  runtime::Measurement no_fix = samples[0];
  no_fix.valid[model::output::xt] = false;
  runtime::Estimate estimate;
  estimate.time_s = -1.0;
  const runtime::TickStatus waiting = estimator.feedback(no_fix, runtime::Command{}, estimate);
  EXPECT_EQ(waiting.code, runtime::TickCode::failed);
  EXPECT_EQ(waiting.message, "nmhe waiting for the first GNSS fix");
  EXPECT_EQ(estimate.time_s, -1.0);  // Untouched.
  for (const auto& m : samples) {
    const runtime::TickStatus status = estimator.feedback(m, runtime::Command{}, estimate);
    EXPECT_TRUE(status.usable()) << status.message;
    EXPECT_TRUE(estimator.prepare().usable());
  }
  EXPECT_TRUE(estimate.traction_estimated);
  EXPECT_DOUBLE_EQ(estimate.time_s, samples.back().time_s);
  std::vector<double> diagnostics(estimator.diagnostic_names().size());
  estimator.diagnostics(diagnostics);
  EXPECT_EQ(estimator.diagnostic_names()[2], "kkt_residual");
  EXPECT_EQ(diagnostics[0], 0.0);   // status ok
  EXPECT_GE(diagnostics[1], 0.0);   // QP iterations (0: solved by the prepared recursion)
  EXPECT_LT(diagnostics[2], 1e-6);  // KKT residual below the QP tolerance scale
  EXPECT_EQ(diagnostics[5], 16.0);  // full window
  ASSERT_EQ(estimator.diagnostic_names()[8], "backend_qp_solves");
  EXPECT_LE(diagnostics[8], 30.0);  // At most one per tick.
  ASSERT_EQ(estimator.diagnostic_names().size(), 14u);
  EXPECT_EQ(estimator.diagnostic_names()[9], "rejected_gnss");
  EXPECT_EQ(estimator.diagnostic_names()[11], "gnss_used");
  EXPECT_EQ(estimator.diagnostic_names()[13], "heading_std_rad");
  EXPECT_EQ(diagnostics[9], 0.0);   // No fix refused.
  EXPECT_EQ(diagnostics[11], 1.0);  // This tick's fix fused.
  EXPECT_GT(diagnostics[13], 0.0);  // The heading's standard deviation, finite and positive.
  EXPECT_LT(diagnostics[13], 1.0);
}

TEST(NmheEstimatorPlugin, WindowConstantDrawbarModelEstimatesBetaAsAnAugmentedState) {
  NmheEstimator estimator;
  runtime::ParameterSet parameters;
  parameters.set(keys::kDrawbarModel, std::string("window_constant"));
  ASSERT_TRUE(estimator.configure(parameters, context_with_period(0.2)).is_ok());
  ASSERT_TRUE(estimator.activate().is_ok());
  EXPECT_EQ(estimator.estimator()->solver().state_size(), 11);  // x, mu, kappa, eta, beta.
  EXPECT_EQ(estimator.estimator()->solver().input_size(), 3);
  const auto samples = slalom_measurements(40);
  runtime::Estimate estimate;
  for (const auto& m : samples) {
    const runtime::TickStatus status = estimator.feedback(m, runtime::Command{}, estimate);
    EXPECT_TRUE(status.usable()) << status.message;
    EXPECT_TRUE(testing::within_bounds(estimate, NmheOptions{}.drawbar_limit_rad));
    EXPECT_TRUE(estimator.prepare().usable());
  }
  // One beta for the whole window (its bound checked on every tick above); the tractor is
  // still within 0.15 m (5 GNSS sigmas) of its last fix.
  EXPECT_LT(std::hypot(estimate.state(0) - samples.back().values(0),
                       estimate.state(1) - samples.back().values(1)),
            0.15);
}

/// Solves with riccati_ipm until told to fail, then reports a numerical error and leaves NaN
/// in the solution, as a broken backend might.
class SwitchableQpSolver final : public ocp::OcpQpSolver {
 public:
  explicit SwitchableQpSolver(const bool* fail)
      : inner_(ocp::make_qp_solver("riccati_ipm")), fail_(fail) {}
  std::string_view name() const noexcept override { return "switchable"; }
  void setup(const ocp::OcpQpDimensions& d, const ocp::QpSolverOptions& o) override {
    inner_->setup(d, o);
  }
  ocp::QpSolveReport solve(const ocp::OcpQp& qp, ocp::OcpQpSolution& s) noexcept override {
    if (!*fail_) return inner_->solve(qp, s);
    for (auto& x : s.x) x.setConstant(std::numeric_limits<double>::quiet_NaN());
    ocp::QpSolveReport report;
    report.status = ocp::QpStatus::numerical_error;
    report.message = "factorisation failed";
    report.solution_usable = false;
    return report;
  }

 private:
  std::unique_ptr<ocp::OcpQpSolver> inner_;
  const bool* fail_;
};

TEST(NmheEstimatorPlugin, AFailedQpReturnsFailedAndKeepsTheLastGoodEstimate) {
  bool fail = false;
  NmheOptions options;
  options.qp_prepared_recursion = false;  // Every QP goes to the (failing) backend.
  Nmhe nmhe(options, model::VehicleConstants{}, std::make_unique<SwitchableQpSolver>(&fail));
  const auto samples = slalom_measurements(40);
  runtime::Estimate estimate;
  for (int k = 0; k < 25; ++k) {
    ASSERT_TRUE(nmhe.feedback(samples[k], estimate).usable());
    ASSERT_TRUE(nmhe.prepare().usable());
  }
  const runtime::Estimate last_good = estimate;
  fail = true;
  for (int k = 25; k < 28; ++k) {
    const runtime::TickStatus status = nmhe.feedback(samples[k], estimate);
    EXPECT_EQ(status.code, runtime::TickCode::failed);
    EXPECT_EQ(status.message, "nmhe qp failed; last good estimate kept");
    EXPECT_TRUE(estimate.state.allFinite());
    EXPECT_EQ(estimate.state, last_good.state);
    EXPECT_EQ(estimate.parameters, last_good.parameters);
    EXPECT_DOUBLE_EQ(estimate.time_s, samples[k].time_s);
    EXPECT_TRUE(nmhe.prepare().usable());
  }
  EXPECT_EQ(nmhe.counters().failed_qps, 3);
  fail = false;
  runtime::TickStatus status{};
  for (int k = 28; k < 40; ++k) {
    status = nmhe.feedback(samples[k], estimate);
    ASSERT_TRUE(nmhe.prepare().usable());
  }
  EXPECT_EQ(status.code, runtime::TickCode::ok);
  // Back on track: the tractor estimate is within 0.1 m (about 3 GNSS sigmas) of the fix.
  EXPECT_LT(std::hypot(estimate.state(0) - samples[39].values(0),
                       estimate.state(1) - samples[39].values(1)),
            0.1);
}

}  // namespace
}  // namespace furrow::nmhe
