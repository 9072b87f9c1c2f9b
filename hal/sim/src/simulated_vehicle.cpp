#include "furrow/sim/simulated_vehicle.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace furrow::sim {

using runtime::Command;
using runtime::CommandMode;
using runtime::Measurement;
using runtime::Status;
using runtime::TickStatus;
using runtime::TruthSample;

namespace {
Status check_vehicle(const model::VehicleConstants& vehicle) {
  const std::pair<const char*, double> lengths[] = {
      {"tractor_wheelbase_m", vehicle.tractor_wheelbase_m},
      {"trailer_length_m", vehicle.trailer_length_m},
      {"hitch_offset_m", vehicle.hitch_offset_m},
      {"speed_time_constant_s", vehicle.speed_time_constant_s},
      {"hydrostat_gain_mps_per_pct", vehicle.hydrostat_gain_mps_per_pct}};
  for (const auto& [name, value] : lengths) {
    if (!(std::isfinite(value) && value > 0.0)) {
      return Status::error(std::string("vehicle.") + name + " must be finite and > 0, got " +
                           std::to_string(value));
    }
  }
  return Status::ok();
}

/// Blocks the calling thread for `seconds` of wall-clock time (an injected latency).
void sleep_for_s(double seconds) noexcept {
  if (!(seconds > 0.0)) return;
  timespec remaining{};
  remaining.tv_sec = static_cast<time_t>(seconds);
  remaining.tv_nsec = static_cast<long>((seconds - static_cast<double>(remaining.tv_sec)) * 1e9);
  while (nanosleep(&remaining, &remaining) != 0 && errno == EINTR) {
  }
}

double flag(bool value) noexcept {
  return value ? 1.0 : 0.0;
}
}  // namespace

Status SimulatedVehicle::configure(const runtime::ParameterSet& parameters,
                                   const runtime::PluginContext& context) {
  // A failed configure leaves the instance unconfigured, not half old, half new.
  settings_.reset();
  SimSettings settings;
  if (Status status = read_sim_settings(parameters, settings); !status) return status;
  if (Status status = check_vehicle(context.vehicle); !status) return status;
  if (context.reference == nullptr) {
    return Status::error(
        "the sim plugin needs the run's reference to place the vehicle at its "
        "start, and the context has none");
  }

  reference_ = context.reference;
  seed_ = settings.seed.value_or(context.seed);
  plant_.emplace(context.vehicle, settings.actuators);
  traction_profile_.emplace(settings.traction);
  gnss_.emplace(settings.gnss_dropouts, settings.gnss_outliers);
  noise_.emplace(settings.noise, seed_);
  faults_.emplace(settings.faults, settings.actuators);
  settings_ = std::move(settings);
  reset();
  return Status::ok();
}

Status SimulatedVehicle::activate() {
  if (!settings_) return Status::error("activate() before a successful configure()");
  reset();
  return Status::ok();
}

void SimulatedVehicle::reset() noexcept {
  initialised_ = false;
  command_written_ = false;
  time_s_ = 0.0;
  state_ = PlantState::Zero();
  targets_ = {};
  traction_ = {};
  gnss_dropout_ = false;
  gnss_outlier_ = false;
  last_gnss_fix_m_.setZero();
  rejected_commands_ = 0;
  active_faults_ = {};
  received_ = {};
  received_any_ = false;
  bad_commands_ = 0;
  if (noise_) noise_->reseed(seed_);
  if (faults_) faults_->reset();
}

std::vector<std::string> SimulatedVehicle::diagnostic_names() const {
  return {"gnss_dropout",      "gnss_outlier",   "mu_true",    "kappa_true",  "eta_true",
          "rejected_commands", "fault_sensor",   "fault_read", "fault_write", "fault_latency",
          "fault_actuator",    "fault_traction", "rx_delta_t", "rx_delta_i",  "rx_hp",
          "rx_mode",           "bad_commands"};
}

void SimulatedVehicle::diagnostics(std::span<double> values) const noexcept {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  const ActiveFaults& active = active_faults_;
  const double all[] = {flag(gnss_dropout_),
                        flag(gnss_outlier_),
                        traction_.mu,
                        traction_.kappa,
                        traction_.eta,
                        static_cast<double>(rejected_commands_),
                        flag(active.sensor),
                        flag(active.read_failure),
                        flag(active.write_failure),
                        flag(active.latency),
                        flag(active.actuator),
                        flag(active.traction),
                        received_any_ ? received_.input(model::input::delta_t) : kNone,
                        received_any_ ? received_.input(model::input::delta_i) : kNone,
                        received_any_ ? received_.input(model::input::hp) : kNone,
                        received_any_ ? static_cast<double>(received_.mode) : kNone,
                        static_cast<double>(bad_commands_)};
  for (std::size_t j = 0; j < values.size() && j < std::size(all); ++j) values[j] = all[j];
}

void SimulatedVehicle::initialise(double time_s) noexcept {
  const reference::ReferencePoint start = reference_->at(time_s);
  const double psi = start.state(model::state::psit) + settings_->initial_heading_offset_rad;
  const double reference_psi = start.state(model::state::psit);
  // Lateral offset is to the left of the reference's heading.
  const double x =
      start.state(model::state::xt) - settings_->initial_offset_lateral_m * std::sin(reference_psi);
  const double y =
      start.state(model::state::yt) + settings_->initial_offset_lateral_m * std::cos(reference_psi);
  state_ = plant_->aligned_state(x, y, psi, settings_->initial_speed_mps);
  if (!command_written_) {
    // Until the first command the actuators hold where they start.
    targets_ = {state_(plant::delta_t), state_(plant::delta_i), state_(plant::hp)};
  }
  time_s_ = time_s;
  initialised_ = true;
}

