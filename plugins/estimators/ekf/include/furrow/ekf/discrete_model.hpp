#pragma once
// One control period of the paper's model, eq. (1), integrated with classic RK4 under a
// zero-order-hold input, and the Jacobian of that discrete map from forward-mode AutoDiff, both
// by core/ocp's Rk4Integrator. The filter's prediction and the tests' synthetic truth use it. The
// filter's augmented state appends the traction (mu, kappa, eta) as random-walk states: constant
// over a period, so the augmented map is F(x, mu, kappa, eta) with the traction carried through.

#include <Eigen/Core>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"

namespace furrow::ekf {

using StateMatrix = Eigen::Matrix<double, model::kStateSize, model::kStateSize>;

/// z = (x^t, y^t, psi^t, x^i, y^i, psi^i, v, mu, kappa, eta): the filter's augmented state.
inline constexpr int kTractionSize = 3;
inline constexpr int kAugmentedSize = model::kStateSize + kTractionSize;
namespace augmented {
enum Index : int { mu = model::kStateSize, kappa, eta };
}
using AugmentedVector = Eigen::Matrix<double, kAugmentedSize, 1>;
using AugmentedMatrix = Eigen::Matrix<double, kAugmentedSize, kAugmentedSize>;

/// One control period of eq. (1) by RK4 with its AutoDiff sensitivities: core/ocp's integrator,
/// the one NMPC and NMHE shoot with, on the model's right-hand side with beta a parameter.
using PeriodIntegrator = ocp::Rk4Integrator<ocp::VehicleKinematics>;

/// `substeps` RK4 steps per `period_s`, with the traction's sensitivities; throws
/// std::invalid_argument for a period <= 0 or fewer than one step.
inline PeriodIntegrator make_period_integrator(const model::VehicleConstants& vehicle,
                                               double period_s, int substeps) {
  return PeriodIntegrator(ocp::VehicleKinematics{vehicle, ocp::ArticulationSource::parameter},
                          period_s, substeps, ocp::ParameterSensitivity::compute);
}

/// The augmented map z_{k+1} = (F(x_k, u, (mu, kappa, eta, beta)), mu, kappa, eta) and its
/// Jacobian d z_{k+1} / d z_k (the traction rows are the identity) in one AutoDiff pass, beta
/// held; allocation-free.
inline void integrate_augmented_with_jacobian(PeriodIntegrator& integrator,
                                              const AugmentedVector& z, const model::InputVector& u,
                                              double beta_rad, AugmentedVector& z_next,
                                              AugmentedMatrix& jacobian) noexcept {
  model::ParameterVector p;
  p(model::param::mu) = z(augmented::mu);
  p(model::param::kappa) = z(augmented::kappa);
  p(model::param::eta) = z(augmented::eta);
  p(model::param::beta) = beta_rad;
  model::StateVector x_next;
  StateMatrix state_jacobian;
  Eigen::Matrix<double, model::kStateSize, model::kInputSize> input_jacobian;
  Eigen::Matrix<double, model::kStateSize, model::kParameterSize> parameter_jacobian;
  integrator.linearize(z.head<model::kStateSize>(), u, p, x_next, state_jacobian, input_jacobian,
                       parameter_jacobian);
  z_next.head<model::kStateSize>() = x_next;
  z_next.tail<kTractionSize>() = z.tail<kTractionSize>();
  jacobian.topLeftCorner<model::kStateSize, model::kStateSize>() = state_jacobian;
  // (mu, kappa, eta) lead the model's parameters in the augmented state's order.
  static_assert(model::param::mu == 0 && model::param::kappa == 1 && model::param::eta == 2);
  jacobian.topRightCorner<model::kStateSize, kTractionSize>() =
      parameter_jacobian.leftCols<kTractionSize>();
  jacobian.bottomRows<kTractionSize>().setZero();
  jacobian.bottomRightCorner<kTractionSize, kTractionSize>().setIdentity();
}

}  // namespace furrow::ekf
