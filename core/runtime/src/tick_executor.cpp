#include "tick_executor.hpp"

namespace furrow::runtime {

namespace {

double microseconds_between(LoopClock::time_point begin, LoopClock::time_point end) noexcept {
  return std::chrono::duration<double, std::micro>(end - begin).count();
}

bool all_finite(const Estimate& estimate) noexcept {
  return estimate.state.allFinite() && estimate.parameters.allFinite();
}

/// Overrun and deadline flags of a tick whose compute time is known.
void judge_compute(TickRecord& tick, double period_us, double deadline_us) noexcept {
  tick.overran = tick.compute_us > period_us;
  tick.deadline_missed = tick.compute_us > deadline_us;
}

}  // namespace

Command fallback_command(const Command& previous) noexcept {
  Command command = previous;
  command.input(model::input::hp) = 0.0;
  if (!command.input.allFinite()) command.input.setZero();
  return command;
}

Command safe_stop_command(const Command& previous) noexcept {
  Command command = fallback_command(previous);
  command.mode = CommandMode::safe_stop;
  return command;
}

TickExecutor::TickExecutor(const RunSettings& settings, TickPlugins plugins,
                           PreparationWorker* worker) noexcept
    : realtime_(settings.mode == ClockMode::realtime),
      period_s_(settings.period_s),
      deadline_us_(settings.deadline_fraction * settings.period_s * 1e6),
      deadline_action_(settings.phase_deadline_action),
      plugins_(plugins),
      worker_(worker),
      read_guard_(plugins.hardware_label, "read"),
      write_guard_(plugins.hardware_label, "write"),
      est_feedback_guard_(plugins.estimator_label, "feedback"),
      est_prepare_guard_(plugins.estimator_label, "prepare"),
      ctl_feedback_guard_(plugins.controller_label, "feedback"),
      ctl_prepare_guard_(plugins.controller_label, "prepare") {
  controller_preparation_.controller = plugins.controller;
  controller_preparation_.guard = &ctl_prepare_guard_;
}

TickStatus TickExecutor::write(const Command& command) noexcept {
  return write_guard_.call([&] { return plugins_.hardware->write(command); });
}

void TickExecutor::read(TickRecord& tick) noexcept {
  read_begin_ = LoopClock::now();
  tick.read_status =
      read_guard_.call([&] { return plugins_.hardware->read(tick.time_s, measurement_); });
  feedback_begin_ = LoopClock::now();
  tick.read_us = microseconds_between(read_begin_, feedback_begin_);
  tick.read_clock_s =
      realtime_ ? std::chrono::duration<double>(read_begin_ - start_).count() : tick.time_s;
}

void TickExecutor::estimate_phase(TickRecord& tick) noexcept {
  tick.est_status = TickStatus::failed("not run: no measurement");
  if (!tick.read_status.usable()) return;
  tick.est_status = est_feedback_guard_.call(
      [&] { return plugins_.estimator->feedback(measurement_, command_, estimate_); });
  if (tick.est_status.usable() && !all_finite(estimate_)) {
    tick.est_status = TickStatus::failed("non-finite estimate");
  }
}

void TickExecutor::control_phase(TickRecord& tick, const Command& previous) noexcept {
  tick.ctl_status = TickStatus::failed("not run: no estimate");
  if (!tick.est_status.usable()) return;
  const ControlRequest request{tick.time_s, &estimate_, plugins_.reference, &previous,
                               &measurement_};
  tick.ctl_status =
      ctl_feedback_guard_.call([&] { return plugins_.controller->feedback(request, command_); });
  if (tick.ctl_status.usable() && !command_.input.allFinite()) {
    tick.ctl_status = TickStatus::failed("non-finite command");
  }
}

void TickExecutor::feedback_half(TickRecord& tick) noexcept {
  tick.control_ran = true;
  estimate_phase(tick);
  const LoopClock::time_point control_begin = LoopClock::now();
  const Command previous = command_;
  control_phase(tick, previous);
  const LoopClock::time_point control_end = LoopClock::now();
  tick.est_feedback_us = microseconds_between(feedback_begin_, control_begin);
  tick.ctl_feedback_us = microseconds_between(control_begin, control_end);
  // A late command is one the vehicle has already driven past: in realtime it is replaced.
  tick.phase_deadline_missed =
      realtime_ && microseconds_between(feedback_begin_, control_end) > deadline_us_;
  tick.fell_back = !tick.ctl_status.usable() || (tick.phase_deadline_missed &&
                                                 deadline_action_ == PhaseDeadlineAction::fallback);
  if (tick.fell_back) command_ = fallback_command(previous);

  const LoopClock::time_point write_begin = LoopClock::now();
  tick.write_status = write(command_);
  write_end_ = LoopClock::now();
  tick.write_us = microseconds_between(write_begin, write_end_);
  tick.latency_us = microseconds_between(read_begin_, write_end_);
}

void TickExecutor::ControllerPreparation::run(void* self) noexcept {
  auto& job = *static_cast<ControllerPreparation*>(self);
  job.begin = LoopClock::now();
  job.status = job.guard->call([&] { return job.controller->prepare(job.next_time_s); });
  job.end = LoopClock::now();
}

LoopClock::time_point TickExecutor::prepare_serial(TickRecord& tick) noexcept {
  tick.est_prepare_status = est_prepare_guard_.call([&] { return plugins_.estimator->prepare(); });
  const LoopClock::time_point estimator_done = LoopClock::now();
  tick.ctl_prepare_status = ctl_prepare_guard_.call(
      [&] { return plugins_.controller->prepare(tick.time_s + period_s_); });
  tick.ctl_prepare_us = microseconds_between(estimator_done, LoopClock::now());
  return estimator_done;
}

LoopClock::time_point TickExecutor::prepare_parallel(TickRecord& tick) noexcept {
  controller_preparation_.next_time_s = tick.time_s + period_s_;
  worker_->start({&ControllerPreparation::run, &controller_preparation_});
  tick.est_prepare_status = est_prepare_guard_.call([&] { return plugins_.estimator->prepare(); });
  const LoopClock::time_point estimator_done = LoopClock::now();
  worker_->wait();
  tick.ctl_prepare_status = controller_preparation_.status;
  tick.ctl_prepare_us =
      microseconds_between(controller_preparation_.begin, controller_preparation_.end);
  return estimator_done;
}

void TickExecutor::preparation_half(TickRecord& tick) noexcept {
  // Everything for t_{k+1} that does not need y_{k+1}. The two touch disjoint state (each
  // plugin's own; the controller's inputs were copied in its feedback), and nothing else runs
  // meanwhile, so running them at once changes nothing.
  const LoopClock::time_point estimator_done =
      worker_ != nullptr ? prepare_parallel(tick) : prepare_serial(tick);
  const LoopClock::time_point done = LoopClock::now();
  tick.est_prepare_us = microseconds_between(write_end_, estimator_done);
  tick.prepare_us = microseconds_between(write_end_, done);
  tick.compute_us = microseconds_between(read_begin_, done);
  judge_compute(tick, period_s_ * 1e6, deadline_us_);
}

void TickExecutor::safe_stop_tick(TickRecord& tick) noexcept {
  command_ = safe_stop_command(command_);
  const LoopClock::time_point write_begin = LoopClock::now();
  tick.write_status = write(command_);
  const LoopClock::time_point done = LoopClock::now();
  tick.write_us = microseconds_between(write_begin, done);
  tick.latency_us = microseconds_between(read_begin_, done);
  tick.compute_us = tick.latency_us;
  judge_compute(tick, period_s_ * 1e6, deadline_us_);
}

TickStatus TickExecutor::send_safe_stop() noexcept {
  return write(safe_stop_command(command_));
}

}  // namespace furrow::runtime
