// The sim's injected faults do what docs/sim.md "Faults" says, each only inside its window
// [start_s, start_s + duration_s): corrupted channels, failing and slow driver calls, stuck and
// saturated actuators, traction losses; and the sim records every command it was handed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "furrow/sim/simulated_vehicle.hpp"
#include "sim_test_support.hpp"

namespace furrow::sim {
namespace {

namespace out = model::output;
using runtime::ParameterSet;

ParameterSet with_faults(const char* key, std::vector<ParameterSet> faults) {
  ParameterSet parameters = testing::noise_free_parameters();
  parameters.set(key, std::move(faults));
  return parameters;
}

ParameterSet window(double start_s, double duration_s,
                    std::initializer_list<std::pair<const char*, runtime::ParameterValue>> rest) {
  ParameterSet set = testing::table(rest);
  set.set("start_s", start_s);
  set.set("duration_s", duration_s);
  return set;
}

class FaultedVehicle {
 public:
  explicit FaultedVehicle(const ParameterSet& parameters) {
    const runtime::Status status = vehicle.configure(parameters, testing::make_context(reference));
    EXPECT_TRUE(status.is_ok()) << status.message();
    names = vehicle.diagnostic_names();
  }
  runtime::Measurement read(double time_s) {
    runtime::Measurement measurement;
    last_read = vehicle.read(time_s, measurement);
    return measurement;
  }
  double diagnostic(const std::string& name) const {
    std::vector<double> values(names.size());
    vehicle.diagnostics(values);
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (names[j] == name) return values[j];
    }
    ADD_FAILURE() << "no diagnostic " << name;
    return std::nan("");
  }

