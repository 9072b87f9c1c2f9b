#include "furrow/nmpc/nmpc_problem.hpp"

#include <algorithm>
#include <cmath>

#include "furrow/model/hitch_geometry.hpp"

namespace furrow::nmpc {

namespace {

ocp::LeastSquaresCost make_stage_cost(const NmpcSettings& s) {
  // Residual (x - x_ref, delta u, u - u_ref); the augmented state carries the command u.
  constexpr int nx = model::kStateSize;
  constexpr int nu = model::kInputSize;
  constexpr int nr = nx + 2 * nu;
  Eigen::MatrixXd state_map = Eigen::MatrixXd::Zero(nr, kAugmentedStateSize);
  state_map.topLeftCorner(nx, nx).setIdentity();
  state_map.bottomRightCorner(nu, nu).setIdentity();
  Eigen::MatrixXd input_map = Eigen::MatrixXd::Zero(nr, nu);
  input_map.middleRows(nx, nu).setIdentity();
  Eigen::VectorXd weights(nr);
  for (int i = 0; i < nx; ++i) weights(i) = s.state_weight[i];
  for (int i = 0; i < nu; ++i) weights(nx + i) = s.input_rate_weight[i];
  for (int i = 0; i < nu; ++i) weights(nx + nu + i) = s.input_weight[i];
  return ocp::LeastSquaresCost(std::move(state_map), std::move(input_map),
                               weights.asDiagonal().toDenseMatrix());
}

ocp::LeastSquaresCost make_terminal_cost(const NmpcSettings& s) {
  constexpr int nx = model::kStateSize;
  Eigen::MatrixXd state_map = Eigen::MatrixXd::Zero(nx, kAugmentedStateSize);
  state_map.leftCols(nx).setIdentity();
  Eigen::VectorXd weights(nx);
  for (int i = 0; i < nx; ++i) weights(i) = s.terminal_weight[i];
  return ocp::LeastSquaresCost(std::move(state_map), Eigen::MatrixXd::Zero(nx, 0),
                               weights.asDiagonal().toDenseMatrix());
}

ocp::LaggedVehicleKinematics lagged_kinematics(const NmpcSettings& s,
                                               const model::VehicleConstants& vehicle) {
  ocp::LaggedVehicleKinematics kinematics;
  kinematics.vehicle = ocp::VehicleKinematics{vehicle, s.articulation};
  for (int i = 0; i < model::kInputSize; ++i) {
    kinematics.time_constant_s[i] = s.actuators[i].time_constant_s;
  }
  return kinematics;
}

double wrapped(double angle_rad) {
  return std::atan2(std::sin(angle_rad), std::cos(angle_rad));
}

}  // namespace

NmpcProblem::NmpcProblem(const NmpcSettings& settings, const model::VehicleConstants& vehicle)
    : vehicle_(vehicle),
      settings_(settings),
      interval_s_(settings.interval_s()),
      integrator_(lagged_kinematics(settings, vehicle), settings.interval_s(),
                  settings.integrator_steps),
      dynamics_(integrator_),
      ocp_(dynamics_, settings.intervals, make_stage_cost(settings), make_terminal_cost(settings),
           ocp::InitialState::fixed) {
  constexpr int nx = model::kStateSize;
  for (int k = 1; k <= ocp_.horizon(); ++k) {
    ocp_.x_lower[k].tail<3>() << -settings.tractor_steer_max_rad, -settings.trailer_steer_max_rad,
        settings.hydrostat_min_pct;
    ocp_.x_upper[k].tail<3>() << settings.tractor_steer_max_rad, settings.trailer_steer_max_rad,
        settings.hydrostat_max_pct;
  }
  // The actuators' rate limits: a box on each stage's input change.
  for (int k = 0; k < ocp_.horizon(); ++k) {
    ocp_.u_upper[k] = input_step_bound();
    ocp_.u_lower[k] = -input_step_bound();
  }
  for (auto& reference : ocp_.stage_reference) reference.setZero();
  ocp_.terminal_reference.setZero();
  ocp_.parameters = model::full_traction(0.0);
  static_assert(nx + 2 * model::kInputSize == kAugmentedStateSize);
}

AugmentedState NmpcProblem::initial_state(const model::StateVector& x,
                                          const model::ParameterVector& p,
                                          const model::InputVector& actuators,
                                          const model::InputVector& last_command) const noexcept {
  AugmentedState z;
  z << x, actuators, last_command;
  if (settings_.trailer_from_hitch) {
    z.segment<2>(model::state::xi) =
        model::trailer_wheel_m(x(model::state::xt), x(model::state::yt), x(model::state::psit),
                               p(model::param::beta), actuators(model::input::delta_i), vehicle_);
  }
  // The link's yaw from the measured hitch angle: psi^L = psi^t - beta.
  if (settings_.articulation == ocp::ArticulationSource::link_yaw) {
    z(model::state::psii) = x(model::state::psit) - p(model::param::beta);
  }
  return z;
}

Eigen::Vector3d NmpcProblem::input_step_bound() const noexcept {
  Eigen::Vector3d bound;
  for (int i = 0; i < model::kInputSize; ++i) {
    bound(i) = settings_.actuators[i].rate_limit_per_s * interval_s_;
  }
  return bound;
}

void NmpcProblem::set_reference(const reference::Reference& reference, double time_s) noexcept {
  const int n = ocp_.horizon();
  for (int k = 0; k < n; ++k) {
    const reference::ReferencePoint point = reference.at(time_s + k * interval_s_);
    Eigen::VectorXd& r = ocp_.stage_reference[k];
    r.head<model::kStateSize>() = point.state;
    r.segment<model::kInputSize>(model::kStateSize).setZero();
    r.tail<model::kInputSize>() << 0.0, 0.0,
        point.state(model::state::v) / vehicle_.hydrostat_gain_mps_per_pct;
  }
  ocp_.terminal_reference = reference.at(time_s + n * interval_s_).state;
}

void NmpcProblem::set_parameters(const model::ParameterVector& parameters) noexcept {
  ocp_.parameters = parameters;
}

model::InputVector NmpcProblem::clamp_input(const model::InputVector& u) const noexcept {
  model::InputVector clamped;
  clamped(model::input::delta_t) = std::clamp(
      u(model::input::delta_t), -settings_.tractor_steer_max_rad, settings_.tractor_steer_max_rad);
  clamped(model::input::delta_i) = std::clamp(
      u(model::input::delta_i), -settings_.trailer_steer_max_rad, settings_.trailer_steer_max_rad);
  clamped(model::input::hp) =
      std::clamp(u(model::input::hp), settings_.hydrostat_min_pct, settings_.hydrostat_max_pct);
  return clamped;
}

void NmpcProblem::feedforward_guess(const reference::Reference& reference, double time_s,
                                    const AugmentedState& z0,
                                    ocp::ShootingTrajectory& guess) noexcept {
  const int n = ocp_.horizon();
  model::InputVector previous = z0.tail<model::kInputSize>();
  guess.x[0] = z0;
  for (int k = 0; k < n; ++k) {
    const reference::ReferencePoint here = reference.at(time_s + k * interval_s_);
    const reference::ReferencePoint next = reference.at(time_s + (k + 1) * interval_s_);
    const double speed_mps = here.state(model::state::v);
    const double yaw_rate_rad_s =
        wrapped(next.state(model::state::psit) - here.state(model::state::psit)) / interval_s_;
    model::InputVector u;
    u(model::input::delta_t) =
        speed_mps > 0.05 ? std::atan(vehicle_.tractor_wheelbase_m * yaw_rate_rad_s / speed_mps)
                         : 0.0;
    u(model::input::delta_i) = 0.0;
    u(model::input::hp) = speed_mps / vehicle_.hydrostat_gain_mps_per_pct;
    u = clamp_input(u);
    guess.u[k] = (u - previous).cwiseMax(-input_step_bound()).cwiseMin(input_step_bound());
    previous += guess.u[k];
    dynamics_.simulate(guess.x[k], guess.u[k], ocp_.parameters, guess.x[k + 1]);
  }
}

}  // namespace furrow::nmpc
