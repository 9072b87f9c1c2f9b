// The filter's discrete map: RK4 of eq. (1) converges at fourth order, and the augmented map's
// AutoDiff Jacobian (states and traction) matches central finite differences.

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/ekf/discrete_model.hpp"

namespace furrow::ekf {
namespace {

struct Case {
  AugmentedVector z;
  model::InputVector u;
  double beta_rad = 0.12;
};

Case turning_case() {
  Case c;
  c.z << 3.0, -2.0, 0.7, 0.9, -3.4, 0.4, 1.1, 0.9, 0.8, 0.7;
  c.u << 0.3, -0.15, 70.0;
  return c;
}

model::StateVector flow(PeriodIntegrator& integrator, const Case& c) {
  const model::ParameterVector p(c.z(augmented::mu), c.z(augmented::kappa), c.z(augmented::eta),
                                 c.beta_rad);
  model::StateVector next;
  integrator.simulate(c.z.head<model::kStateSize>(), c.u, p, next);
  return next;
}

TEST(EkfDiscreteModel, Rk4ErrorShrinksAtFourthOrderWithTheSubsteps) {
  const Case c = turning_case();
  const model::VehicleConstants vehicle;
  PeriodIntegrator reference_integrator = make_period_integrator(vehicle, 2.0, 4096);
  PeriodIntegrator coarse_integrator = make_period_integrator(vehicle, 2.0, 4);
  PeriodIntegrator fine_integrator = make_period_integrator(vehicle, 2.0, 8);
  const model::StateVector reference = flow(reference_integrator, c);
  const double coarse = (flow(coarse_integrator, c) - reference).norm();
  const double fine = (flow(fine_integrator, c) - reference).norm();
  // Halving the step divides the error by 2^4 = 16 for a smooth right-hand side; allow 12-20.
  EXPECT_GT(coarse / fine, 12.0);
  EXPECT_LT(coarse / fine, 20.0);
}

TEST(EkfDiscreteModel, AugmentedJacobianMatchesCentralFiniteDifferences) {
  const Case c = turning_case();
  PeriodIntegrator integrator = make_period_integrator(model::VehicleConstants{}, 0.2, 2);
  AugmentedVector next;
  AugmentedMatrix jacobian;
  integrate_augmented_with_jacobian(integrator, c.z, c.u, c.beta_rad, next, jacobian);
  EXPECT_LT((next.head<model::kStateSize>() - flow(integrator, c)).norm(), 1e-14);
  EXPECT_EQ(next.tail<kTractionSize>(), c.z.tail<kTractionSize>());

  const double h = 1e-6;
  for (int j = 0; j < kAugmentedSize; ++j) {
    Case plus = c;
    Case minus = c;
    plus.z(j) += h;
    minus.z(j) -= h;
    const model::StateVector column =
        (flow(integrator, plus) - flow(integrator, minus)) / (2.0 * h);
    // Central differences: truncation O(h^2) ~ 1e-12, rounding ~ 1e-16 / 1e-6 = 1e-10.
    EXPECT_LT((column - jacobian.col(j).head<model::kStateSize>()).norm(), 1e-8) << "column " << j;
  }
  const auto state_rows = jacobian.topRows<model::kStateSize>();
  const auto traction_rows = jacobian.bottomRows<kTractionSize>();
  // The traction moves the vehicle: a Jacobian that dropped its columns would fail above.
  EXPECT_GT(state_rows.rightCols<kTractionSize>().norm(), 1e-3);
  // Positions enter only additively: the map's position block is the identity.
  EXPECT_DOUBLE_EQ(jacobian(model::state::xt, model::state::xt), 1.0);
  EXPECT_DOUBLE_EQ(jacobian(model::state::xt, model::state::xi), 0.0);
  // The traction is a random walk: its rows are the identity.
  EXPECT_TRUE(traction_rows.rightCols<kTractionSize>().isIdentity(0.0));
  EXPECT_EQ(traction_rows.leftCols<model::kStateSize>().norm(), 0.0);
}

}  // namespace
}  // namespace furrow::ekf
