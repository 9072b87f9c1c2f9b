// SimulatedVehicle, the "sim" hardware: what a run sees through read(), write() and truth().
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/sim/simulated_vehicle.hpp"
#include "sim_test_support.hpp"

namespace furrow::sim {
namespace {

using runtime::Command;
using runtime::Measurement;
using runtime::ParameterSet;
using runtime::ParameterValue;
using runtime::TickCode;
using runtime::TruthSample;
using testing::command;
using testing::make_context;
using testing::noise_free_parameters;
using testing::StraightLineReference;
using testing::table;
namespace out = model::output;

struct Trace {
  std::vector<Measurement> measurements;
  std::vector<TruthSample> truths;
  std::vector<PlantState> plant_states;
};

using CommandAt = std::function<Command(int tick, double time_s)>;

Command turn_and_speed(int tick, double time_s) {
  (void)tick;
  return command(0.3 * std::sin(0.4 * time_s), 0.2 * std::cos(0.3 * time_s), 60.0);
}

/// Reads at k * period_s for k = 0..ticks-1, writing command(k, t) after every read.
Trace drive(SimulatedVehicle& vehicle, int ticks, double period_s, const CommandAt& command_at) {
  Trace trace;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * period_s;
    Measurement measurement;
    EXPECT_EQ(vehicle.read(t, measurement).code, TickCode::ok) << "t = " << t;
    TruthSample truth;
    EXPECT_TRUE(vehicle.truth(truth));
    trace.measurements.push_back(measurement);
    trace.truths.push_back(truth);
    trace.plant_states.push_back(vehicle.plant_state());
    EXPECT_EQ(vehicle.write(command_at(k, t)).code, TickCode::ok);
  }
  return trace;
}

Trace drive(const ParameterSet& parameters, const runtime::PluginContext& context, int ticks,
            double period_s, const CommandAt& command_at) {
  SimulatedVehicle vehicle;
  const runtime::Status status = vehicle.configure(parameters, context);
  EXPECT_TRUE(status.is_ok()) << status.message();
  EXPECT_TRUE(vehicle.activate().is_ok());
  return drive(vehicle, ticks, period_s, command_at);
}

bool identical(const Trace& a, const Trace& b) {
  if (a.measurements.size() != b.measurements.size()) return false;
  for (std::size_t k = 0; k < a.measurements.size(); ++k) {
    if (a.measurements[k].values != b.measurements[k].values) return false;
    if (a.measurements[k].valid != b.measurements[k].valid) return false;
    if (a.truths[k].state != b.truths[k].state) return false;
    if (a.truths[k].parameters != b.truths[k].parameters) return false;
  }
  return true;
}

/// The noise-free outputs y = h(truth) the measurement should scatter around.
model::OutputVector true_outputs(const TruthSample& truth, const PlantState& z) {
  model::OutputVector y;
  y(out::xt) = truth.state(model::state::xt);
  y(out::yt) = truth.state(model::state::yt);
  y(out::xi) = truth.state(model::state::xi);
  y(out::yi) = truth.state(model::state::yi);
  y(out::v) = truth.state(model::state::v);
  y(out::delta_t) = z(plant::delta_t);
  y(out::delta_i) = z(plant::delta_i);
  y(out::hp) = z(plant::hp);
  y(out::beta) = truth.parameters(model::param::beta);
  return y;
}

const StraightLineReference kReference(0.0, 0.0, 0.0, 1.0);

TEST(SimulatedVehicle, SameSeedGivesBitIdenticalMeasurementsAndTruth) {
  const Trace first = drive(ParameterSet{}, make_context(kReference, 42), 300, 0.2, turn_and_speed);
  const Trace second =
      drive(ParameterSet{}, make_context(kReference, 42), 300, 0.2, turn_and_speed);
  EXPECT_TRUE(identical(first, second));
}

TEST(SimulatedVehicle, DifferentSeedsGiveDifferentNoiseOnTheSameTruth) {
  const Trace a = drive(ParameterSet{}, make_context(kReference, 1), 100, 0.2, turn_and_speed);
  const Trace b = drive(ParameterSet{}, make_context(kReference, 2), 100, 0.2, turn_and_speed);
  int equal_values = 0;
  for (std::size_t k = 0; k < a.measurements.size(); ++k) {
    // Commands are open loop, so the plant follows the same path whatever the noise.
    ASSERT_EQ(a.truths[k].state, b.truths[k].state);
    for (int j = 0; j < model::kOutputSize; ++j) {
      equal_values += a.measurements[k].values(j) == b.measurements[k].values(j);
    }
  }
  EXPECT_EQ(equal_values, 0);
}

TEST(SimulatedVehicle, SeedParameterOverridesTheRunSeed) {
  const Trace from_run =
      drive(ParameterSet{}, make_context(kReference, 99), 50, 0.2, turn_and_speed);
  const Trace overridden = drive(table({{"seed", std::int64_t{99}}}), make_context(kReference, 7),
                                 50, 0.2, turn_and_speed);
  EXPECT_TRUE(identical(from_run, overridden));
}

TEST(SimulatedVehicle, ActivateStartsTheSameRunAgain) {
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(ParameterSet{}, make_context(kReference)).is_ok());
  ASSERT_TRUE(vehicle.activate().is_ok());
  const Trace first = drive(vehicle, 80, 0.2, turn_and_speed);
  vehicle.deactivate();
  ASSERT_TRUE(vehicle.activate().is_ok());
  const Trace second = drive(vehicle, 80, 0.2, turn_and_speed);
  EXPECT_TRUE(identical(first, second));
}