void SimulatedVehicle::advance_to(double time_s) noexcept {
  const double span_s = time_s - time_s_;
  if (span_s > 0.0) {
    // Equal steps no longer than step_s that land exactly on time_s.
    const double steps = std::max(1.0, std::ceil(span_s / settings_->step_s - 1e-9));
    const double dt_s = span_s / steps;
    for (double k = 0.0; k < steps; k += 1.0) {
      const double t = time_s_ + k * dt_s;
      // Traction is held over one step (zero-order hold), so RK4 sees a smooth right side.
      const Traction traction =
          faults_->traction(t, traction_profile_->at(t, state_(plant::xt), state_(plant::yt)));
      plant_->step(state_, faults_->targets(t, state_, targets_), traction, dt_s);
      faults_->hold_stuck(t, state_);
    }
  }
  time_s_ = time_s;
  traction_ = faults_->traction(
      time_s_, traction_profile_->at(time_s_, state_(plant::xt), state_(plant::yt)));
}

TickStatus SimulatedVehicle::read(double time_s, Measurement& measurement) noexcept {
  if (!settings_) return TickStatus::failed("sim not configured");
  if (!std::isfinite(time_s)) return TickStatus::failed("non-finite read time");
  if (!initialised_) {
    initialise(time_s);
    if (!state_.allFinite()) {
      initialised_ = false;
      return TickStatus::failed("the reference's start pose is not finite");
    }
  } else if (time_s < time_s_) {
    return TickStatus::failed("read time went backwards");
  }
  advance_to(time_s);
  active_faults_ = faults_->active(time_s);
  sleep_for_s(faults_->latency_s(IoCall::read, time_s));

  namespace out = model::output;
  const Eigen::Vector2d trailer = plant_->trailer_wheel_m(state_);
  model::OutputVector y;
  y(out::xt) = state_(plant::xt);
  y(out::yt) = state_(plant::yt);
  y(out::xi) = trailer.x();
  y(out::yi) = trailer.y();
  y(out::v) = state_(plant::v);
  y(out::delta_t) = state_(plant::delta_t);
  y(out::delta_i) = state_(plant::delta_i);
  y(out::hp) = state_(plant::hp);
  y(out::beta) = TractorTrailerPlant::beta_rad(state_);
  noise_->apply(y);

  gnss_dropout_ = gnss_->in_dropout(time_s);
  gnss_outlier_ = gnss_->in_outlier(time_s);
  const double offset_m = gnss_->outlier_offset_m(time_s);
  const int gnss_outputs[] = {out::xt, out::yt, out::xi, out::yi};
  for (int j = 0; j < 4; ++j) {
    double& value = y(gnss_outputs[j]);
    if (gnss_dropout_) {
      value = last_gnss_fix_m_(j);  // A receiver without a fix repeats its last one.
    } else {
      value += offset_m;
      last_gnss_fix_m_(j) = value;
    }
  }

  // A failed read delivers nothing; the plant has still moved on to time_s.
  if (active_faults_.read_failure) return TickStatus::failed("sim fault: injected read failure");
  faults_->corrupt(time_s, y);

  measurement.time_s = time_s;
  measurement.values = y;
  measurement.valid.fill(true);
  for (const int j : gnss_outputs) measurement.valid[j] = !gnss_dropout_;
  return TickStatus::ok();
}

void SimulatedVehicle::record_received(const Command& command) noexcept {
  received_ = command;
  received_any_ = true;
  if (!plant_->within_range(command.input)) ++bad_commands_;
}

TickStatus SimulatedVehicle::write(const Command& command) noexcept {
  if (!settings_) return TickStatus::failed("sim not configured");
  record_received(command);
  // Write faults are timed by the tick the command belongs to: the last read's time.
  sleep_for_s(faults_->latency_s(IoCall::write, time_s_));
  if (faults_->fails(IoCall::write, time_s_)) {
    return TickStatus::failed("sim fault: injected write failure");
  }
  if (command.mode == CommandMode::safe_stop) {
    // A safe stop is always honoured; its input values are not used.
    targets_ = initialised_ ? plant_->safe_stop_targets(state_) : ActuatorTargets{};
    command_written_ = true;
    return TickStatus::ok();
  }
  if (!command.input.allFinite()) {
    ++rejected_commands_;
    return TickStatus::failed("non-finite command");
  }
  targets_ = plant_->targets_for(command.input);
  command_written_ = true;
  return TickStatus::ok();
}

bool SimulatedVehicle::truth(TruthSample& sample) const noexcept {
  if (!initialised_) return false;
  sample.state = plant_->model_state(state_);
  sample.parameters(model::param::mu) = traction_.mu;
  sample.parameters(model::param::kappa) = traction_.kappa;
  sample.parameters(model::param::eta) = traction_.eta;
  sample.parameters(model::param::beta) = TractorTrailerPlant::beta_rad(state_);
  return true;
}

}  // namespace furrow::sim
