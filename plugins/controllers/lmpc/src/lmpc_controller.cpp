#include "furrow/lmpc/lmpc_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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
/// kappa, eta below this are what the NMHE reads into noise at a crawl (0.27 at 0.5 m/s on
/// ground at 1): delta = atan(..) / kappa would then swing the steering to its stops.
constexpr double kMinSideTraction = 0.5;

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

/// Rotation of a world-frame pair into the frame at yaw psi (cos, sin given), in place.
void into_frame(double& x, double& y, double c, double s) noexcept {
  const double along = c * x + s * y;
  y = -s * x + c * y;
  x = along;
}

/// The tractor's pairs of z (position, velocity) into the frame.
void tractor_into_frame(LinearState& state, double c, double s) noexcept {
  into_frame(state(z::xt), state(z::yt), c, s);
  into_frame(state(z::vxt), state(z::vyt), c, s);
}

/// The discretised axes with the lag of the actuator that drives each: in the heading frame the
/// tractor's axis 0 is the hydrostat's channel and axis 1 the steering's; the trailer's virtual
/// inputs act through its steering.
AxisModels lagged_axes(const ActuatorModels& a, double tau_s, double period_s) {
  return {discretise_lagged_axis(tau_s, a.hydrostat.time_constant_s, period_s),
          discretise_lagged_axis(tau_s, a.tractor_steering.time_constant_s, period_s),
          discretise_lagged_axis(tau_s, a.trailer_steering.time_constant_s, period_s),
          discretise_lagged_axis(tau_s, a.trailer_steering.time_constant_s, period_s)};
}

/// Neighbouring speeds of the QP bank (steering_weight_speed_mps).
constexpr double kBankSpeedRatio = 1.1;

/// Moves `value` at most `step` from `from`; true if that changed it by more than rounding.
bool limit_step(double& value, double from, double step) noexcept {
  const double limited = std::clamp(value, from - step, from + step);
  const bool changed = std::abs(limited - value) > 1e-9 * std::max(1.0, step);
  value = limited;
  return changed;
}
}  // namespace

std::vector<fr::ParameterIssue> LmpcController::validate(const fr::ParameterSet& parameters,
                                                         const fr::PluginContext& context) {
  LmpcSettings s;
  return read_lmpc_settings(parameters, context.period_s, s);
}

fr::Status LmpcController::configure(const fr::ParameterSet& parameters,
                                     const fr::PluginContext& context) {
  LmpcSettings s;
  if (fr::Status read =
          fr::issues_status("lmpc", read_lmpc_settings(parameters, context.period_s, s));
      !read) {
    return read;
  }
  const fm::VehicleConstants& v = context.vehicle;
  if (!(v.tractor_wheelbase_m > 0.0 && v.trailer_length_m > 0.0 && v.hitch_offset_m >= 0.0 &&
        v.speed_time_constant_s > 0.0 && v.hydrostat_gain_mps_per_pct > 0.0)) {
    return fr::Status::error(
        "vehicle constants must be positive (tractor_wheelbase_m, trailer_length_m, "
        "speed_time_constant_s, hydrostat_gain_mps_per_pct) and hitch_offset_m non-negative");
  }
  const long horizon = std::lround(s.horizon_s / context.period_s);
  qp_ = nullptr;
  bank_.clear();
  bank_speeds_mps_.clear();
  // Speeds 10 % apart from the lowest steering speed to the speed bound: the weight changes by
  // at most (1.05)^4 = 22 % from the one the tick's speed asks for.
  if (s.steering_weight_speed_mps > 0.0) {
    for (double w = s.min_steering_speed_mps;; w *= kBankSpeedRatio) {
      bank_speeds_mps_.push_back(w);
      if (w >= s.max_velocity_mps) break;
    }
  } else {
    bank_speeds_mps_.push_back(0.0);
  }
  const AxisModels axes = lagged_axes(s.actuators, v.speed_time_constant_s, context.period_s);
  try {
    for (double w : bank_speeds_mps_) {
      LmpcSettings scheduled = s;
      if (w > 0.0)
        scheduled.input_change_weights[1] *= std::pow(s.steering_weight_speed_mps / w, 4);
      bank_.push_back(
          std::make_unique<LmpcQp>(axes, static_cast<int>(horizon), context.period_s, scheduled));
    }
  } catch (const std::exception& error) {
    bank_.clear();
    return fr::Status::error(std::string("lmpc QP setup: ") + error.what());
  }
  qp_ = bank_.front().get();
  drift_.configure(axes, s.drift_gain, context.period_s);
  settings_ = s;
  vehicle_ = v;
  period_s_ = context.period_s;
  context_reference_ = context.reference;
  observer_.configure(s.actuators, bounds_, context.period_s);
  reference_window_.setZero(kLinearStateSize, horizon + 1);
  return fr::Status::ok();
}

