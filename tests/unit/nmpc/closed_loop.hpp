#pragma once
// Closed-loop harness for the nmpc tests: the plant is RK4 (10 steps per period) of
// furrow::model::derivative with its own traction and the hitch angle that follows from its
// state (a towed trailer), the estimate is the plant state itself, and the references are
// analytic (straight line, circle) for the forward hitch and defined for every time.

#include <cmath>
#include <vector>

#include "furrow/nmpc/nmpc_controller.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "furrow/runtime/parameters.hpp"

namespace furrow::nmpc::testing {

inline constexpr double kPeriodS = 0.2;
inline constexpr double kHingeAheadM = 1.1;     // L^d
inline constexpr double kTrailerLengthM = 1.3;  // L^i

/// What the core hands the controller at configure: its name, the period and the reference.
inline runtime::PluginContext context_for(const reference::Reference& reference) {
  runtime::PluginContext context;
  context.instance_name = "controller";
  context.period_s = kPeriodS;
  context.reference = &reference;
  return context;
}

/// Along +x from the origin at constant speed.
class StraightReference final : public reference::Reference {
 public:
  explicit StraightReference(double speed_mps) : speed_mps_(speed_mps) {}
  reference::ReferencePoint at(double time_s) const noexcept override {
    const double s = speed_mps_ * std::max(time_s, 0.0);
    reference::ReferencePoint point;
    point.time_s = time_s;
    point.state << s, 0.0, 0.0, s + kHingeAheadM - kTrailerLengthM, 0.0, 0.0, speed_mps_;
    return point;
  }
  double duration_s() const noexcept override { return 1e6; }

 private:
  double speed_mps_;
};

/// Counter-clockwise circle through the origin, centre (0, radius), starting along +x; the
/// trailer in the steady state of the forward hitch (docs/sim.md): yaw gap
/// atan(L^i / R_i) - atan(L^d / R) with R_i^2 = R^2 + L^d^2 - L^i^2.
class CircleReference final : public reference::Reference {
 public:
  CircleReference(double radius_m, double speed_mps) : radius_m_(radius_m), speed_mps_(speed_mps) {}
  reference::ReferencePoint at(double time_s) const noexcept override {
    const double tractor = speed_mps_ * std::max(time_s, 0.0) / radius_m_;
    const double trailer_radius = std::sqrt(radius_m_ * radius_m_ + kHingeAheadM * kHingeAheadM -
                                            kTrailerLengthM * kTrailerLengthM);
    const double trailer = tractor - (std::atan(kTrailerLengthM / trailer_radius) -
                                      std::atan(kHingeAheadM / radius_m_));
    const double xt = radius_m_ * std::sin(tractor), yt = radius_m_ * (1.0 - std::cos(tractor));
    reference::ReferencePoint point;
    point.time_s = time_s;
    point.segment = reference::Segment::curve;
    point.state << xt, yt, tractor,
        xt + kHingeAheadM * std::cos(tractor) - kTrailerLengthM * std::cos(trailer),
        yt + kHingeAheadM * std::sin(tractor) - kTrailerLengthM * std::sin(trailer), trailer,
        speed_mps_;
    return point;
  }
  double duration_s() const noexcept override { return 1e6; }

 private:
  double radius_m_;
  double speed_mps_;
};

struct TickRecord {
  double time_s = 0.0;
  runtime::TickCode feedback = runtime::TickCode::ok;
  runtime::TickCode prepare = runtime::TickCode::ok;
  double tractor_error_m = 0.0;
  double trailer_error_m = 0.0;
  model::StateVector state = model::StateVector::Zero();
  model::InputVector input = model::InputVector::Zero();
};

class ClosedLoop {
 public:
  ClosedLoop(const reference::Reference& reference, const runtime::ParameterSet& parameters,
             model::ParameterVector plant_parameters, model::ParameterVector controller_parameters)
      : reference_(reference),
        plant_(ocp::VehicleKinematics{{}, ocp::ArticulationSource::state}, kPeriodS, 10),
        plant_parameters_(plant_parameters),
        controller_parameters_(controller_parameters) {
    runtime::PluginContext context;
    context.instance_name = "controller";
    context.period_s = kPeriodS;
    context.reference = &reference_;
    status_message = controller.configure(parameters, context).message();
  }

  /// Runs `ticks` periods from the current time; `before_tick(k)` may edit the plant state.
  template <class BeforeTick>
  std::vector<TickRecord> run(int ticks, BeforeTick before_tick) {
    std::vector<TickRecord> records;
    for (int tick = 0; tick < ticks; ++tick) {
      before_tick(tick, state);
      TickRecord record;
      record.time_s = time_s_;
      runtime::Estimate estimate;
      estimate.time_s = time_s_;
      estimate.state = state;
      estimate.parameters = controller_parameters_;
      runtime::ControlRequest request{time_s_, &estimate, &reference_, &command};
      runtime::Command next = command;
      record.feedback = controller.feedback(request, next).code;
      if (record.feedback != runtime::TickCode::failed) command = next;
      record.prepare = controller.prepare(time_s_ + kPeriodS).code;
      const model::StateVector target = reference_.at(time_s_).state;
      record.tractor_error_m = std::hypot(state(0) - target(0), state(1) - target(1));
      record.trailer_error_m = std::hypot(state(3) - target(3), state(4) - target(4));
      record.state = state;
      record.input = command.input;
      records.push_back(record);
      Eigen::VectorXd next_state(7);
      plant_.simulate(state, command.input, plant_parameters_, next_state);
      state = next_state;
      time_s_ += kPeriodS;
    }
    return records;
  }
  std::vector<TickRecord> run(int ticks) {
    return run(ticks, [](int, model::StateVector&) {});
  }

  NmpcController controller;
  std::string status_message;
  model::StateVector state = model::StateVector::Zero();
  runtime::Command command{};

 private:
  const reference::Reference& reference_;
  ocp::Rk4Integrator<ocp::VehicleKinematics> plant_;
  model::ParameterVector plant_parameters_;
  model::ParameterVector controller_parameters_;
  double time_s_ = 0.0;
};

inline double mean_of(const std::vector<TickRecord>& records, std::size_t from,
                      double TickRecord::*field) {
  double sum = 0.0;
  for (std::size_t i = from; i < records.size(); ++i) sum += records[i].*field;
  return sum / static_cast<double>(records.size() - from);
}

inline int count_failed(const std::vector<TickRecord>& records) {
  int failed = 0;
  for (const auto& r : records) {
    failed += (r.feedback == runtime::TickCode::failed) + (r.prepare == runtime::TickCode::failed);
  }
  return failed;
}

}  // namespace furrow::nmpc::testing
