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

namespace {

/// The primary first, then its fallbacks.
std::vector<ChainMember> chain_members(const TickPlugins& plugins) {
  std::vector<ChainMember> members;
  members.reserve(plugins.controller_fallbacks.size() + 1);
  members.push_back({plugins.controller, "controller", std::string(plugins.controller_label)});
  for (const ChainMember& fallback : plugins.controller_fallbacks) members.push_back(fallback);
  return members;
}

}  // namespace

TickExecutor::TickExecutor(const RunSettings& settings, TickPlugins plugins,
                           PreparationWorker* worker)
    : realtime_(settings.mode == ClockMode::realtime),
      period_s_(settings.period_s),
      deadline_us_(settings.deadline_fraction * settings.period_s * 1e6),
      deadline_action_(settings.phase_deadline_action),
      plugins_(plugins),
      worker_(worker),
      chain_(chain_members(plugins), settings.command_bounds),
      transfer_(settings.command_bounds, settings.period_s),
      read_guard_(plugins.hardware_label, "read"),
      write_guard_(plugins.hardware_label, "write"),
      est_feedback_guard_(plugins.estimator_label, "feedback"),
      est_prepare_guard_(plugins.estimator_label, "prepare") {
  chain_preparation_.chain = &chain_;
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
  // A degraded estimate without a fix is dead reckoning (a dropout), not ill health; with a
  // fix it means the estimator's own test refused the measurement.
  tick.estimator_unhealthy =
      !tick.est_status.usable() ||
      (tick.est_status.code == TickCode::degraded && measurement_.gnss_valid());
}

bool TickExecutor::accept(TickRecord& tick, std::size_t link, LoopClock::time_point begin,
                          LoopClock::time_point end) noexcept {
  const TickStatus& status =
      link == 0 ? tick.ctl_status : chain_.fallback_statuses()[link - 1].feedback;
  // A late command is one the vehicle has already driven past: in realtime it is replaced.
  // The primary's time counts from the estimator's start (the feedback phase); a fallback,
  // which starts only once the links before it were refused, is judged on its own time.
  const double elapsed_us = microseconds_between(link == 0 ? feedback_begin_ : begin, end);
  const bool late = realtime_ && elapsed_us > deadline_us_;
  if (link == 0) tick.phase_deadline_missed = late;
  const bool refused_late = late && deadline_action_ == PhaseDeadlineAction::fallback;
  if (status.usable() && !refused_late) return true;
  chain_.refuse(link, status.usable() ? std::string_view("feedback phase past its deadline")
                                      : status.message);
  return false;
}

void TickExecutor::control_phase(TickRecord& tick) noexcept {
  chain_.begin_tick();
  tick.ctl_status = TickStatus::failed("not run: no estimate");
  request_ = {tick.time_s, &estimate_, plugins_.reference, &previous_command_, &measurement_};
  chain_preparation_.request = tick.est_status.usable() ? &request_ : nullptr;
  if (!tick.est_status.usable()) return use_source(tick, ControllerChain::kHold);
  for (std::size_t link = 0; link < chain_.size(); ++link) {
    const LoopClock::time_point begin = LoopClock::now();
    const TickStatus status = chain_.feed(link, request_);
    if (link == 0) tick.ctl_status = status;
    if (accept(tick, link, begin, LoopClock::now())) {
      return use_source(tick, static_cast<int>(link));
    }
  }
  use_source(tick, ControllerChain::kHold);
}

void TickExecutor::use_source(TickRecord& tick, int source) noexcept {
  command_ = source == ControllerChain::kHold ? fallback_command(previous_command_)
                                              : chain_.command(static_cast<std::size_t>(source));
  tick.command_source = source;
  tick.fell_back = source != 0;
  tick.held = source == ControllerChain::kHold;
  tick.command_ramped = transfer_.apply(source, previous_command_, command_);
  // Without fallbacks the failed tick's own event already says why the hold was written.
  const bool switched = source != source_ && chain_.size() > 1;
  tick.controller_switch =
      switched ? chain_.describe_switch(source, tick.est_status.message) : TickStatus::ok();
  source_ = source;
}

void TickExecutor::feedback_half(TickRecord& tick) noexcept {
  tick.control_ran = true;
  estimate_phase(tick);
  const LoopClock::time_point control_begin = LoopClock::now();
  previous_command_ = command_;
  control_phase(tick);
  const LoopClock::time_point control_end = LoopClock::now();
  tick.est_feedback_us = microseconds_between(feedback_begin_, control_begin);
  tick.ctl_feedback_us = microseconds_between(control_begin, control_end);

  const LoopClock::time_point write_begin = LoopClock::now();
  tick.write_status = write(command_);
  write_end_ = LoopClock::now();
  tick.write_us = microseconds_between(write_begin, write_end_);
  tick.latency_us = microseconds_between(read_begin_, write_end_);
}

void TickExecutor::ChainPreparation::run(void* self) noexcept {
  auto& job = *static_cast<ChainPreparation*>(self);
  job.begin = LoopClock::now();
  job.status = job.chain->prepare(0, job.next_time_s);
  job.chain->keep_fallbacks_warm(job.request, job.next_time_s);
  job.end = LoopClock::now();
}

LoopClock::time_point TickExecutor::prepare_serial(TickRecord& tick) noexcept {
  tick.est_prepare_status = est_prepare_guard_.call([&] { return plugins_.estimator->prepare(); });
  const LoopClock::time_point estimator_done = LoopClock::now();
  chain_preparation_.next_time_s = tick.time_s + period_s_;
  ChainPreparation::run(&chain_preparation_);
  tick.ctl_prepare_status = chain_preparation_.status;
  tick.ctl_prepare_us = microseconds_between(estimator_done, LoopClock::now());
  return estimator_done;
}

LoopClock::time_point TickExecutor::prepare_parallel(TickRecord& tick) noexcept {
  chain_preparation_.next_time_s = tick.time_s + period_s_;
  worker_->start({&ChainPreparation::run, &chain_preparation_});
  tick.est_prepare_status = est_prepare_guard_.call([&] { return plugins_.estimator->prepare(); });
  const LoopClock::time_point estimator_done = LoopClock::now();
  worker_->wait();
  tick.ctl_prepare_status = chain_preparation_.status;
  tick.ctl_prepare_us = microseconds_between(chain_preparation_.begin, chain_preparation_.end);
  return estimator_done;
}

void TickExecutor::preparation_half(TickRecord& tick) noexcept {
  // Everything for t_{k+1} that does not need y_{k+1}. The estimator and the chain touch
  // disjoint state (each plugin's own; the fallbacks' warm feedback only reads this tick's
  // estimate, measurement and previous command, which nothing writes meanwhile), so running
  // them at once changes nothing.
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