TEST(SimulatedVehicle, MeasurementNoiseHasThePapersStandardDeviations) {
  // A vehicle at rest: truth is constant, so every residual is pure sensor noise.
  const int n = 5000;
  const Trace trace = drive(ParameterSet{}, make_context(kReference, 2024), n, 0.2,
                            [](int, double) { return command(0.0, 0.0, 0.0); });
  const double sigmas[model::kOutputSize] = {0.03,   0.03,   0.03, 0.03,  0.1,
                                             0.0175, 0.0175, 3.0,  0.0175};
  for (int j = 0; j < model::kOutputSize; ++j) {
    double sum = 0.0, sum_squares = 0.0;
    for (int k = 0; k < n; ++k) {
      const double residual =
          trace.measurements[k].values(j) - true_outputs(trace.truths[k], trace.plant_states[k])(j);
      sum += residual;
      sum_squares += residual * residual;
    }
    const double mean = sum / n;
    const double std_dev = std::sqrt((sum_squares - n * mean * mean) / (n - 1));
    // The sample std has a relative spread 1/sqrt(2n) = 1 %: 5 % is a five-sigma bound.
    EXPECT_LT(std::abs(std_dev - sigmas[j]) / sigmas[j], 0.05) << model::kOutputNames[j];
    // The sample mean has spread sigma / sqrt(n): a three-sigma bound.
    EXPECT_LT(std::abs(mean), 3.0 * sigmas[j] / std::sqrt(n)) << model::kOutputNames[j];
  }
}

TEST(SimulatedVehicle, ZeroSigmasMeasureTheTruthExactly) {
  const Trace trace =
      drive(noise_free_parameters(), make_context(kReference), 200, 0.2, turn_and_speed);
  for (std::size_t k = 0; k < trace.measurements.size(); ++k) {
    ASSERT_EQ(trace.measurements[k].values, true_outputs(trace.truths[k], trace.plant_states[k]))
        << "tick " << k;
    for (const bool valid : trace.measurements[k].valid) ASSERT_TRUE(valid);
  }
}

