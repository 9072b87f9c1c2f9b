#include "furrow/sim/fault_injector.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace furrow::sim {

namespace {

constexpr int plant_index(ActuatorId actuator) noexcept {
  switch (actuator) {
    case ActuatorId::trailer_steering:
      return plant::delta_i;
    case ActuatorId::hydrostat:
      return plant::hp;
    case ActuatorId::tractor_steering:
      break;
  }
  return plant::delta_t;
}

double& target_of(ActuatorTargets& targets, ActuatorId actuator) noexcept {
  switch (actuator) {
    case ActuatorId::trailer_steering:
      return targets.delta_i_rad;
    case ActuatorId::hydrostat:
      return targets.hp_pct;
    case ActuatorId::tractor_steering:
      break;
  }
  return targets.delta_t_rad;
}

const ActuatorLimits& limits_of(const ActuatorSettings& settings, ActuatorId actuator) noexcept {
  switch (actuator) {
    case ActuatorId::trailer_steering:
      return settings.trailer_steering;
    case ActuatorId::hydrostat:
      return settings.hydrostat;
    case ActuatorId::tractor_steering:
      break;
  }
  return settings.tractor_steering;
}

template <class Fault>
bool any_active(const std::vector<Fault>& faults, double time_s) noexcept {
  return std::any_of(faults.begin(), faults.end(),
                     [&](const Fault& fault) { return fault.window.contains(time_s); });
}

}  // namespace

FaultInjector::FaultInjector(FaultSettings settings, const ActuatorSettings& actuators)
    : settings_(std::move(settings)),
      actuators_(actuators),
      stuck_position_(settings_.actuators.size(), 0.0),
      stuck_captured_(settings_.actuators.size(), 0),
      frozen_(settings_.sensors.size(), model::OutputVector::Zero()),
      frozen_captured_(settings_.sensors.size(), 0) {}

void FaultInjector::reset() noexcept {
  std::fill(stuck_captured_.begin(), stuck_captured_.end(), 0);
  std::fill(frozen_captured_.begin(), frozen_captured_.end(), 0);
  delivered_.setZero();
  delivered_any_ = false;
}

bool FaultInjector::fails(IoCall call, double time_s) const noexcept {
  return std::any_of(settings_.failures.begin(), settings_.failures.end(),
                     [&](const IoFailure& failure) {
                       return failure.call == call && failure.window.contains(time_s);
                     });
}

double FaultInjector::latency_s(IoCall call, double time_s) const noexcept {
  double total_s = 0.0;
  for (const IoLatency& latency : settings_.latencies) {
    if (latency.call == call && latency.window.contains(time_s)) total_s += latency.latency_s;
  }
  return total_s;
}

ActiveFaults FaultInjector::active(double time_s) const noexcept {
  return {any_active(settings_.sensors, time_s),
          fails(IoCall::read, time_s),
          fails(IoCall::write, time_s),
          any_active(settings_.latencies, time_s),
          any_active(settings_.actuators, time_s),
          any_active(settings_.traction_losses, time_s)};
}

void FaultInjector::corrupt(double time_s, model::OutputVector& outputs) noexcept {
  const model::OutputVector clean = outputs;
  // Frozen channels first, so a NaN or Inf fault at the same time wins over them.
  for (std::size_t f = 0; f < settings_.sensors.size(); ++f) {
    const SensorFault& fault = settings_.sensors[f];
    if (!fault.window.contains(time_s)) {
      frozen_captured_[f] = 0;
      continue;
    }
    if (fault.mode != SensorFaultMode::frozen) continue;
    if (!frozen_captured_[f]) {
      frozen_[f] = delivered_any_ ? delivered_ : clean;
      frozen_captured_[f] = 1;
    }
    for (int j = 0; j < model::kOutputSize; ++j) {
      if (fault.channel_mask & (1u << j)) outputs(j) = frozen_[f](j);
    }
  }
  for (const SensorFault& fault : settings_.sensors) {
    if (fault.mode == SensorFaultMode::frozen || !fault.window.contains(time_s)) continue;
    const double value = fault.mode == SensorFaultMode::inf
                             ? std::numeric_limits<double>::infinity()
                             : std::numeric_limits<double>::quiet_NaN();
    for (int j = 0; j < model::kOutputSize; ++j) {
      if (fault.channel_mask & (1u << j)) outputs(j) = value;
    }
  }
  delivered_ = outputs;
  delivered_any_ = true;
}

Traction FaultInjector::traction(double time_s, Traction traction) const noexcept {
  for (const TractionLoss& loss : settings_.traction_losses) {
    if (!loss.window.contains(time_s)) continue;
    traction.mu = std::min(traction.mu, loss.ceiling.mu);
    traction.kappa = std::min(traction.kappa, loss.ceiling.kappa);
    traction.eta = std::min(traction.eta, loss.ceiling.eta);
  }
  return traction;
}

ActuatorTargets FaultInjector::targets(double time_s, const PlantState& z,
                                       ActuatorTargets targets) noexcept {
  for (std::size_t f = 0; f < settings_.actuators.size(); ++f) {
    const ActuatorFault& fault = settings_.actuators[f];
    if (!fault.window.contains(time_s)) {
      stuck_captured_[f] = 0;
      continue;
    }
    const ActuatorLimits& limits = limits_of(actuators_, fault.actuator);
    double& target = target_of(targets, fault.actuator);
    switch (fault.mode) {
      case ActuatorFaultMode::stuck:
        if (!stuck_captured_[f]) {
          stuck_position_[f] = z(plant_index(fault.actuator));
          stuck_captured_[f] = 1;
        }
        target = stuck_position_[f];
        break;
      case ActuatorFaultMode::saturated_max:
        target = limits.maximum;
        break;
      case ActuatorFaultMode::saturated_min:
        target = limits.minimum;
        break;
    }
  }
  return targets;
}

void FaultInjector::hold_stuck(double time_s, PlantState& z) const noexcept {
  for (std::size_t f = 0; f < settings_.actuators.size(); ++f) {
    const ActuatorFault& fault = settings_.actuators[f];
    if (fault.mode == ActuatorFaultMode::stuck && stuck_captured_[f] &&
        fault.window.contains(time_s)) {
      z(plant_index(fault.actuator)) = stuck_position_[f];
    }
  }
}

}  // namespace furrow::sim
