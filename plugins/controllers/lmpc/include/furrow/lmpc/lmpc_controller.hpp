#pragma once
// The ISL-LMPC controller (paper Sec. IV): estimate -> z = T_x(x) -> LMPC QP on the exact
// discretisation of the linear model with the actuators' lags, rate limits and ranges -> u_z ->
// inverse input transform -> command within the rate limits and ranges (docs/lmpc.md).

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "furrow/lmpc/actuator_observer.hpp"
#include "furrow/lmpc/drift_observer.hpp"
#include "furrow/lmpc/input_transform.hpp"
#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/lmpc_qp.hpp"
#include "furrow/lmpc/lmpc_settings.hpp"
#include "furrow/lmpc/tractor_input_bounds.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::lmpc {

class LmpcController final : public runtime::Controller {
 public:
  static runtime::ParameterSchema schema() { return lmpc_schema(); }
  /// read_lmpc_settings' issues for the run's period (what configure() refuses).
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context);

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  runtime::Status activate() override;

  /// Reference window for t_{k+1}: z_r at next_time_s + j period, j = 0..N.
  runtime::TickStatus prepare(double next_time_s) noexcept override;
  runtime::TickStatus feedback(const runtime::ControlRequest& request,
                               runtime::Command& command) noexcept override;

  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

  const LmpcSettings& settings() const noexcept { return settings_; }
  int horizon() const noexcept { return qp_ ? qp_->horizon() : 0; }
  const LmpcQp& qp() const noexcept { return *qp_; }
  /// u_z applied on the last successful tick (before the inverse transform).
  const VirtualInput& last_virtual_input() const noexcept { return last_virtual_input_; }
  bool last_steering_held() const noexcept { return last_steering_held_; }
  /// The actuator positions (delta^t, delta^i, HP) the last tick predicted from.
  const model::InputVector& actuator_positions() const noexcept { return observer_.positions(); }

 private:
  void fill_reference(const reference::Reference& reference, double time_s) noexcept;
  void write_hold(const runtime::ControlRequest& request, runtime::Command& command) const noexcept;
  /// The bank's QP for ground speed `w_mps` (the nearest speed on its geometric grid).
  LmpcQp* qp_for_speed(double w_mps) const noexcept;
  Traction traction_of(const runtime::Estimate& estimate) const noexcept;
  model::InputVector previous_input(const runtime::ControlRequest& request) const noexcept;
  /// Solves in the tractor's heading frame; on success u_z (world frame) in `u_z`.
  bool solve_in_heading_frame(const model::StateVector& x, const VirtualInput& realised,
                              const VirtualInput& commanded, const VirtualInput& drift,
                              const TractorBoundInputs& bounds, VirtualInput& u_z) noexcept;
  /// The inverse map, the trailer's steering and the rate limits: the command to write.
  ActuatorInput map_to_actuators(const VirtualInput& u_z, const model::StateVector& x,
                                 double beta_rad, const Traction& traction,
                                 const model::InputVector& previous, bool hold_steering) noexcept;

  LmpcSettings settings_;
  model::VehicleConstants vehicle_;
  ActuatorBounds bounds_;
  double period_s_ = 0.2;
  const reference::Reference* context_reference_ = nullptr;
  /// One QP per speed of the bank (the across-track weight scheduled on the speed), and the
  /// one in use this tick.
  std::vector<std::unique_ptr<LmpcQp>> bank_;
  std::vector<double> bank_speeds_mps_;
  LmpcQp* qp_ = nullptr;
  ActuatorObserver observer_;
  DriftObserver drift_;
  /// z_r at the window's stages (world frame), 8 x (N + 1).
  Eigen::Matrix<double, kLinearStateSize, Eigen::Dynamic> reference_window_;
  double travelled_m_ = 0.0;  ///< Ground distance since activation, for the start hold.

  double prepared_time_s_ = 0.0;
  bool prepared_ = false;
  VirtualInput last_virtual_input_ = VirtualInput::Zero();
  bool last_steering_held_ = false;

  ocp::QpSolveReport last_report_{};
  std::uint64_t clamped_delta_t_ = 0;
  std::uint64_t clamped_delta_i_ = 0;
  std::uint64_t clamped_hp_ = 0;
  std::uint64_t steering_held_ticks_ = 0;
  std::uint64_t rate_limited_ = 0;
  std::uint64_t speed_bounds_dropped_ = 0;
};

}  // namespace furrow::lmpc
