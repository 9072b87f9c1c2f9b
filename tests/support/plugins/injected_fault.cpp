#include "injected_fault.hpp"

#include <time.h>

#include <cerrno>
#include <limits>
#include <stdexcept>

namespace furrow::testing {

using runtime::ParameterSchema;
using runtime::ParameterSet;
using runtime::ParameterType;
using runtime::ParameterValue;
using runtime::Status;

namespace {

constexpr const char* kHookNames[] = {"feedback", "prepare", "configure", "activate"};

InjectedFault fault_named(const std::string& name) {
  if (name == "throw") return InjectedFault::throw_exception;
  if (name == "fail") return InjectedFault::fail;
  if (name == "degrade") return InjectedFault::degrade;
  if (name == "nan") return InjectedFault::nan;
  if (name == "inf") return InjectedFault::inf;
  if (name == "out_of_range") return InjectedFault::out_of_range;
  if (name == "sleep") return InjectedFault::sleep;
  return InjectedFault::none;
}

FaultHook hook_named(const std::string& name) {
  for (int h = 0; h < 4; ++h) {
    if (name == kHookNames[h]) return static_cast<FaultHook>(h);
  }
  return FaultHook::feedback;
}

void sleep_for_s(double seconds) noexcept {
  timespec remaining{};
  remaining.tv_sec = static_cast<time_t>(seconds);
  remaining.tv_nsec = static_cast<long>((seconds - static_cast<double>(remaining.tv_sec)) * 1e9);
  while (nanosleep(&remaining, &remaining) != 0 && errno == EINTR) {
  }
}

// Kept out of line so that a call from a noexcept hook is a plain call (std::terminate when
// the hook is noexcept), not a throw expression the compiler warns about.
[[noreturn]] void throw_injected(FaultHook hook, std::int64_t call) {
  throw std::runtime_error(std::string("injected exception in ") +
                           kHookNames[static_cast<int>(hook)] + " call " + std::to_string(call));
}

}  // namespace

void add_fault_plan_specs(ParameterSchema& schema, bool controller) {
  std::vector<std::string> faults = {"none", "throw", "fail", "degrade", "nan", "inf", "sleep"};
  if (controller) faults.emplace_back("out_of_range");
  schema.add({.key = "fault",
              .type = ParameterType::string,
              .default_value = ParameterValue{std::string("none")},
              .choices = faults,
              .unit = "",
              .doc = "What the plugin does on the chosen calls."});
  schema.add({.key = "hook",
              .type = ParameterType::string,
              .default_value = ParameterValue{std::string("feedback")},
              .choices = {"feedback", "prepare", "configure", "activate"},
              .unit = "",
              .doc = "The hook that misbehaves (value faults: feedback only)."});
  schema.add({.key = "start_tick",
              .type = ParameterType::integer,
              .default_value = ParameterValue{std::int64_t{0}},
              .minimum = 0.0,
              .maximum = 1e9,
              .unit = "",
              .doc = "0-based count of the hook's calls at which the fault starts."});
  schema.add({.key = "tick_count",
              .type = ParameterType::integer,
              .default_value = ParameterValue{std::int64_t{1}},
              .minimum = 1.0,
              .maximum = 1e9,
              .unit = "",
              .doc = "How many consecutive calls misbehave."});
  schema.add({.key = "sleep_s",
              .type = ParameterType::real,
              .default_value = ParameterValue{0.5},
              .minimum = 0.0,
              .maximum = 10.0,
              .unit = "s",
              .doc = "How long a sleep fault blocks the call."});
}

Status read_fault_plan(const ParameterSet& parameters, FaultPlan& plan) {
  plan.fault = fault_named(parameters.string("fault"));
  plan.hook = hook_named(parameters.string("hook"));
  plan.start_tick = parameters.integer("start_tick");
  plan.tick_count = parameters.integer("tick_count");
  plan.sleep_s = parameters.real("sleep_s");
  const bool value_fault = plan.fault == InjectedFault::nan || plan.fault == InjectedFault::inf ||
                           plan.fault == InjectedFault::out_of_range;
  if (value_fault && plan.hook != FaultHook::feedback) {
    return Status::error("fault = \"" + parameters.string("fault") +
                         "\" corrupts an output, so it needs hook = \"feedback\"");
  }
  return Status::ok();
}

void FaultTrigger::arm(const FaultPlan& plan) noexcept {
  plan_ = plan;
  calls_.fill(0);
}

bool FaultTrigger::on_call(FaultHook hook) {
  const std::int64_t call = calls_[static_cast<int>(hook)]++;
  const bool hit = plan_.fault != InjectedFault::none && plan_.hook == hook &&
                   call >= plan_.start_tick && call - plan_.start_tick < plan_.tick_count;
  if (!hit) return false;
  if (plan_.fault == InjectedFault::throw_exception) throw_injected(hook, call);
  if (plan_.fault == InjectedFault::sleep) sleep_for_s(plan_.sleep_s);
  return true;
}

Status FaultTrigger::on_setup(FaultHook hook) {
  if (!on_call(hook) || !fails()) return Status::ok();
  return Status::error(std::string("injected failure in ") + kHookNames[static_cast<int>(hook)]);
}

double FaultTrigger::quiet_nan() noexcept {
  return std::numeric_limits<double>::quiet_NaN();
}
double FaultTrigger::infinity() noexcept {
  return std::numeric_limits<double>::infinity();
}

}  // namespace furrow::testing
