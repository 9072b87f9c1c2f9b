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

}  // namespace furrow::lmpc
