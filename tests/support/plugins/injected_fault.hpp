#pragma once
// Test-only: the misbehaviour a faulty test plugin shows on chosen calls, read from its TOML
// table (`fault`, `hook`, `start_tick`, `tick_count`, `sleep_s`), so end-to-end tests can make
// a plugin throw, fail, report itself degraded, return NaN or Inf with an ok status, or overrun
// its deadline.

#include <array>
#include <cstdint>
#include <string>

#include "furrow/model/vehicle_layout.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::testing {

enum class InjectedFault { none, throw_exception, fail, degrade, nan, inf, out_of_range, sleep };
enum class FaultHook { feedback = 0, prepare, configure, activate };

struct FaultPlan {
  InjectedFault fault = InjectedFault::none;
  FaultHook hook = FaultHook::feedback;
  std::int64_t start_tick = 0;  ///< 0-based count of the hook's calls.
  std::int64_t tick_count = 1;
  double sleep_s = 0.5;
};

/// `fault`, `hook`, `start_tick`, `tick_count`, `sleep_s`; `out_of_range` only for controllers.
void add_fault_plan_specs(runtime::ParameterSchema& schema, bool controller);

/// The plan in `parameters`; an error when a value fault (nan, inf, out_of_range) is put on
/// a hook other than feedback, which has no output to corrupt.
runtime::Status read_fault_plan(const runtime::ParameterSet& parameters, FaultPlan& plan);

class FaultTrigger {
 public:
  void arm(const FaultPlan& plan) noexcept;

  /// Counts one call of `hook` and acts on it when the plan hits it: throws for
  /// throw_exception, sleeps for sleep. Returns true when this call is hit.
  bool on_call(FaultHook hook);
  /// True when the hit is a failed status the hook must return.
  bool fails() const noexcept { return plan_.fault == InjectedFault::fail; }
  /// True when the hit is a degraded status the hook returns with its (good) result.
  bool degrades() const noexcept { return plan_.fault == InjectedFault::degrade; }
  /// Overwrites `values` with NaN / Inf / an out-of-range number for value faults.
  template <class Vector>
  void corrupt(Vector& values) const noexcept {
    if (plan_.fault == InjectedFault::nan) values.setConstant(quiet_nan());
    if (plan_.fault == InjectedFault::inf) values.setConstant(infinity());
    if (plan_.fault == InjectedFault::out_of_range) values.setConstant(1e3);
  }
  /// For setup hooks: throws or fails as the plan says when it names `hook`.
  runtime::Status on_setup(FaultHook hook);

 private:
  static double quiet_nan() noexcept;
  static double infinity() noexcept;

  FaultPlan plan_{};
  std::array<std::int64_t, 4> calls_{};
};

}  // namespace furrow::testing