TEST(SimulatedVehicle, StartsAtTheReferenceStartWithTheConfiguredOffsets) {
  const StraightLineReference reference(10.0, 20.0, 0.5, 1.0);
  ParameterSet parameters = noise_free_parameters();
  parameters.set("initial_offset_lateral_m", 1.0);
  parameters.set("initial_heading_offset_rad", 0.1);
  parameters.set("initial_speed_mps", 1.2);
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(parameters, make_context(reference)).is_ok());
  TruthSample truth;
  EXPECT_FALSE(vehicle.truth(truth));  // Nothing to report before the first read.
  Measurement measurement;
  ASSERT_EQ(vehicle.read(0.0, measurement).code, TickCode::ok);
  ASSERT_TRUE(vehicle.truth(truth));
  // 1 m to the left of the reference heading 0.5 rad; yaw 0.6 rad; trailer aligned, its
  // wheel 1.3 m behind the hinge 1.1 m ahead: 0.2 m behind the rear wheel.
  EXPECT_DOUBLE_EQ(truth.state(model::state::xt), 10.0 - std::sin(0.5));
  EXPECT_DOUBLE_EQ(truth.state(model::state::yt), 20.0 + std::cos(0.5));
  EXPECT_DOUBLE_EQ(truth.state(model::state::psit), 0.6);
  EXPECT_DOUBLE_EQ(truth.state(model::state::psii), 0.6);
  EXPECT_NEAR(truth.state(model::state::xi), 10.0 - std::sin(0.5) - 0.2 * std::cos(0.6), 1e-12);
  EXPECT_NEAR(truth.state(model::state::yi), 20.0 + std::cos(0.5) - 0.2 * std::sin(0.6), 1e-12);
  EXPECT_EQ(truth.state(model::state::v), 1.2);
  EXPECT_EQ(truth.parameters, model::full_traction(0.0));
  // Without any command the hydrostat holds the initial speed.
  ASSERT_EQ(vehicle.read(10.0, measurement).code, TickCode::ok);
  EXPECT_NEAR(measurement.values(out::v), 1.2, 1e-12);
  EXPECT_NEAR(measurement.values(out::hp), 75.0, 1e-12);
}

TEST(SimulatedVehicle, StraightDriveAtHp50SettlesAtGroundSpeedMuKHp) {
  ParameterSet parameters = noise_free_parameters();
  parameters.set("traction.mu", 0.75);
  const Trace trace = drive(parameters, make_context(kReference), 201, 0.2,
                            [](int, double) { return command(0.0, 0.0, 50.0); });
  const TruthSample& last = trace.truths.back();
  // 40 s is 19.5 speed time constants after the hydrostat's 1 s ramp: v = K HP = 0.8 m/s.
  EXPECT_NEAR(last.state(model::state::v), 0.8, 1e-6);
  const double ground_speed =
      (last.state(model::state::xt) - trace.truths[195].state(model::state::xt)) / 1.0;
  EXPECT_NEAR(ground_speed, 0.75 * 0.8, 1e-6);
  EXPECT_EQ(last.parameters(model::param::mu), 0.75);
}

/// Reads every 10 ms for duration_s under one command; returns the plant states.
std::vector<PlantState> step_response(const ParameterSet& parameters, const Command& step,
                                      double duration_s) {
  SimulatedVehicle vehicle;
  EXPECT_TRUE(vehicle.configure(parameters, make_context(kReference)).is_ok());
  Measurement measurement;
  std::vector<PlantState> states;
  EXPECT_EQ(vehicle.read(0.0, measurement).code, TickCode::ok);
  EXPECT_EQ(vehicle.write(step).code, TickCode::ok);
  states.push_back(vehicle.plant_state());
  const int ticks = static_cast<int>(std::lround(duration_s / 0.01));
  for (int k = 1; k <= ticks; ++k) {
    EXPECT_EQ(vehicle.read(k * 0.01, measurement).code, TickCode::ok);
    states.push_back(vehicle.plant_state());
  }
  return states;
}

TEST(SimulatedVehicle, SmallSteeringStepReaches63PercentAfterOneTimeConstant) {
  // 0.1 rad with T = 0.3 s starts at 0.33 rad/s, below the 0.5 rad/s limit: a pure lag.
  const std::vector<PlantState> states =
      step_response(noise_free_parameters(), command(0.1, -0.1, 0.0), 1.0);
  const double at_one_tau_t = states[30](plant::delta_t);
  const double at_one_tau_i = states[30](plant::delta_i);
  // 1 - e^-1 of the step; RK4 at 10 ms on a 0.3 s lag is exact to ~1e-9.
  EXPECT_NEAR(at_one_tau_t, 0.1 * (1.0 - std::exp(-1.0)), 1e-8);
  EXPECT_NEAR(at_one_tau_i, -0.1 * (1.0 - std::exp(-1.0)), 1e-8);
}

