#pragma once
// Eq. (1) driven through first-order actuator lags, for the NMPC: the state is the vehicle's
// (x^t, y^t, psi^t, x^i, y^i, psi^i, v) followed by the actuator positions a = (delta^t,
// delta^i, HP), the input is the command c, and
//   x' = f(x, a, p)   (VehicleKinematics: eq. 1 in the chosen articulation)
//   a' = (c - a) / T  (each actuator's time constant)
// so that a prediction starts from what the actuators hold and a command moves them as the
// vehicle's actuators do (docs/sim.md, "Actuators"; the rate limit is the QP's bound on dc).

#include <array>

#include "furrow/ocp/vehicle_kinematics.hpp"

namespace furrow::ocp {

struct LaggedVehicleKinematics {
  static constexpr int kVehicleStateSize = model::kStateSize;
  static constexpr int kStateSize = model::kStateSize + model::kInputSize;
  static constexpr int kInputSize = model::kInputSize;
  static constexpr int kParameterSize = model::kParameterSize;
  /// Eq. (1) reads the yaws, the speed and the actuator positions; never the positions.
  static constexpr std::array<bool, kStateSize> kStateEntersRhs = [] {
    std::array<bool, kStateSize> entering{};
    for (int i = 0; i < kVehicleStateSize; ++i) {
      entering[i] = VehicleKinematics::kStateEntersRhs[i];
    }
    for (int i = kVehicleStateSize; i < kStateSize; ++i) entering[i] = true;
    return entering;
  }();

  VehicleKinematics vehicle{};
  std::array<double, kInputSize> time_constant_s{0.3, 0.3, 0.2};

  template <class Scalar>
  Eigen::Matrix<Scalar, kStateSize, 1> operator()(const Eigen::Matrix<Scalar, kStateSize, 1>& x,
                                                  const Eigen::Matrix<Scalar, kInputSize, 1>& c,
                                                  const model::Parameters<Scalar>& p) const {
    const model::State<Scalar> body = x.template head<kVehicleStateSize>();
    const model::Input<Scalar> position = x.template tail<kInputSize>();
    Eigen::Matrix<Scalar, kStateSize, 1> rate;
    rate.template head<kVehicleStateSize>() = vehicle(body, position, p);
    for (int i = 0; i < kInputSize; ++i) {
      rate(kVehicleStateSize + i) = (c(i) - position(i)) / time_constant_s[i];
    }
    return rate;
  }
};

}  // namespace furrow::ocp
