#pragma once
// One control period of the paper's model, eq. (1), integrated with classic RK4 under a
// zero-order-hold input, and the Jacobian of that discrete map from forward-mode AutoDiff.
// The filter's prediction and the tests' synthetic truth both use this map. The filter's
// augmented state appends the traction (mu, kappa, eta) as random-walk states: constant over a
// period, so the augmented map is F(x, mu, kappa, eta) with the traction carried through.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"

namespace furrow::ekf {

using StateMatrix = Eigen::Matrix<double, model::kStateSize, model::kStateSize>;
/// One derivative direction per state: the seed of the Jacobian d x_{k+1} / d x_k.
using StateTangent = Eigen::Matrix<double, model::kStateSize, 1>;
using StateAutoDiff = Eigen::AutoDiffScalar<StateTangent>;

/// z = (x^t, y^t, psi^t, x^i, y^i, psi^i, v, mu, kappa, eta): the filter's augmented state.
inline constexpr int kTractionSize = 3;
inline constexpr int kAugmentedSize = model::kStateSize + kTractionSize;
namespace augmented {
enum Index : int { mu = model::kStateSize, kappa, eta };
}
using AugmentedVector = Eigen::Matrix<double, kAugmentedSize, 1>;
using AugmentedMatrix = Eigen::Matrix<double, kAugmentedSize, kAugmentedSize>;
using AugmentedTangent = Eigen::Matrix<double, kAugmentedSize, 1>;
using AugmentedAutoDiff = Eigen::AutoDiffScalar<AugmentedTangent>;

/// x(t + duration_s) from x(t) with `substeps` equal RK4 steps of f(x, u, p).
template <class Scalar>
model::State<Scalar> integrate_rk4(const model::State<Scalar>& x, const model::Input<Scalar>& u,
                                   const model::Parameters<Scalar>& p,
                                   const model::VehicleConstants& vehicle, double duration_s,
                                   int substeps) {
  const double h = duration_s / substeps;
  model::State<Scalar> state = x;
  for (int step = 0; step < substeps; ++step) {
    const model::State<Scalar> k1 = model::derivative<Scalar>(state, u, p, vehicle);
    const model::State<Scalar> k2 =
        model::derivative<Scalar>(model::State<Scalar>(state + (0.5 * h) * k1), u, p, vehicle);
    const model::State<Scalar> k3 =
        model::derivative<Scalar>(model::State<Scalar>(state + (0.5 * h) * k2), u, p, vehicle);
    const model::State<Scalar> k4 =
        model::derivative<Scalar>(model::State<Scalar>(state + h * k3), u, p, vehicle);
    state += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return state;
}

/// The discrete map and its state Jacobian in one AutoDiff pass; allocation-free.
inline void integrate_rk4_with_jacobian(const model::StateVector& x, const model::InputVector& u,
                                        const model::ParameterVector& p,
                                        const model::VehicleConstants& vehicle, double duration_s,
                                        int substeps, model::StateVector& x_next,
                                        StateMatrix& jacobian) noexcept {
  model::State<StateAutoDiff> x_active;
  for (int i = 0; i < model::kStateSize; ++i) {
    x_active(i) = StateAutoDiff(x(i), model::kStateSize, i);
  }
  const model::Input<StateAutoDiff> u_constant = u.cast<StateAutoDiff>();
  const model::Parameters<StateAutoDiff> p_constant = p.cast<StateAutoDiff>();
  const model::State<StateAutoDiff> next =
      integrate_rk4<StateAutoDiff>(x_active, u_constant, p_constant, vehicle, duration_s, substeps);
  for (int i = 0; i < model::kStateSize; ++i) {
    x_next(i) = next(i).value();
    jacobian.row(i) = next(i).derivatives().transpose();
  }
}

/// The augmented map z_{k+1} = (F(x_k, u, (mu, kappa, eta, beta)), mu, kappa, eta) and its
/// Jacobian d z_{k+1} / d z_k (the traction rows are the identity) in one AutoDiff pass, beta
/// held; allocation-free.
inline void integrate_augmented_with_jacobian(const AugmentedVector& z, const model::InputVector& u,
                                              double beta_rad,
                                              const model::VehicleConstants& vehicle,
                                              double duration_s, int substeps,
                                              AugmentedVector& z_next,
                                              AugmentedMatrix& jacobian) noexcept {
  model::State<AugmentedAutoDiff> x_active;
  for (int i = 0; i < model::kStateSize; ++i) {
    x_active(i) = AugmentedAutoDiff(z(i), kAugmentedSize, i);
  }
  model::Parameters<AugmentedAutoDiff> p_active;
  p_active(model::param::mu) = AugmentedAutoDiff(z(augmented::mu), kAugmentedSize, augmented::mu);
  p_active(model::param::kappa) =
      AugmentedAutoDiff(z(augmented::kappa), kAugmentedSize, augmented::kappa);
  p_active(model::param::eta) =
      AugmentedAutoDiff(z(augmented::eta), kAugmentedSize, augmented::eta);
  p_active(model::param::beta) = AugmentedAutoDiff(beta_rad, AugmentedTangent::Zero());
  const model::Input<AugmentedAutoDiff> u_constant = u.cast<AugmentedAutoDiff>();
  const model::State<AugmentedAutoDiff> next = integrate_rk4<AugmentedAutoDiff>(
      x_active, u_constant, p_active, vehicle, duration_s, substeps);
  for (int i = 0; i < model::kStateSize; ++i) {
    z_next(i) = next(i).value();
    jacobian.row(i) = next(i).derivatives().transpose();
  }
  z_next.tail<kTractionSize>() = z.tail<kTractionSize>();
  jacobian.bottomRows<kTractionSize>().setZero();
  jacobian.bottomRightCorner<kTractionSize, kTractionSize>().setIdentity();
}

}  // namespace furrow::ekf
