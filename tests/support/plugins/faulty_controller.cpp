// Test-only controller plugin "faulty_controller": a constant command (steering_rad,
// hydrostat_pct) that misbehaves on the calls its fault plan names (injected_fault.hpp).
#include <utility>

#include "furrow/runtime/abi.hpp"
#include "injected_fault.hpp"

namespace furrow::testing {
namespace {

using runtime::Command;
using runtime::ControlRequest;
using runtime::TickStatus;

// The hooks take the interface's exception specification, so an injected exception escapes
// to the core where the interface lets it, and reaches std::terminate where it does not.
constexpr bool kFeedbackNoexcept = noexcept(std::declval<runtime::Controller&>().feedback(
    std::declval<const ControlRequest&>(), std::declval<Command&>()));
constexpr bool kPrepareNoexcept =
    noexcept(std::declval<runtime::Controller&>().prepare(std::declval<double>()));

class FaultyController final : public runtime::Controller {
 public:
  static runtime::ParameterSchema schema() {
    runtime::ParameterSchema schema;
    add_fault_plan_specs(schema, true);
    schema.add({.key = "steering_rad",
                .type = runtime::ParameterType::real,
                .default_value = runtime::ParameterValue{0.0},
                .minimum = -0.6,
                .maximum = 0.6,
                .unit = "rad",
                .doc = "The tractor steering it commands."});
    schema.add({.key = "hydrostat_pct",
                .type = runtime::ParameterType::real,
                .default_value = runtime::ParameterValue{20.0},
                .minimum = 0.0,
                .maximum = 100.0,
                .unit = "%",
                .doc = "The hydrostat position it commands."});
    return schema;
  }

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override {
    (void)context;
    FaultPlan plan;
    if (runtime::Status status = read_fault_plan(parameters, plan); !status) return status;
    trigger_.arm(plan);
    input_ << parameters.real("steering_rad"), 0.0, parameters.real("hydrostat_pct");
    return trigger_.on_setup(FaultHook::configure);
  }
  runtime::Status activate() override { return trigger_.on_setup(FaultHook::activate); }

  TickStatus feedback(const ControlRequest& request,
                      Command& command) noexcept(kFeedbackNoexcept) override {
    (void)request;
    const bool hit = trigger_.on_call(FaultHook::feedback);
    if (hit && trigger_.fails()) return TickStatus::failed("injected failure in feedback");
    command.input = input_;
    command.mode = runtime::CommandMode::run;
    if (hit) trigger_.corrupt(command.input);
    if (hit && trigger_.degrades()) return TickStatus::degraded("injected degraded feedback");
    return TickStatus::ok();
  }
  TickStatus prepare(double next_time_s) noexcept(kPrepareNoexcept) override {
    (void)next_time_s;
    const bool hit = trigger_.on_call(FaultHook::prepare);
    if (hit && trigger_.fails()) return TickStatus::failed("injected failure in prepare");
    return TickStatus::ok();
  }

 private:
  FaultTrigger trigger_;
  model::InputVector input_ = model::InputVector::Zero();
};

}  // namespace
}  // namespace furrow::testing

FURROW_PLUGIN(furrow::testing::FaultyController, furrow::runtime::PluginKind::controller,
              "faulty_controller", "1.0.0",
              "Test only: a constant command that throws, fails, returns NaN/Inf or sleeps on "
              "chosen ticks")