TEST(SimulatedVehicle, LargeSteeringStepMovesAtTheRateLimit) {
  const std::vector<PlantState> states =
      step_response(noise_free_parameters(), command(0.5, 0.0, 0.0), 3.0);
  double fastest = 0.0;
  for (std::size_t k = 1; k < states.size(); ++k) {
    fastest = std::max(fastest, (states[k](plant::delta_t) - states[k - 1](plant::delta_t)) / 0.01);
  }
  EXPECT_NEAR(fastest, 0.5, 1e-9);
  // Rate limited while the lag would ask for more: until 0.5 - delta = 0.5 * 0.3, at 0.7 s.
  EXPECT_NEAR(states[50](plant::delta_t), 0.25, 1e-9);
  EXPECT_NEAR(states[70](plant::delta_t), 0.35, 1e-9);
  // Then a lag from 0.35: 0.5 - 0.15 e^-1 one time constant later.
  EXPECT_NEAR(states[100](plant::delta_t), 0.5 - 0.15 * std::exp(-1.0), 1e-6);
}

TEST(SimulatedVehicle, SteeringSaturatesAt35And25Degrees) {
  const std::vector<PlantState> states =
      step_response(noise_free_parameters(), command(1.0, -1.0, 0.0), 5.0);
  EXPECT_NEAR(states.back()(plant::delta_t), 35.0 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(states.back()(plant::delta_i), -25.0 * M_PI / 180.0, 1e-6);
}

TEST(SimulatedVehicle, HydrostatIsRateLimitedAndClampedTo0To100Percent) {
  // 50 %/s limit, T = 0.2 s: ramps until 10 % short of the target.
  const std::vector<PlantState> up =
      step_response(noise_free_parameters(), command(0.0, 0.0, 150.0), 4.0);
  EXPECT_NEAR(up[40](plant::hp), 20.0, 1e-9);
  // At 90 % after 1.8 s, then a lag: 10 e^(-2.2 / 0.2) = 1.7e-4 % short at 4 s, never above.
  EXPECT_NEAR(up.back()(plant::hp), 100.0 - 10.0 * std::exp(-11.0), 1e-6);
  for (const PlantState& z : up) ASSERT_LE(z(plant::hp), 100.0);
  ParameterSet parameters = noise_free_parameters();
  parameters.set("initial_speed_mps", 0.8);  // Starts at HP 50.
  const std::vector<PlantState> down = step_response(parameters, command(0.0, 0.0, -20.0), 3.0);
  EXPECT_NEAR(down[40](plant::hp), 30.0, 1e-9);
  EXPECT_NEAR(down.back()(plant::hp), 10.0 * std::exp(-11.0), 1e-6);
  for (const PlantState& z : down) ASSERT_GE(z(plant::hp), 0.0);
}

TEST(SimulatedVehicle, TractionStepsChangeTheTruthAtTheirStartTimes) {
  ParameterSet parameters = noise_free_parameters();
  parameters.set("traction.mode", std::string("steps"));
  parameters.set("traction.steps",
                 std::vector<ParameterSet>{
                     table({{"start_s", 2.0}, {"mu", 0.6}, {"kappa", 0.7}, {"eta", 0.8}}),
                     table({{"start_s", 3.1}, {"mu", 0.9}, {"kappa", 1.0}, {"eta", 0.5}})});
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(parameters, make_context(kReference)).is_ok());
  const std::vector<std::string> names = vehicle.diagnostic_names();
  ASSERT_EQ(names, (std::vector<std::string>{
                       "gnss_dropout", "gnss_outlier", "mu_true", "kappa_true", "eta_true",
                       "rejected_commands", "fault_sensor", "fault_read", "fault_write",
                       "fault_latency", "fault_actuator", "fault_traction", "rx_delta_t",
                       "rx_delta_i", "rx_hp", "rx_mode", "bad_commands"}));
  const Trace trace = drive(vehicle, 25, 0.2, turn_and_speed);
  for (std::size_t k = 0; k < trace.truths.size(); ++k) {
    const double t = trace.measurements[k].time_s;
    const model::ParameterVector& p = trace.truths[k].parameters;
    const double expected_mu = t < 2.0 ? 1.0 : (t < 3.1 ? 0.6 : 0.9);
    const double expected_eta = t < 2.0 ? 1.0 : (t < 3.1 ? 0.8 : 0.5);
    EXPECT_EQ(p(model::param::mu), expected_mu) << "t = " << t;
    EXPECT_EQ(p(model::param::eta), expected_eta) << "t = " << t;
  }
  double values[6];
  vehicle.diagnostics(values);
  EXPECT_EQ(values[2], 0.9);
  EXPECT_EQ(values[3], 1.0);
  EXPECT_EQ(values[4], 0.5);
}

