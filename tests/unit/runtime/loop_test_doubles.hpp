#pragma once
// Hardware, estimator, controller and reference doubles for driving the ControlLoop directly:
// deterministic, scriptable (stale reads, slow phases, stop requests, failures, NaN and thrown
// exceptions in chosen hooks) and recording what reached the hardware. Their tick hooks
// allocate nothing once constructed (unless told to throw).

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "furrow/runtime/control_loop.hpp"

namespace furrow::testing {

namespace rt = furrow::runtime;

/// Straight line along x at 1 m/s.
class StraightReference final : public reference::Reference {
 public:
  explicit StraightReference(double duration_s) : duration_s_(duration_s) {}
  reference::ReferencePoint at(double time_s) const noexcept override {
    reference::ReferencePoint point;
    point.time_s = time_s;
    point.state(model::state::xt) = time_s;
    point.state(model::state::xi) = time_s - 3.0;
    point.state(model::state::v) = 1.0;
    return point;
  }
  double duration_s() const noexcept override { return duration_s_; }

 private:
  double duration_s_;
};

/// Measures y = (t, 0, t - 3, 0, 1, ...) while fresh; afterwards returns `stale_status`.
/// Records every command written. Can request a stop on a given read.
class ScriptedHardware final : public rt::Hardware {
 public:
  ScriptedHardware() { written.reserve(4096); }

  rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
    return rt::Status::ok();
  }
  rt::TickStatus read(double time_s, rt::Measurement& measurement) override {
    ++reads;
    if (reads == throw_on_read) throw std::runtime_error("injected throw in read");
    if (stop_flag != nullptr && reads == stop_on_read) stop_flag->store(true);
    if (on_read != nullptr) on_read(reads);
    const bool fresh = time_s < fresh_until_s || time_s >= fresh_again_from_s;
    if (!fresh && stale_status.code == rt::TickCode::failed) return stale_status;
    measurement.time_s = time_s;
    measurement.values.setZero();
    measurement.values(model::output::xt) = time_s;
    measurement.values(model::output::xi) = time_s - 3.0;
    measurement.values(model::output::v) = 1.0;
    measurement.valid.fill(true);
    return fresh ? rt::TickStatus::ok() : stale_status;
  }
  rt::TickStatus write(const rt::Command& command) override {
    if (on_write != nullptr) on_write(command);
    if (static_cast<int>(written.size()) + 1 == throw_on_write) {
      written.push_back(command);
      throw std::runtime_error("injected throw in write");
    }
    if (written.size() < written.capacity()) written.push_back(command);
    if (command.mode == rt::CommandMode::safe_stop) ++safe_stops;
    return writes_fail_from < 0 || static_cast<int>(written.size()) <= writes_fail_from
               ? rt::TickStatus::ok()
               : rt::TickStatus::failed("actuator bus down");
  }

  // Script.
  double fresh_until_s = std::numeric_limits<double>::infinity();
  double fresh_again_from_s = std::numeric_limits<double>::infinity();
  rt::TickStatus stale_status = rt::TickStatus::degraded("no fresh packet");
  int writes_fail_from = -1;  ///< Writes after this many succeed fail; -1 never.
  std::atomic<bool>* stop_flag = nullptr;
  int stop_on_read = -1;
  void (*on_read)(int read_number) noexcept = nullptr;  ///< Called first in every read().
  void (*on_write)(const rt::Command& command) noexcept = nullptr;  ///< First in write().
  int throw_on_read = -1;   ///< This read (1 = the first) throws; -1 never.
  int throw_on_write = -1;  ///< This write (1 = the first) throws; -1 never.

  // Record.
  int reads = 0;
  int safe_stops = 0;
  std::vector<rt::Command> written;
};

/// Lets a test see whether the two preparations ran at the same time. Arrival counters only
/// grow, so a waiting side cannot miss its partner however the threads are scheduled.
struct PreparationProbe {
  std::atomic<int> estimator_arrivals{0};
  std::atomic<int> controller_arrivals{0};
  std::atomic<bool> estimator_inside{false};
  /// Each prepare() waits (at most 1 s) until the other has arrived for the same tick.
  bool meet = false;
  std::atomic<int> estimator_met{0};
  std::atomic<int> controller_met{0};
  /// Controller prepares that began while the estimator's was running.
  std::atomic<int> overlaps{0};

