#include "furrow/lmpc/lmpc_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "furrow/lmpc/state_transform.hpp"
#include "furrow/model/hitch_geometry.hpp"

namespace furrow::lmpc {

namespace fr = furrow::runtime;
namespace fm = furrow::model;

namespace {
/// Learned traction below this makes the inverse transform ill-conditioned (it divides by mu,
/// kappa, eta); an estimate that low means the vehicle is stuck and no transform helps.
constexpr double kMinTraction = 0.2;

/// The trailer's pose from the tractor's, the measured beta and delta^i, for the vehicle's hitch
/// layout (model/hitch_geometry.hpp): the wheel heads along psi^t - beta - delta^i.
fm::StateVector with_trailer_from_hitch(fm::StateVector x, double beta_rad, double delta_i_rad,
                                        const fm::VehicleConstants& c) noexcept {
  const Eigen::Vector2d wheel = fm::trailer_wheel_m(x(fm::state::xt), x(fm::state::yt),
                                                    x(fm::state::psit), beta_rad, delta_i_rad, c);
  x(fm::state::xi) = wheel.x();
  x(fm::state::yi) = wheel.y();
  x(fm::state::psii) = x(fm::state::psit) - beta_rad - delta_i_rad;
  return x;
}
}  // namespace

fr::Status LmpcController::configure(const fr::ParameterSet& parameters,
                                     const fr::PluginContext& context) {
  LmpcSettings s;
  if (fr::Status status = read_lmpc_settings(parameters, s); !status) return status;
  const fm::VehicleConstants& v = context.vehicle;
  if (!(v.tractor_wheelbase_m > 0.0 && v.trailer_length_m > 0.0 && v.hitch_offset_m >= 0.0 &&
        v.speed_time_constant_s > 0.0 && v.hydrostat_gain_mps_per_pct > 0.0)) {
    return fr::Status::error(
        "vehicle constants must be positive (tractor_wheelbase_m, trailer_length_m, "
        "speed_time_constant_s, hydrostat_gain_mps_per_pct) and hitch_offset_m non-negative");
  }
  if (!(context.period_s > 0.0) || !std::isfinite(context.period_s)) {
    return fr::Status::error("control period must be positive, got " +
                             std::to_string(context.period_s) + " s");
  }
  const long horizon = std::lround(s.horizon_s / context.period_s);
  if (horizon < 1) {
    return fr::Status::error("horizon_s (" + std::to_string(s.horizon_s) +
                             " s) must be at least one control period (" +
                             std::to_string(context.period_s) + " s)");
  }
  try {
    qp_ = std::make_unique<LmpcQp>(discretise_exactly(v.speed_time_constant_s, context.period_s),
                                   static_cast<int>(horizon), s);
  } catch (const std::exception& error) {
    return fr::Status::error(std::string("lmpc QP setup: ") + error.what());
  }
  settings_ = s;
  vehicle_ = v;
  period_s_ = context.period_s;
  context_reference_ = context.reference;
  return fr::Status::ok();
}

fr::Status LmpcController::activate() {
  prepared_ = false;
  last_virtual_input_.setZero();
  last_steering_held_ = false;
  last_report_ = {};
  clamped_delta_t_ = clamped_delta_i_ = clamped_hp_ = steering_held_ticks_ = 0;
  return fr::Status::ok();
}

void LmpcController::fill_reference(const reference::Reference& reference, double time_s) noexcept {
  for (int j = 0; j <= qp_->horizon(); ++j) {
    const reference::ReferencePoint point = reference.at(time_s + j * period_s_);
    // The reference's v is the wanted ground speed, so it is transformed with mu = 1.
    qp_->set_reference(j, to_linear_state<double>(point.state, 1.0));
  }
}

fr::TickStatus LmpcController::prepare(double next_time_s) noexcept {
  if (!qp_ || context_reference_ == nullptr || !std::isfinite(next_time_s)) {
    prepared_ = false;
    return fr::TickStatus::ok();
  }
  fill_reference(*context_reference_, next_time_s);
  prepared_time_s_ = next_time_s;
  prepared_ = true;
  return fr::TickStatus::ok();
}

void LmpcController::write_hold(const fr::ControlRequest& request,
                                fr::Command& command) const noexcept {
  fm::InputVector held = fm::InputVector::Zero();
  if (request.previous_command != nullptr && request.previous_command->input.allFinite()) {
    held(fm::input::delta_t) =
        std::clamp(request.previous_command->input(fm::input::delta_t),
                   -bounds_.max_tractor_steering_rad, bounds_.max_tractor_steering_rad);
    held(fm::input::delta_i) =
        std::clamp(request.previous_command->input(fm::input::delta_i),
                   -bounds_.max_trailer_steering_rad, bounds_.max_trailer_steering_rad);
  }
  command.input = held;
  command.mode = fr::CommandMode::run;
}

fr::TickStatus LmpcController::feedback(const fr::ControlRequest& request,
                                        fr::Command& command) noexcept {
  const reference::Reference* reference =
      request.reference != nullptr ? request.reference : context_reference_;
  if (!qp_ || request.estimate == nullptr || reference == nullptr) {
    write_hold(request, command);
    return fr::TickStatus::failed("lmpc: not configured, or no estimate or no reference");
  }
  const fr::Estimate& estimate = *request.estimate;
  if (!estimate.state.allFinite() || !estimate.parameters.allFinite() ||
      !std::isfinite(request.time_s)) {
    write_hold(request, command);
    return fr::TickStatus::failed("lmpc: non-finite estimate");
  }
  // The reference window prepared for this tick is reused only if it is for this very time
  // and the same reference; otherwise it is sampled now.
  if (!prepared_ || prepared_time_s_ != request.time_s || reference != context_reference_) {
    fill_reference(*reference, request.time_s);
  }
  prepared_ = false;

  const fm::ParameterVector& p = estimate.parameters;
  Traction traction;
  if (settings_.use_traction_estimates && estimate.traction_estimated) {
    traction.mu = std::clamp(p(fm::param::mu), kMinTraction, 1.0);
    traction.kappa = std::clamp(p(fm::param::kappa), kMinTraction, 1.0);
    traction.eta = std::clamp(p(fm::param::eta), kMinTraction, 1.0);
  }
  const double beta_rad = p(fm::param::beta);

  // u_z,-1 is what the command actually applied produces at the current state: after a clamp
  // or a held steering angle, the rate penalty starts from reality, not from the QP's wish.
  fm::InputVector previous = fm::InputVector::Zero();
  if (request.previous_command != nullptr && request.previous_command->input.allFinite()) {
    previous = request.previous_command->input;
  }
  // Estimators built on eq. (1) let the trailer's states drift from the physical hitch while
  // the trailer steers (eq. (1) has no joint-rate term; docs/sim.md); a controller fed by them
  // feeds that drift back. The hitch geometry with the measured beta does not drift.
  const fm::StateVector x = settings_.trailer_pose == TrailerPose::hitch_geometry
                                ? with_trailer_from_hitch(estimate.state, beta_rad,
                                                          previous(fm::input::delta_i), vehicle_)
                                : estimate.state;
  const VirtualInput previous_virtual = virtual_input(x, previous, beta_rad, traction, vehicle_);
  const LinearState state = to_linear_state<double>(x, traction.mu);

  last_report_ = qp_->solve(state, previous_virtual);
  if (!last_report_.solution_usable) {
    write_hold(request, command);
    return fr::TickStatus::failed("lmpc: QP solution not usable");
  }
  const VirtualInput u_z = qp_->first_input();
  const Eigen::Vector2d held(previous(fm::input::delta_t), previous(fm::input::delta_i));
  ActuatorInput actuator = to_actuator_input(u_z, x, beta_rad, traction, vehicle_, bounds_,
                                             settings_.min_steering_speed_mps, held);
  if (settings_.trailer_steering == TrailerSteering::wheel_heading && !actuator.steering_held) {
    const double wanted_delta_i_rad =
        wheel_heading_trailer_steering(u_z, x, beta_rad, actuator.input(fm::input::delta_t),
                                       previous(fm::input::delta_i), traction, vehicle_, period_s_);
    const double imax = bounds_.max_trailer_steering_rad;
    actuator.input(fm::input::delta_i) = std::clamp(wanted_delta_i_rad, -imax, imax);
    actuator.clamped_delta_i = actuator.input(fm::input::delta_i) != wanted_delta_i_rad;
  }
  if (!actuator.input.allFinite()) {
    write_hold(request, command);
    return fr::TickStatus::failed("lmpc: non-finite actuator input");
  }
  clamped_delta_t_ += actuator.clamped_delta_t ? 1 : 0;
  clamped_delta_i_ += actuator.clamped_delta_i ? 1 : 0;
  clamped_hp_ += actuator.clamped_hp ? 1 : 0;
  steering_held_ticks_ += actuator.steering_held ? 1 : 0;
  last_virtual_input_ = u_z;
  last_steering_held_ = actuator.steering_held;
  command.input = actuator.input;
  command.mode = fr::CommandMode::run;
  if (last_report_.status != ocp::QpStatus::converged) {
    return fr::TickStatus::degraded("lmpc: QP hit its iteration limit");
  }
  return fr::TickStatus::ok();
}

std::vector<std::string> LmpcController::diagnostic_names() const {
  return {"qp_iterations",   "kkt_residual", "qp_status",          "clamped_delta_t",
          "clamped_delta_i", "clamped_hp",   "steering_held_ticks"};
}

void LmpcController::diagnostics(std::span<double> values) const noexcept {
  const double row[] = {
      static_cast<double>(last_report_.iterations), last_report_.kkt_residual,
      static_cast<double>(last_report_.status),     static_cast<double>(clamped_delta_t_),
      static_cast<double>(clamped_delta_i_),        static_cast<double>(clamped_hp_),
      static_cast<double>(steering_held_ticks_)};
  for (std::size_t i = 0; i < values.size() && i < std::size(row); ++i) values[i] = row[i];
}

}  // namespace furrow::lmpc