  testing::StraightLineReference reference{0.0, 0.0, 0.0, 1.0};
  SimulatedVehicle vehicle;
  std::vector<std::string> names;
  runtime::TickStatus last_read = runtime::TickStatus::ok();
};

TEST(SimFaultInjection, ANanChannelReadsNanFlaggedValidOnlyInsideItsWindow) {
  FaultedVehicle sim(with_faults(
      "faults.sensors",
      {window(1.0, 1.0, {{"channel", std::string("v")}, {"mode", std::string("nan")}})}));
  for (const double t : {0.0, 0.8, 1.0, 1.8, 2.0}) {
    const runtime::Measurement y = sim.read(t);
    ASSERT_TRUE(sim.last_read.usable());
    const bool inside = t >= 1.0 && t < 2.0;
    EXPECT_EQ(std::isnan(y.values(out::v)), inside) << t;
    EXPECT_TRUE(y.valid[out::v]) << t;
    EXPECT_TRUE(std::isfinite(y.values(out::xt))) << t;
    EXPECT_EQ(sim.diagnostic("fault_sensor"), inside ? 1.0 : 0.0) << t;
  }
}

TEST(SimFaultInjection, AnInfFaultOnGnssHitsTheFourPositionsAndNothingElse) {
  FaultedVehicle sim(with_faults(
      "faults.sensors",
      {window(0.0, 5.0, {{"channel", std::string("gnss")}, {"mode", std::string("inf")}})}));
  const runtime::Measurement y = sim.read(0.4);
  for (const int j : {out::xt, out::yt, out::xi, out::yi}) {
    EXPECT_EQ(y.values(j), std::numeric_limits<double>::infinity()) << j;
    EXPECT_TRUE(y.valid[j]) << j;
  }
  for (const int j : {out::v, out::delta_t, out::delta_i, out::hp, out::beta}) {
    EXPECT_TRUE(std::isfinite(y.values(j))) << j;
  }
}

TEST(SimFaultInjection, AFrozenChannelRepeatsTheValueDeliveredBeforeItsWindow) {
  FaultedVehicle sim(with_faults(
      "faults.sensors",
      {window(1.0, 2.0, {{"channel", std::string("v")}, {"mode", std::string("frozen")}})}));
  (void)sim.read(0.0);
  ASSERT_TRUE(sim.vehicle.write(testing::command(0.0, 0.0, 80.0)).usable());
  const double before = sim.read(0.8).values(out::v);
  ASSERT_GT(before, 0.1);  // The vehicle is accelerating, so a frozen value is visible.
  for (const double t : {1.0, 2.0, 2.8}) EXPECT_EQ(sim.read(t).values(out::v), before) << t;
  EXPECT_GT(sim.read(3.0).values(out::v), before + 0.1);
}

TEST(SimFaultInjection, AFailingReadDeliversNothingWhileThePlantMovesOn) {
  FaultedVehicle sim(
      with_faults("faults.io_failures", {window(1.0, 0.5, {{"call", std::string("read")}})}));
  (void)sim.read(0.0);
  ASSERT_TRUE(sim.vehicle.write(testing::command(0.0, 0.0, 80.0)).usable());
  (void)sim.read(0.8);
  runtime::TruthSample before;
  ASSERT_TRUE(sim.vehicle.truth(before));
  (void)sim.read(1.2);
  EXPECT_FALSE(sim.last_read.usable());
  EXPECT_EQ(sim.last_read.message, "sim fault: injected read failure");
  EXPECT_EQ(sim.diagnostic("fault_read"), 1.0);
  runtime::TruthSample during;
  ASSERT_TRUE(sim.vehicle.truth(during));
  EXPECT_GT(during.state(model::state::xt), before.state(model::state::xt));
  (void)sim.read(1.6);
  EXPECT_TRUE(sim.last_read.usable());
  EXPECT_EQ(sim.diagnostic("fault_read"), 0.0);
}

TEST(SimFaultInjection, AFailingWriteAppliesNoCommandNotEvenASafeStop) {
  FaultedVehicle sim(
      with_faults("faults.io_failures", {window(1.0, 1.0, {{"call", std::string("write")}})}));
  (void)sim.read(0.0);
  ASSERT_TRUE(sim.vehicle.write(testing::command(0.0, 0.0, 80.0)).usable());
  const double hp_at_open = sim.read(1.0).values(out::hp);
  const runtime::TickStatus refused = sim.vehicle.write(testing::command(0.3, 0.0, 0.0));
  EXPECT_FALSE(refused.usable());
  EXPECT_EQ(refused.message, "sim fault: injected write failure");
  runtime::Command stop = testing::command(0.0, 0.0, 0.0);
  stop.mode = runtime::CommandMode::safe_stop;
  EXPECT_FALSE(sim.vehicle.write(stop).usable());
  EXPECT_EQ(sim.diagnostic("rx_mode"), 1.0);  // Received, though not applied.
  EXPECT_EQ(sim.diagnostic("fault_write"), 1.0);
  // The 80 % target still holds: the hydrostat keeps rising and the steering stays straight.
  const runtime::Measurement y = sim.read(1.8);
  EXPECT_GT(y.values(out::hp), hp_at_open + 10.0);
  EXPECT_EQ(y.values(out::delta_t), 0.0);
  (void)sim.read(2.0);  // The window has closed: the safe stop goes through.
  EXPECT_TRUE(sim.vehicle.write(stop).usable());
}

TEST(SimFaultInjection, ALatencySlowsTheCallByAtLeastItsWallClockTime) {
  FaultedVehicle sim(
      with_faults("faults.io_latency",
                  {window(1.0, 1.0, {{"call", std::string("read")}, {"latency_s", 0.05}})}));
  (void)sim.read(0.0);
  EXPECT_EQ(sim.diagnostic("fault_latency"), 0.0);
  const auto begin = std::chrono::steady_clock::now();
  (void)sim.read(1.0);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_GE(elapsed_s, 0.05);
  EXPECT_TRUE(sim.last_read.usable());
  EXPECT_EQ(sim.diagnostic("fault_latency"), 1.0);
}

TEST(SimFaultInjection, AStuckActuatorHoldsWhereItWasWhenItsWindowOpened) {
  FaultedVehicle sim(with_faults(
      "faults.actuators",
      {window(0.5, 1.5,
              {{"actuator", std::string("tractor_steering")}, {"mode", std::string("stuck")}})}));
  (void)sim.read(0.0);
  ASSERT_TRUE(sim.vehicle.write(testing::command(0.5, 0.0, 50.0)).usable());
  const double at_open = sim.read(0.5).values(out::delta_t);
  ASSERT_GT(at_open, 0.05);
  for (const double t : {1.0, 1.5, 1.9}) {
    EXPECT_EQ(sim.read(t).values(out::delta_t), at_open) << t;
    EXPECT_EQ(sim.diagnostic("fault_actuator"), 1.0);
  }
  EXPECT_GT(sim.read(2.5).values(out::delta_t), at_open + 0.05);
}

TEST(SimFaultInjection, ASaturatedActuatorRunsToTheEndOfItsRangeWhateverIsCommanded) {
  FaultedVehicle sim(with_faults(
      "faults.actuators",
      {window(
           0.0, 10.0,
           {{"actuator", std::string("tractor_steering")}, {"mode", std::string("saturated_max")}}),
       window(0.0, 10.0,
              {{"actuator", std::string("hydrostat")}, {"mode", std::string("saturated_min")}})}));
  (void)sim.read(0.0);
  ASSERT_TRUE(sim.vehicle.write(testing::command(-0.2, 0.0, 60.0)).usable());
  const runtime::Measurement y = sim.read(5.0);
  EXPECT_NEAR(y.values(out::delta_t), 35.0 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(y.values(out::hp), 0.0, 1e-9);
}

TEST(SimFaultInjection, ATractionLossCapsEachTrueCoefficient) {
  FaultedVehicle sim(with_faults("faults.traction_losses",
                                 {window(1.0, 1.0, {{"mu", 0.2}, {"kappa", 0.5}, {"eta", 1.0}})}));
  runtime::TruthSample truth;
  (void)sim.read(0.5);
  ASSERT_TRUE(sim.vehicle.truth(truth));
  EXPECT_EQ(truth.parameters(model::param::mu), 1.0);
  (void)sim.read(1.5);
  ASSERT_TRUE(sim.vehicle.truth(truth));
  EXPECT_EQ(truth.parameters(model::param::mu), 0.2);
  EXPECT_EQ(truth.parameters(model::param::kappa), 0.5);
  EXPECT_EQ(truth.parameters(model::param::eta), 1.0);
  EXPECT_EQ(sim.diagnostic("fault_traction"), 1.0);
  (void)sim.read(2.0);
  ASSERT_TRUE(sim.vehicle.truth(truth));
  EXPECT_EQ(truth.parameters(model::param::mu), 1.0);
}

TEST(SimFaultInjection, EveryCommandHandedOverIsRecordedAndBadOnesCounted) {
  FaultedVehicle sim(testing::noise_free_parameters());
  (void)sim.read(0.0);
  EXPECT_TRUE(std::isnan(sim.diagnostic("rx_delta_t")));  // Nothing received yet.
  ASSERT_TRUE(sim.vehicle.write(testing::command(0.6, -0.4, 100.0)).usable());
  EXPECT_EQ(sim.diagnostic("bad_commands"), 0.0);             // At the limits is within range.
  (void)sim.vehicle.write(testing::command(0.7, 0.0, 50.0));  // Saturated, but counted.
  (void)sim.vehicle.write(testing::command(0.0, 0.0, -1.0));
  (void)sim.vehicle.write(testing::command(0.0, std::nan(""), 50.0));
  EXPECT_EQ(sim.diagnostic("bad_commands"), 3.0);
  EXPECT_EQ(sim.diagnostic("rejected_commands"), 1.0);
  EXPECT_EQ(sim.diagnostic("rx_delta_t"), 0.0);
  EXPECT_TRUE(std::isnan(sim.diagnostic("rx_delta_i")));
  EXPECT_EQ(sim.diagnostic("rx_hp"), 50.0);
  EXPECT_EQ(sim.diagnostic("rx_mode"), 0.0);
}

TEST(SimFaultInjection, ActivateForgetsWhatAStuckActuatorCaptured) {
  FaultedVehicle sim(with_faults(
      "faults.actuators",
      {window(0.5, 1.0,
              {{"actuator", std::string("tractor_steering")}, {"mode", std::string("stuck")}})}));
  auto run = [&](double steering_rad) {
    EXPECT_TRUE(sim.vehicle.activate().is_ok());
    (void)sim.read(0.0);
    EXPECT_TRUE(sim.vehicle.write(testing::command(steering_rad, 0.0, 50.0)).usable());
    (void)sim.read(0.5);
    return sim.read(1.0).values(out::delta_t);
  };
  const double first = run(0.5);
  const double second = run(-0.5);
  EXPECT_GT(first, 0.05);
  EXPECT_NEAR(second, -first, 1e-12);
}

}  // namespace
}  // namespace furrow::sim