  static bool wait_for(const std::atomic<int>& partner_arrivals, int arrival) noexcept {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (partner_arrivals.load() < arrival) {
      if (std::chrono::steady_clock::now() > give_up) return false;
      std::this_thread::yield();
    }
    return true;
  }
};

/// Some microseconds of arithmetic whose result depends on every step.
inline double slow_recurrence(double value) noexcept {
  for (int i = 0; i < 20000; ++i) value = std::fmod(value * 1.000001 + 0.001, 0.3);
  return value;
}

/// Estimate = measured pose plus a correction computed in prepare() from the previous
/// correction, so a prepare that ran late or not at all shows in every later estimate.
class PreparingEstimator final : public rt::Estimator {
 public:
  rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
    return rt::Status::ok();
  }
  rt::TickStatus feedback(const rt::Measurement& measurement, const rt::Command& previous,
                          rt::Estimate& estimate) override {
    if (feedbacks++ == throw_in_feedback) throw std::runtime_error("injected throw in feedback");
    estimate.time_s = measurement.time_s;
    estimate.state.setZero();
    estimate.state(model::state::xt) = measurement.values(model::output::xt);
    estimate.state(model::state::yt) = correction_ + 0.01 * previous.input(0);
    estimate.state(model::state::v) = measurement.values(model::output::v);
    estimate.parameters.setOnes();
    return rt::TickStatus::ok();
  }
  rt::TickStatus prepare() override {
    if (prepares++ == throw_in_prepare) throw std::runtime_error("injected throw in prepare");
    if (probe != nullptr) {
      probe->estimator_inside.store(true);
      const int arrival = ++probe->estimator_arrivals;
      if (probe->meet && PreparationProbe::wait_for(probe->controller_arrivals, arrival)) {
        ++probe->estimator_met;
      }
    }
    correction_ = slow_recurrence(correction_);
    if (probe != nullptr) probe->estimator_inside.store(false);
    return rt::TickStatus::ok();
  }

  int feedbacks = 0;
  int prepares = 0;
  int throw_in_feedback = -1;  ///< This feedback call (0 = the first) throws; -1 never.
  int throw_in_prepare = -1;
  PreparationProbe* probe = nullptr;

 private:
  double correction_ = 0.1;
};

/// Steers against the estimated offset, with a term its prepare() computes for the next time;
/// HP = 50 %. Can sleep in feedback, or fail or return NaN, on chosen ticks.
class PreparingController final : public rt::Controller {
 public:
  PreparingController() {
    next_times.reserve(4096);
    measured_xt.reserve(4096);
  }

  rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
    return rt::Status::ok();
  }
  rt::TickStatus feedback(const rt::ControlRequest& request, rt::Command& command) override {
    const int tick = feedbacks++;
    if (tick == throw_in_feedback) {
      command.input(0) = std::numeric_limits<double>::quiet_NaN();  // Half-written.
      throw std::runtime_error("injected throw in feedback");
    }
    if (measured_xt.size() < measured_xt.capacity()) {
      measured_xt.push_back(request.measurement != nullptr
                                ? request.measurement->values(model::output::xt)
                                : std::numeric_limits<double>::quiet_NaN());
    }
    if (tick >= slow_from_tick && tick < slow_until_tick) {
      std::this_thread::sleep_for(std::chrono::duration<double>(slow_feedback_s));
    }
    command.input(0) = -0.5 * request.estimate->state(model::state::yt) + feedforward_;
    command.input(1) = 0.25 * feedforward_;
    command.input(2) = 50.0;
    command.mode = rt::CommandMode::run;
    if (tick < fault_from_tick || tick >= fault_until_tick) return rt::TickStatus::ok();
    if (fault_nan) command.input(0) = std::numeric_limits<double>::quiet_NaN();
    return fault_status;
  }
  rt::TickStatus prepare(double next_time_s) override {
    if (prepares++ == throw_in_prepare) throw 42;  // Not a std::exception.
    if (probe != nullptr) {
      if (probe->estimator_inside.load()) ++probe->overlaps;
      const int arrival = ++probe->controller_arrivals;
      if (probe->meet && PreparationProbe::wait_for(probe->estimator_arrivals, arrival)) {
        ++probe->controller_met;
      }
    }
    feedforward_ = slow_recurrence(0.01 * std::sin(next_time_s) + 0.02);
    if (next_times.size() < next_times.capacity()) next_times.push_back(next_time_s);
    return rt::TickStatus::ok();
  }

  void diagnostics(std::span<double> values) const override {
    if (feedbacks - 1 == throw_in_diagnostics)
      throw std::logic_error("injected throw in diagnostics");
    for (double& value : values) value = static_cast<double>(feedbacks);
  }

  int feedbacks = 0;
  int prepares = 0;
  int throw_in_feedback = -1;     ///< This feedback call (0 = the first) throws; -1 never.
  int throw_in_prepare = -1;      ///< This prepare call throws a non-std exception.
  int throw_in_diagnostics = -1;  ///< The diagnostics after this feedback call throw.
  /// Feedback calls number slow_from_tick .. slow_until_tick - 1 sleep slow_feedback_s.
  int slow_from_tick = -1, slow_until_tick = -1;
  double slow_feedback_s = 0.0;
  /// Feedback calls number fault_from_tick .. fault_until_tick - 1 return fault_status, with
  /// a NaN steering when fault_nan.
  int fault_from_tick = -1, fault_until_tick = -1;
  rt::TickStatus fault_status = rt::TickStatus::failed("solver diverged");
  bool fault_nan = false;
  PreparationProbe* probe = nullptr;
  std::vector<double> next_times;
  std::vector<double> measured_xt;  ///< The request's measured x^t per feedback (NaN: none).

 private:
  double feedforward_ = 0.0;
};

struct LoopDoubles {
  explicit LoopDoubles(double duration_s) : reference(duration_s) {}
  StraightReference reference;
  ScriptedHardware hardware;
  PreparingEstimator estimator;
  PreparingController controller;

  rt::LoopParticipants participants() {
    rt::LoopParticipants parts;
    parts.hardware = &hardware;
    parts.estimator = &estimator;
    parts.controller = &controller;
    parts.reference = &reference;
    parts.hardware_name = "test_udp";
    parts.estimator_type = "test_est";
    parts.controller_type = "test_ctl";
    return parts;
  }
};

inline rt::RunSettings quiet_settings(double period_s, double duration_s) {
  rt::RunSettings settings;
  settings.period_s = period_s;
  settings.duration_s = duration_s;
  settings.progress = false;
  return settings;
}

/// The events file a run with log_path_for(name) writes.
inline std::filesystem::path events_path_for(const std::string& name);

inline std::filesystem::path log_path_for(const std::string& name) {
  const std::filesystem::path directory =
      std::filesystem::path(FURROW_BINARY_DIR) / "test-output" / "runtime";
  std::filesystem::create_directories(directory);
  return directory / (name + "-" + std::to_string(::getpid()) + ".csv");
}

inline std::filesystem::path events_path_for(const std::string& name) {
  std::filesystem::path path = log_path_for(name);
  return path.replace_filename(path.stem().string() + ".events.csv");
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

/// The log's rows (header included) as cells.
inline std::vector<std::vector<std::string>> read_cells(const std::filesystem::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream text(read_text(path));
  std::string line;
  while (std::getline(text, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream stream(line);
    while (std::getline(stream, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

inline std::size_t column_of(const std::vector<std::vector<std::string>>& rows,
                             const std::string& name) {
  for (std::size_t i = 0; i < rows.front().size(); ++i) {
    if (rows.front()[i] == name) return i;
  }
  return std::string::npos;
}

}  // namespace furrow::testing
