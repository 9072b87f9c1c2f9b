#pragma once
// The drift d of the LMPC's positions: what the linear model misses as a constant velocity error
// (p' = s + d). On ground where the steering bites less than the model says (kappa < 1) and the
// estimator does not learn it, the tractor runs wide of every curve by a steady 20 cm; with d in
// the prediction the QP aims off by what it sees, as an integral action would.
// Each tick the observer predicts this tick's positions from the last tick's state, the virtual
// input its actuators realised, the command it wrote and d (the model of lmpc_qp.hpp), and moves
// d by `gain` of the position residual per period. The tractor's axes are predicted in the last
// tick's heading frame (where each has its actuator's lag), as the QP does.

#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/lmpc_qp.hpp"

namespace furrow::lmpc {

class DriftObserver {
 public:
  void configure(const AxisModels& axes, double gain, double period_s) noexcept;
  void reset() noexcept;

  /// d (world frame, per axis x^t, y^t, x^i, y^i) after seeing this tick's z.
  const VirtualInput& update(const LinearState& state) noexcept;
  /// This tick's z, realised virtual input and written command (all world frame) and the
  /// tractor's yaw: what the next update predicts from.
  void remember(const LinearState& state, const VirtualInput& realised,
                const VirtualInput& commanded, double tractor_yaw_rad) noexcept;
  const VirtualInput& drift() const noexcept { return drift_; }

 private:
  AxisModels axes_{};
  double gain_ = 0.0;
  double period_s_ = 0.2;
  bool remembered_ = false;
  LinearState state_ = LinearState::Zero();
  VirtualInput realised_ = VirtualInput::Zero();
  VirtualInput commanded_ = VirtualInput::Zero();
  double yaw_rad_ = 0.0;
  VirtualInput drift_ = VirtualInput::Zero();
};

}  // namespace furrow::lmpc
