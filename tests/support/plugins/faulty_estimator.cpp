// Test-only estimator plugin "faulty_estimator": the state read straight off the measurement
// (GNSS positions, the headings they imply, the wheel speed; full traction), misbehaving on
// the calls its fault plan names (injected_fault.hpp).
#include <cmath>
#include <utility>

#include "furrow/runtime/abi.hpp"
#include "injected_fault.hpp"

namespace furrow::testing {
namespace {

using runtime::Command;
using runtime::Estimate;
using runtime::Measurement;
using runtime::TickStatus;

// As for the controller: the interface's exception specification decides where a throw ends.
constexpr bool kFeedbackNoexcept = noexcept(std::declval<runtime::Estimator&>().feedback(
    std::declval<const Measurement&>(), std::declval<const Command&>(), std::declval<Estimate&>()));
constexpr bool kPrepareNoexcept = noexcept(std::declval<runtime::Estimator&>().prepare());

class FaultyEstimator final : public runtime::Estimator {
 public:
  static runtime::ParameterSchema schema() {
    runtime::ParameterSchema schema;
    add_fault_plan_specs(schema, false);
    return schema;
  }

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override {
    (void)context;
    FaultPlan plan;
    if (runtime::Status status = read_fault_plan(parameters, plan); !status) return status;
    trigger_.arm(plan);
    return trigger_.on_setup(FaultHook::configure);
  }
  runtime::Status activate() override { return trigger_.on_setup(FaultHook::activate); }

  TickStatus feedback(const Measurement& measurement, const Command& previous_command,
                      Estimate& estimate) noexcept(kFeedbackNoexcept) override {
    (void)previous_command;
    const bool hit = trigger_.on_call(FaultHook::feedback);
    if (hit && trigger_.fails()) return TickStatus::failed("injected failure in feedback");
    namespace out = model::output;
    namespace st = model::state;
    const auto& y = measurement.values;
    // The trailer points from its wheel to the tractor's; the tractor is turned by beta.
    const double trailer_yaw_rad = std::atan2(y(out::yt) - y(out::yi), y(out::xt) - y(out::xi));
    estimate.time_s = measurement.time_s;
    estimate.state << y(out::xt), y(out::yt), trailer_yaw_rad + y(out::beta), y(out::xi),
        y(out::yi), trailer_yaw_rad, y(out::v);
    estimate.parameters << 1.0, 1.0, 1.0, y(out::beta);
    estimate.traction_estimated = false;
    if (hit) trigger_.corrupt(estimate.state);
    if (hit && trigger_.degrades()) return TickStatus::degraded("injected degraded feedback");
    return TickStatus::ok();
  }
  TickStatus prepare() noexcept(kPrepareNoexcept) override {
    const bool hit = trigger_.on_call(FaultHook::prepare);
    if (hit && trigger_.fails()) return TickStatus::failed("injected failure in prepare");
    return TickStatus::ok();
  }

 private:
  FaultTrigger trigger_;
};

}  // namespace
}  // namespace furrow::testing

FURROW_PLUGIN(furrow::testing::FaultyEstimator, furrow::runtime::PluginKind::estimator,
              "faulty_estimator", "1.0.0",
              "Test only: the measurement as the estimate; throws, fails, returns NaN/Inf or "
              "sleeps on chosen ticks")
