// The filter's discrete map: RK4 of eq. (1) converges at fourth order, and its AutoDiff
// Jacobian matches central finite differences.

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/ekf/discrete_model.hpp"

namespace furrow::ekf {
namespace {

struct Case {
  model::StateVector x;
  model::InputVector u;
  model::ParameterVector p;
};

Case turning_case() {
  Case c;
  c.x << 3.0, -2.0, 0.7, 0.9, -3.4, 0.4, 1.1;
  c.u << 0.3, -0.15, 70.0;
  c.p = model::full_traction(0.12);
  return c;
}

TEST(EkfDiscreteModel, Rk4ErrorShrinksAtFourthOrderWithTheSubsteps) {
  const Case c = turning_case();
  const model::VehicleConstants vehicle;
  const model::StateVector reference = integrate_rk4<double>(c.x, c.u, c.p, vehicle, 2.0, 4096);
  const double coarse = (integrate_rk4<double>(c.x, c.u, c.p, vehicle, 2.0, 4) - reference).norm();
  const double fine = (integrate_rk4<double>(c.x, c.u, c.p, vehicle, 2.0, 8) - reference).norm();
  // Halving the step divides the error by 2^4 = 16 for a smooth right-hand side; allow 12-20.
  EXPECT_GT(coarse / fine, 12.0);
  EXPECT_LT(coarse / fine, 20.0);
}

TEST(EkfDiscreteModel, AutoDiffJacobianMatchesCentralFiniteDifferences) {
  const Case c = turning_case();
  const model::VehicleConstants vehicle;
  model::StateVector next;
  StateMatrix jacobian;
  integrate_rk4_with_jacobian(c.x, c.u, c.p, vehicle, 0.2, 2, next, jacobian);
  EXPECT_LT((next - integrate_rk4<double>(c.x, c.u, c.p, vehicle, 0.2, 2)).norm(), 1e-14);

  const double h = 1e-6;
  for (int j = 0; j < model::kStateSize; ++j) {
    model::StateVector plus = c.x;
    model::StateVector minus = c.x;
    plus(j) += h;
    minus(j) -= h;
    const model::StateVector column = (integrate_rk4<double>(plus, c.u, c.p, vehicle, 0.2, 2) -
                                       integrate_rk4<double>(minus, c.u, c.p, vehicle, 0.2, 2)) /
                                      (2.0 * h);
    // Central differences: truncation O(h^2) ~ 1e-12, rounding ~ 1e-16 / 1e-6 = 1e-10.
    EXPECT_LT((column - jacobian.col(j)).norm(), 1e-8) << "column " << j;
  }
  // Positions enter only additively: the map's position block is the identity.
  EXPECT_DOUBLE_EQ(jacobian(model::state::xt, model::state::xt), 1.0);
  EXPECT_DOUBLE_EQ(jacobian(model::state::xt, model::state::xi), 0.0);
}

}  // namespace
}  // namespace furrow::ekf
