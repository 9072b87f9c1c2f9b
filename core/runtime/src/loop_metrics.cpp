#include "loop_metrics.hpp"

#include <cmath>

namespace furrow::runtime {

namespace {

void add_finite(TimeDistribution& accumulator, double value) noexcept {
  if (std::isfinite(value)) accumulator.add(value);
}

}  // namespace

void LoopMetrics::add(const TickSample& sample) noexcept {
  count_statuses(sample.tick);
  add_timing(sample.tick);
  add_tracking(sample);
  add_envelope(sample);
}

void LoopMetrics::count_statuses(const TickRecord& tick) noexcept {
  RunReport& r = report_;
  if (tick.control_ran) {
    if (!tick.est_status.usable()) ++r.estimator_failures;
    if (!tick.ctl_status.usable() && tick.est_status.usable()) ++r.controller_failures;
    if (!tick.est_prepare_status.usable()) ++r.estimator_prepare_failures;
    if (!tick.ctl_prepare_status.usable()) ++r.controller_prepare_failures;
    if (tick.fell_back) ++r.fallbacks;
    if (tick.command_source == 0) ++r.primary_ticks;
    if (tick.held) ++r.hold_ticks;
    if (tick.controller_switch.code != TickCode::ok) ++r.controller_switches;
    const auto fallback = static_cast<std::size_t>(tick.command_source - 1);
    if (tick.command_source > 0 && fallback < r.fallback_controllers.size()) {
      ++r.fallback_controllers[fallback].ticks;
    }
    if (tick.phase_deadline_missed) ++r.phase_deadline_misses;
  }
  if (!tick.read_status.usable()) ++r.faults;
  if (!tick.write_status.usable()) ++r.faults;
  if (tick.overran) ++r.overruns;
  if (tick.deadline_missed) ++r.deadline_misses;
}

void LoopMetrics::add_timing(const TickRecord& tick) noexcept {
  PhaseTimes& timing = report_.timing;
  add_finite(timing.hw_read_us, tick.read_us);
  add_finite(timing.est_feedback_us, tick.est_feedback_us);
  add_finite(timing.ctl_feedback_us, tick.ctl_feedback_us);
  add_finite(timing.hw_write_us, tick.write_us);
  add_finite(timing.est_prepare_us, tick.est_prepare_us);
  add_finite(timing.ctl_prepare_us, tick.ctl_prepare_us);
  add_finite(timing.prepare_us, tick.prepare_us);
  add_finite(timing.feedback_latency_us, tick.latency_us);
  add_finite(timing.tick_compute_us, tick.compute_us);
  add_finite(timing.jitter_us, tick.jitter_us);
}

void LoopMetrics::add_tracking(const TickSample& sample) noexcept {
  if (std::isfinite(sample.error.tractor_m)) {
    report_.tractor.add(sample.ref.segment, sample.error.tractor_m);
  }
  if (std::isfinite(sample.error.trailer_m)) {
    report_.trailer.add(sample.ref.segment, sample.error.trailer_m);
  }
}

void LoopMetrics::add_envelope(const TickSample& sample) noexcept {
  const TickRecord& tick = sample.tick;
  const bool estimated = tick.control_ran && tick.est_status.usable();
  report_.envelope.observe({tick.time_s, sample.ref.segment, sample.error.tractor_m,
                            sample.error.trailer_m, sample.measurement.gnss_valid(),
                            tick.control_ran ? &sample.command.input : nullptr,
                            estimated ? &sample.estimate.parameters : nullptr,
                            sample.truth != nullptr ? &sample.truth->parameters : nullptr});
}

}  // namespace furrow::runtime