fr::Status LmpcController::activate() {
  prepared_ = false;
  last_virtual_input_.setZero();
  last_steering_held_ = false;
  last_report_ = {};
  observer_.reset();
  drift_.reset();
  travelled_m_ = 0.0;
  clamped_delta_t_ = clamped_delta_i_ = clamped_hp_ = steering_held_ticks_ = 0;
  rate_limited_ = speed_bounds_dropped_ = 0;
  return fr::Status::ok();
}

void LmpcController::fill_reference(const reference::Reference& reference, double time_s) noexcept {
  for (int j = 0; j <= qp_->horizon(); ++j) {
    const reference::ReferencePoint point = reference.at(time_s + j * period_s_);
    // The reference's v is the wanted ground speed, so it is transformed with mu = 1.
    reference_window_.col(j) = to_linear_state<double>(point.state, 1.0);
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
  fm::InputVector held = previous_input(request);
  held(fm::input::hp) = 0.0;
  command.input = held;
  command.mode = fr::CommandMode::run;
}

fm::InputVector LmpcController::previous_input(const fr::ControlRequest& request) const noexcept {
  fm::InputVector previous = fm::InputVector::Zero();
  if (request.previous_command == nullptr || !request.previous_command->input.allFinite())
    return previous;
  const fm::InputVector& u = request.previous_command->input;
  previous(fm::input::delta_t) = std::clamp(
      u(fm::input::delta_t), -bounds_.max_tractor_steering_rad, bounds_.max_tractor_steering_rad);
  previous(fm::input::delta_i) = std::clamp(
      u(fm::input::delta_i), -bounds_.max_trailer_steering_rad, bounds_.max_trailer_steering_rad);
  previous(fm::input::hp) =
      std::clamp(u(fm::input::hp), bounds_.min_hydrostat_pct, bounds_.max_hydrostat_pct);
  return previous;
}

LmpcQp* LmpcController::qp_for_speed(double w_mps) const noexcept {
  if (bank_.size() == 1) return bank_.front().get();
  const double steps =
      std::log(std::max(w_mps, bank_speeds_mps_.front()) / bank_speeds_mps_.front()) /
      std::log(kBankSpeedRatio);
  const auto index = std::min(static_cast<std::size_t>(std::lround(steps)), bank_.size() - 1);
  return bank_[index].get();
}

Traction LmpcController::traction_of(const fr::Estimate& estimate) const noexcept {
  Traction traction;
  if (settings_.use_traction_estimates && estimate.traction_estimated) {
    const fm::ParameterVector& p = estimate.parameters;
    traction.mu = std::clamp(p(fm::param::mu), kMinTraction, 1.0);
    traction.kappa = std::clamp(p(fm::param::kappa), kMinSideTraction, 1.0);
    traction.eta = std::clamp(p(fm::param::eta), kMinSideTraction, 1.0);
  }
  return traction;
}

bool LmpcController::solve_in_heading_frame(const fm::StateVector& x, const VirtualInput& realised,
                                            const VirtualInput& commanded,
                                            const VirtualInput& drift,
                                            const TractorBoundInputs& bounds,
                                            VirtualInput& u_z) noexcept {
  // The across-track virtual input is w^2 tan(kappa delta) / L: one change of steering angle
  // moves it by kappa w^2 / L, so the weight that prices that change is the one scheduled for
  // the speed w sqrt(kappa) (on ground at kappa 0.5 the same virtual change is twice the angle).
  qp_ = qp_for_speed(bounds.ground_speed_mps * std::sqrt(bounds.traction.kappa));
  const double c = std::cos(x(fm::state::psit));
  const double s = std::sin(x(fm::state::psit));
  LinearState state = to_linear_state<double>(x, bounds.traction.mu);
  tractor_into_frame(state, c, s);
  VirtualInput a = realised;
  VirtualInput previous = commanded;
  into_frame(a(0), a(1), c, s);
  into_frame(previous(0), previous(1), c, s);
  VirtualInput d = drift;
  into_frame(d(0), d(1), c, s);
  for (int j = 0; j <= qp_->horizon(); ++j) {
    LinearState r = reference_window_.col(j);
    tractor_into_frame(r, c, s);
    qp_->set_reference(j, r);
  }
  set_tractor_input_bounds(*qp_, bounds, settings_.actuators, bounds_, vehicle_, period_s_);
  last_report_ = qp_->solve(state, a, previous, d);
  if (!last_report_.solution_usable) {
    // Only a speed bound can make the QP infeasible (the input bounds always admit du = 0):
    // an estimate far above v_max. The actuators' bounds are the ones that must hold.
    qp_->enforce_speed_bounds(false);
    last_report_ = qp_->solve(state, a, previous, d);
    qp_->enforce_speed_bounds(true);
    ++speed_bounds_dropped_;
  }
  if (!last_report_.solution_usable) return false;
  u_z = qp_->first_input();
  // Back to the world frame (the inverse rotation).
  into_frame(u_z(0), u_z(1), c, -s);
  return true;
}

ActuatorInput LmpcController::map_to_actuators(const VirtualInput& u_z, const fm::StateVector& x,
                                               double beta_rad, const Traction& traction,
                                               const fm::InputVector& previous,
                                               bool hold_steering) noexcept {
  const Eigen::Vector2d held(previous(fm::input::delta_t), previous(fm::input::delta_i));
  const double min_speed =
      hold_steering ? std::numeric_limits<double>::infinity() : settings_.min_steering_speed_mps;
  ActuatorInput actuator =
      to_actuator_input(u_z, x, beta_rad, traction, vehicle_, bounds_, min_speed, held);
  if (settings_.trailer_steering == TrailerSteering::wheel_heading && !actuator.steering_held) {
    const double wanted_delta_i_rad =
        wheel_heading_trailer_steering(u_z, x, beta_rad, actuator.input(fm::input::delta_t),
                                       previous(fm::input::delta_i), traction, vehicle_, period_s_);
    const double imax = bounds_.max_trailer_steering_rad;
    actuator.input(fm::input::delta_i) = std::clamp(wanted_delta_i_rad, -imax, imax);
    actuator.clamped_delta_i = actuator.input(fm::input::delta_i) != wanted_delta_i_rad;
  }
  // No command moves further in a period than its actuator can (the QP's stage-0 bounds already
  // keep the tractor's; this also holds the trailer's and guards against rounding).
  const ActuatorModels& a = settings_.actuators;
  fm::InputVector& u = actuator.input;
  bool limited = limit_step(u(fm::input::delta_t), previous(fm::input::delta_t),
                            a.tractor_steering.rate_limit * period_s_);
  limited |= limit_step(u(fm::input::delta_i), previous(fm::input::delta_i),
                        a.trailer_steering.rate_limit * period_s_);
  limited |=
      limit_step(u(fm::input::hp), previous(fm::input::hp), a.hydrostat.rate_limit * period_s_);
  rate_limited_ += limited ? 1 : 0;
  return actuator;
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

  const Traction traction = traction_of(estimate);
  const double beta_rad = estimate.parameters(fm::param::beta);
  const fm::InputVector previous = previous_input(request);
  // Where the actuators are (they lag their commands): the prediction starts there.
  const fm::InputVector& actual = observer_.update(request.previous_command, request.measurement);
  // Estimators built on eq. (1) let the trailer's states drift from the physical hitch while
  // the trailer steers (eq. (1) has no joint-rate term; docs/sim.md); a controller fed by them
  // feeds that drift back. The hitch geometry with the measured beta does not drift.
  const fm::StateVector x =
      settings_.trailer_pose == TrailerPose::hitch_geometry
          ? with_trailer_from_hitch(estimate.state, beta_rad, actual(fm::input::delta_i), vehicle_)
          : estimate.state;
  const double w = traction.mu * x(fm::state::v);
  travelled_m_ += std::abs(w) * period_s_;

  TractorBoundInputs bounds;
  // At a crawl the bounds scale with w^2; the floor keeps the QP's ranges non-degenerate (the
  // steering is held there anyway).
  bounds.ground_speed_mps = std::max(std::abs(w), settings_.min_steering_speed_mps);
  bounds.reference_speed_mps =
      std::hypot(reference_window_(z::vxt, 0), reference_window_(z::vyt, 0));
  bounds.previous_steering_rad = previous(fm::input::delta_t);
  bounds.previous_hydrostat_pct = previous(fm::input::hp);
  bounds.traction = traction;
  const LinearState z_now = to_linear_state<double>(x, traction.mu);
  const VirtualInput& drift = drift_.update(z_now);
  const VirtualInput realised = virtual_input(x, actual, beta_rad, traction, vehicle_);
  VirtualInput u_z;
  if (!solve_in_heading_frame(x, realised, virtual_input(x, previous, beta_rad, traction, vehicle_),
                              drift, bounds, u_z)) {
    write_hold(request, command);
    return fr::TickStatus::failed("lmpc: QP solution not usable");
  }
  const bool hold = travelled_m_ < settings_.start_hold_distance_m;
  const ActuatorInput actuator = map_to_actuators(u_z, x, beta_rad, traction, previous, hold);
  if (!actuator.input.allFinite()) {
    write_hold(request, command);
    return fr::TickStatus::failed("lmpc: non-finite actuator input");
  }
  clamped_delta_t_ += actuator.clamped_delta_t ? 1 : 0;
  clamped_delta_i_ += actuator.clamped_delta_i ? 1 : 0;
  clamped_hp_ += actuator.clamped_hp ? 1 : 0;
  steering_held_ticks_ += actuator.steering_held ? 1 : 0;
  drift_.remember(z_now, realised, virtual_input(x, actuator.input, beta_rad, traction, vehicle_),
                  x(fm::state::psit));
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
  return {"qp_iterations",       "kkt_residual",    "qp_status",
          "clamped_delta_t",     "clamped_delta_i", "clamped_hp",
          "steering_held_ticks", "rate_limited",    "speed_bounds_dropped"};
}

void LmpcController::diagnostics(std::span<double> values) const noexcept {
  const double row[] = {
      static_cast<double>(last_report_.iterations), last_report_.kkt_residual,
      static_cast<double>(last_report_.status),     static_cast<double>(clamped_delta_t_),
      static_cast<double>(clamped_delta_i_),        static_cast<double>(clamped_hp_),
      static_cast<double>(steering_held_ticks_),    static_cast<double>(rate_limited_),
      static_cast<double>(speed_bounds_dropped_)};
  for (std::size_t i = 0; i < values.size() && i < std::size(row); ++i) values[i] = row[i];
}

}  // namespace furrow::lmpc