TEST(SimulatedVehicle, WetPatchChangesTheTruthWhereTheTractorIs) {
  ParameterSet parameters = noise_free_parameters();
  parameters.set("initial_speed_mps", 1.0);
  parameters.set("traction.mode", std::string("patches"));
  parameters.set("traction.patch_transition_m", 2.0);
  parameters.set("traction.patches", std::vector<ParameterSet>{table({{"x_min_m", 10.0},
                                                                      {"x_max_m", 20.0},
                                                                      {"y_min_m", -5.0},
                                                                      {"y_max_m", 5.0},
                                                                      {"mu", 0.5},
                                                                      {"kappa", 0.5},
                                                                      {"eta", 0.5}})});
  const Trace trace = drive(parameters, make_context(kReference), 200, 0.2,
                            [](int, double) { return command(0.0, 0.0, 62.5); });
  int inside = 0, outside = 0, blended = 0;
  for (const TruthSample& truth : trace.truths) {
    const double x = truth.state(model::state::xt);
    const double mu = truth.parameters(model::param::mu);
    if (x < 8.0 || x > 22.0) {
      EXPECT_EQ(mu, 1.0) << "x = " << x;
      ++outside;
    } else if (x >= 10.0 && x <= 20.0) {
      EXPECT_EQ(mu, 0.5) << "x = " << x;
      ++inside;
    } else {
      EXPECT_GT(mu, 0.5) << "x = " << x;
      EXPECT_LT(mu, 1.0) << "x = " << x;
      ++blended;
    }
  }
  // The tractor crossed all three zones (and slowed to half ground speed on the patch).
  EXPECT_GT(inside, 10);
  EXPECT_GT(outside, 10);
  EXPECT_GT(blended, 4);
}

TEST(SimulatedVehicle, GnssDropoutInvalidatesExactlyTheWindowAndKeepsTheNoiseSequence) {
  ParameterSet parameters;
  parameters.set("gnss.dropouts",
                 std::vector<ParameterSet>{table({{"start_s", 1.1}, {"duration_s", 0.8}}),
                                           table({{"start_s", 4.0}, {"duration_s", 0.5}})});
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(parameters, make_context(kReference)).is_ok());
  std::vector<double> dropout_flags;
  Trace with_dropouts;
  for (int k = 0; k < 40; ++k) {
    Measurement measurement;
    ASSERT_EQ(vehicle.read(k * 0.2, measurement).code, TickCode::ok);
    with_dropouts.measurements.push_back(measurement);
    double values[6];
    vehicle.diagnostics(values);
    dropout_flags.push_back(values[0]);
    ASSERT_EQ(vehicle.write(turn_and_speed(k, k * 0.2)).code, TickCode::ok);
  }
  const Trace without = drive(ParameterSet{}, make_context(kReference), 40, 0.2, turn_and_speed);
  for (int k = 0; k < 40; ++k) {
    const Measurement& m = with_dropouts.measurements[k];
    // Ticks 6..9 (1.2..1.8 s) lie in [1.1, 1.9); ticks 20..22 (4.0..4.4 s) in [4.0, 4.5).
    const bool expected_dropout = (k >= 6 && k <= 9) || (k >= 20 && k <= 22);
    EXPECT_EQ(m.gnss_valid(), !expected_dropout) << "tick " << k;
    EXPECT_EQ(dropout_flags[k], expected_dropout ? 1.0 : 0.0) << "tick " << k;
    for (const int j : {out::v, out::delta_t, out::delta_i, out::hp, out::beta}) {
      EXPECT_TRUE(m.valid[j]);
      // The other sensors see exactly the noise of a run without dropouts.
      EXPECT_EQ(m.values(j), without.measurements[k].values(j));
    }
    if (!expected_dropout) {
      EXPECT_EQ(m.values, without.measurements[k].values) << "tick " << k;
    } else {
      // Without a fix the receiver repeats its last one (tick 5 or tick 19).
      const int last_fix = k <= 9 ? 5 : 19;
      for (const int j : {out::xt, out::yt, out::xi, out::yi}) {
        EXPECT_EQ(m.values(j), without.measurements[last_fix].values(j)) << "tick " << k;
      }
    }
  }
}

