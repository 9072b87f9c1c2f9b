#pragma once
// The ISL's virtual linear model (paper eqs. 17-18): four decoupled axes, each a position
// driven by a first-order lagged velocity,
//   z1' = z3, z3' = -z3/tau + u_z1;  z2' = z4, z4' = -z4/tau + u_z2;  (tractor, x and y)
//   z5' = z7, z7' = -z7/tau + u_z3;  z6' = z8, z8' = -z8/tau + u_z4;  (trailer, x and y)
// with outputs y_z = (z1, z2, z5, z6).

#include <Eigen/Core>

namespace furrow::lmpc {

inline constexpr int kLinearStateSize = 8;
inline constexpr int kVirtualInputSize = 4;
inline constexpr int kLinearOutputSize = 4;

using LinearState = Eigen::Matrix<double, kLinearStateSize, 1>;
using VirtualInput = Eigen::Matrix<double, kVirtualInputSize, 1>;
using LinearStateMatrix = Eigen::Matrix<double, kLinearStateSize, kLinearStateSize>;
using LinearInputMatrix = Eigen::Matrix<double, kLinearStateSize, kVirtualInputSize>;
using LinearOutputMatrix = Eigen::Matrix<double, kLinearOutputSize, kLinearStateSize>;

/// z = (x^t, y^t, w cos psi^t, w sin psi^t, x^i, y^i, w cos psi^i, w sin psi^i), w = mu v.
namespace z {
enum Index : int { xt = 0, yt, vxt, vyt, xi, yi, vxi, vyi };
}

struct ContinuousLinearModel {
  LinearStateMatrix A = LinearStateMatrix::Zero();
  LinearInputMatrix B = LinearInputMatrix::Zero();
  LinearOutputMatrix C = LinearOutputMatrix::Zero();
};

struct DiscreteLinearModel {
  LinearStateMatrix A = LinearStateMatrix::Zero();
  LinearInputMatrix B = LinearInputMatrix::Zero();
};

/// A, B, C of the continuous model for the speed time constant `tau_s` > 0.
ContinuousLinearModel continuous_linear_model(double tau_s);

/// Zero-order-hold discretisation at `period_s`, in closed form per axis:
///   A_d = [1, tau (1 - e); 0, e],  B_d = [tau h - tau^2 (1 - e); tau (1 - e)],  e = exp(-h/tau).
DiscreteLinearModel discretise_exactly(double tau_s, double period_s);

/// One axis of the linear model with its actuator's lag: position p, velocity s and the virtual
/// input a the actuator realises, driven by the commanded virtual input c held over a period:
///   p' = s,  s' = -s/tau + a,  a' = (c - a) / T.
/// With T = 0 the actuator realises the command at once (a = c): the axis of discretise_exactly.
struct LaggedAxisModel {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();  ///< On (p, s, a).
  Eigen::Vector3d B = Eigen::Vector3d::Zero();  ///< On c.
};

/// Exact zero-order-hold discretisation (matrix exponential) of the lagged axis; tau_s > 0,
/// lag_s >= 0, period_s > 0.
LaggedAxisModel discretise_lagged_axis(double tau_s, double lag_s, double period_s);

}  // namespace furrow::lmpc
