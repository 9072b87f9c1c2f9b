#include "furrow/lmpc/drift_observer.hpp"

#include <cmath>

namespace furrow::lmpc {

namespace {
/// (position, velocity) of each axis in z.
constexpr int kAxes[kVirtualInputSize][2] = {
    {z::xt, z::vxt}, {z::yt, z::vyt}, {z::xi, z::vxi}, {z::yi, z::vyi}};

/// Rotates the pair (x, y) by -angle (cos c, sin s): into the frame at that yaw.
void rotate(double& x, double& y, double c, double s) noexcept {
  const double along = c * x + s * y;
  y = -s * x + c * y;
  x = along;
}
}  // namespace

void DriftObserver::configure(const AxisModels& axes, double gain, double period_s) noexcept {
  axes_ = axes;
  gain_ = gain;
  period_s_ = period_s;
  reset();
}

void DriftObserver::reset() noexcept {
  remembered_ = false;
  drift_.setZero();
}

const VirtualInput& DriftObserver::update(const LinearState& state) noexcept {
  if (!remembered_ || gain_ <= 0.0) return drift_;
  const double c = std::cos(yaw_rad_);
  const double s = std::sin(yaw_rad_);
  LinearState z = state_;
  VirtualInput a = realised_, u = commanded_, d = drift_;
  rotate(z(z::xt), z(z::yt), c, s);
  rotate(z(z::vxt), z(z::vyt), c, s);
  rotate(a(0), a(1), c, s);
  rotate(u(0), u(1), c, s);
  rotate(d(0), d(1), c, s);
  VirtualInput predicted;
  for (int j = 0; j < kVirtualInputSize; ++j) {
    const Eigen::Vector3d axis(z(kAxes[j][0]), z(kAxes[j][1]), a(j));
    predicted(j) = axes_[j].A.row(0).dot(axis) + axes_[j].B(0) * u(j) + period_s_ * d(j);
  }
  rotate(predicted(0), predicted(1), c, -s);  // Back to the world frame.
  for (int j = 0; j < kVirtualInputSize; ++j) {
    const double residual_m = state(kAxes[j][0]) - predicted(j);
    if (std::isfinite(residual_m)) drift_(j) += gain_ * residual_m / period_s_;
  }
  return drift_;
}

void DriftObserver::remember(const LinearState& state, const VirtualInput& realised,
                             const VirtualInput& commanded, double tractor_yaw_rad) noexcept {
  state_ = state;
  realised_ = realised;
  commanded_ = commanded;
  yaw_rad_ = tractor_yaw_rad;
  remembered_ = true;
}

}  // namespace furrow::lmpc