TEST(SimulatedVehicle, GnssDropoutStartsInclusiveAndEndsExclusive) {
  ParameterSet parameters;
  parameters.set("gnss.dropouts",
                 std::vector<ParameterSet>{table({{"start_s", 1.0}, {"duration_s", 0.5}})});
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(parameters, make_context(kReference)).is_ok());
  Measurement m;
  for (const auto& [t, valid] :
       {std::pair{0.0, true}, std::pair{0.999, true}, std::pair{1.0, false},
        std::pair{1.499, false}, std::pair{1.5, true}}) {
    ASSERT_EQ(vehicle.read(t, m).code, TickCode::ok);
    EXPECT_EQ(m.gnss_valid(), valid) << "t = " << t;
  }
}

TEST(SimulatedVehicle, OutlierBurstOffsetsAllFourGnssCoordinates) {
  ParameterSet parameters;
  parameters.set(
      "gnss.outliers",
      std::vector<ParameterSet>{table({{"start_s", 2.0}, {"duration_s", 1.0}, {"offset_m", 3.5}})});
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(parameters, make_context(kReference)).is_ok());
  const Trace with_burst = drive(vehicle, 25, 0.2, turn_and_speed);
  double values[6];
  vehicle.diagnostics(values);
  EXPECT_EQ(values[1], 0.0);  // Over by 4.8 s.
  const Trace without = drive(ParameterSet{}, make_context(kReference), 25, 0.2, turn_and_speed);
  for (int k = 0; k < 25; ++k) {
    const bool in_burst = k >= 10 && k <= 14;  // [2.0, 3.0) s.
    const Measurement& m = with_burst.measurements[k];
    EXPECT_TRUE(m.gnss_valid());
    for (const int j : {out::xt, out::yt, out::xi, out::yi}) {
      EXPECT_NEAR(m.values(j) - without.measurements[k].values(j), in_burst ? 3.5 : 0.0, 1e-12)
          << "tick " << k;
    }
    for (const int j : {out::v, out::delta_t, out::delta_i, out::hp, out::beta}) {
      EXPECT_EQ(m.values(j), without.measurements[k].values(j));
    }
  }
}

TEST(SimulatedVehicle, NonFiniteCommandIsRejectedAndTheLastValidOneKept) {
  const auto valid_then_nan = [](int tick, double) {
    if (tick < 5) return command(0.2, -0.1, 50.0);
    Command bad = command(0.2, -0.1, 50.0);
    bad.input(tick % 3) = tick % 2 ? std::numeric_limits<double>::quiet_NaN()
                                   : std::numeric_limits<double>::infinity();
    return bad;
  };
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(noise_free_parameters(), make_context(kReference)).is_ok());
  Trace rejected;
  for (int k = 0; k < 30; ++k) {
    Measurement m;
    ASSERT_EQ(vehicle.read(k * 0.2, m).code, TickCode::ok);
    TruthSample truth;
    ASSERT_TRUE(vehicle.truth(truth));
    rejected.truths.push_back(truth);
    rejected.measurements.push_back(m);
    const runtime::TickStatus status = vehicle.write(valid_then_nan(k, k * 0.2));
    if (k < 5) {
      EXPECT_EQ(status.code, TickCode::ok);
    } else {
      EXPECT_EQ(status.code, TickCode::failed);
      EXPECT_EQ(status.message, "non-finite command");
    }
  }
  double values[6];
  vehicle.diagnostics(values);
  EXPECT_EQ(values[5], 25.0);
  const Trace kept = drive(noise_free_parameters(), make_context(kReference), 30, 0.2,
                           [](int, double) { return command(0.2, -0.1, 50.0); });
  EXPECT_TRUE(identical(rejected, kept));
  for (const Measurement& m : rejected.measurements) ASSERT_TRUE(m.values.allFinite());
}

