#pragma once
// The ISL-LMPC controller (paper Sec. IV): estimate -> z = T_x(x) -> LMPC QP on the exact
// discretisation of the linear model -> u_z -> inverse input transform -> clamped command.

#include <array>
#include <memory>
#include <optional>

#include "furrow/lmpc/input_transform.hpp"
#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/lmpc_qp.hpp"
#include "furrow/lmpc/lmpc_settings.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::lmpc {

class LmpcController final : public runtime::Controller {
 public:
  static runtime::ParameterSchema schema() { return lmpc_schema(); }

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

 private:
  void fill_reference(const reference::Reference& reference, double time_s) noexcept;
  void write_hold(const runtime::ControlRequest& request, runtime::Command& command) const noexcept;

  LmpcSettings settings_;
  model::VehicleConstants vehicle_;
  ActuatorBounds bounds_;
  double period_s_ = 0.2;
  const reference::Reference* context_reference_ = nullptr;
  std::unique_ptr<LmpcQp> qp_;

  double prepared_time_s_ = 0.0;
  bool prepared_ = false;
  VirtualInput last_virtual_input_ = VirtualInput::Zero();
  bool last_steering_held_ = false;

  ocp::QpSolveReport last_report_{};
  std::uint64_t clamped_delta_t_ = 0;
  std::uint64_t clamped_delta_i_ = 0;
  std::uint64_t clamped_hp_ = 0;
  std::uint64_t steering_held_ticks_ = 0;
};

}  // namespace furrow::lmpc
