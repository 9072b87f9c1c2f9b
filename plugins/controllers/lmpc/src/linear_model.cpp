#include "furrow/lmpc/linear_model.hpp"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace furrow::lmpc {

namespace {
/// (position, velocity, input) index triples of the four axes.
constexpr int kAxes[4][3] = {
    {z::xt, z::vxt, 0}, {z::yt, z::vyt, 1}, {z::xi, z::vxi, 2}, {z::yi, z::vyi, 3}};
}  // namespace

ContinuousLinearModel continuous_linear_model(double tau_s) {
  ContinuousLinearModel m;
  for (const auto& axis : kAxes) {
    m.A(axis[0], axis[1]) = 1.0;
    m.A(axis[1], axis[1]) = -1.0 / tau_s;
    m.B(axis[1], axis[2]) = 1.0;
  }
  m.C(0, z::xt) = 1.0;
  m.C(1, z::yt) = 1.0;
  m.C(2, z::xi) = 1.0;
  m.C(3, z::yi) = 1.0;
  return m;
}

DiscreteLinearModel discretise_exactly(double tau_s, double period_s) {
  // expm1 keeps 1 - e accurate when h << tau.
  const double one_minus_e = -std::expm1(-period_s / tau_s);
  const double e = 1.0 - one_minus_e;
  DiscreteLinearModel d;
  for (const auto& axis : kAxes) {
    d.A(axis[0], axis[0]) = 1.0;
    d.A(axis[0], axis[1]) = tau_s * one_minus_e;
    d.A(axis[1], axis[1]) = e;
    d.B(axis[0], axis[2]) = tau_s * period_s - tau_s * tau_s * one_minus_e;
    d.B(axis[1], axis[2]) = tau_s * one_minus_e;
  }
  return d;
}

LaggedAxisModel discretise_lagged_axis(double tau_s, double lag_s, double period_s) {
  LaggedAxisModel m;
  if (lag_s <= 0.0) {
    // a = c: p and s integrate c itself; a only records it.
    const DiscreteLinearModel plain = discretise_exactly(tau_s, period_s);
    m.A(0, 0) = plain.A(z::xt, z::xt);
    m.A(0, 1) = plain.A(z::xt, z::vxt);
    m.A(1, 1) = plain.A(z::vxt, z::vxt);
    m.B << plain.B(z::xt, 0), plain.B(z::vxt, 0), 1.0;
    return m;
  }
  // exp([F G; 0 0] h) = [A_d B_d; 0 1] for the continuous (F, G).
  Eigen::Matrix4d augmented = Eigen::Matrix4d::Zero();
  augmented(0, 1) = 1.0;
  augmented(1, 1) = -1.0 / tau_s;
  augmented(1, 2) = 1.0;
  augmented(2, 2) = -1.0 / lag_s;
  augmented(2, 3) = 1.0 / lag_s;
  const Eigen::Matrix4d flow = (augmented * period_s).exp();
  m.A = flow.topLeftCorner<3, 3>();
  m.B = flow.topRightCorner<3, 1>();
  return m;
}

}  // namespace furrow::lmpc