TEST(SimulatedVehicle, SafeStopBringsTheHydrostatToZeroAndHoldsTheSteering) {
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(noise_free_parameters(), make_context(kReference)).is_ok());
  const Trace driving =
      drive(vehicle, 26, 0.2, [](int, double) { return command(0.25, -0.15, 80.0); });
  const PlantState at_stop = vehicle.plant_state();
  ASSERT_GT(at_stop(plant::v), 0.5);
  Command stop = command(0.5, 0.5, std::numeric_limits<double>::quiet_NaN());
  stop.mode = runtime::CommandMode::safe_stop;
  EXPECT_EQ(vehicle.write(stop).code, TickCode::ok);  // Honoured whatever its input says.
  Measurement m;
  ASSERT_EQ(vehicle.read(30.0, m).code, TickCode::ok);
  const PlantState stopped = vehicle.plant_state();
  EXPECT_EQ(stopped(plant::delta_t), at_stop(plant::delta_t));
  EXPECT_EQ(stopped(plant::delta_i), at_stop(plant::delta_i));
  // The hydrostat's 1.6 s ramp down ends in a lag: below 1e-12 % after 28 s.
  EXPECT_LT(stopped(plant::hp), 1e-12);
  // 25 s after the 1.6 s hydrostat ramp: v < 1.3 e^(-25/2.05) ~ 7e-6 m/s.
  EXPECT_LT(stopped(plant::v), 1e-5);
}

TEST(SimulatedVehicle, RefusesToRunBackwardsOrUnconfigured) {
  SimulatedVehicle vehicle;
  Measurement m;
  EXPECT_EQ(vehicle.read(0.0, m).message, "sim not configured");
  EXPECT_EQ(vehicle.write(command(0, 0, 0)).message, "sim not configured");
  ASSERT_TRUE(vehicle.configure(ParameterSet{}, make_context(kReference)).is_ok());
  ASSERT_EQ(vehicle.read(1.0, m).code, TickCode::ok);
  const runtime::TickStatus backwards = vehicle.read(0.5, m);
  EXPECT_EQ(backwards.code, TickCode::failed);
  EXPECT_EQ(backwards.message, "read time went backwards");
  const runtime::TickStatus not_a_time = vehicle.read(std::nan(""), m);
  EXPECT_EQ(not_a_time.message, "non-finite read time");
  EXPECT_EQ(m.time_s, 1.0);  // The failed reads left the last measurement alone.
}

/// A broken reference whose start pose is not a number.
class NotANumberReference final : public reference::Reference {
 public:
  reference::ReferencePoint at(double time_s) const noexcept override {
    reference::ReferencePoint point;
    point.time_s = time_s;
    point.state.setConstant(std::numeric_limits<double>::quiet_NaN());
    return point;
  }
  double duration_s() const noexcept override { return 1.0; }
};

TEST(SimulatedVehicle, RefusesToStartFromANonFiniteReferencePose) {
  const NotANumberReference reference;
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(ParameterSet{}, make_context(reference)).is_ok());
  Measurement m;
  EXPECT_EQ(vehicle.read(0.0, m).message, "the reference's start pose is not finite");
  TruthSample truth;
  EXPECT_FALSE(vehicle.truth(truth));
}

TEST(SimulatedVehicle, AFailedReconfigureLeavesItUnconfigured) {
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(ParameterSet{}, make_context(kReference)).is_ok());
  EXPECT_FALSE(vehicle.configure(table({{"step_s", -1.0}}), make_context(kReference)).is_ok());
  Measurement m;
  EXPECT_EQ(vehicle.read(0.0, m).message, "sim not configured");
}

}  // namespace
}  // namespace furrow::sim
