#pragma once
// The yardstick the RTI split's tests compare with: the QP solved by riccati_ipm to a tight
// tolerance (1e-11).

#include <gtest/gtest.h>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::testing {

inline ocp::OcpQpSolution interior_point_solution(const ocp::OcpQp& qp) {
  ocp::QpSolverOptions options;
  options.tolerance = 1e-11;
  options.max_iterations = 200;
  auto solver = ocp::make_qp_solver("riccati_ipm");
  solver->setup(qp.dims, options);
  ocp::OcpQpSolution solution(qp.dims);
  const ocp::QpSolveReport report = solver->solve(qp, solution);
  EXPECT_EQ(report.status, ocp::QpStatus::converged) << report.message;
  return solution;
}

}  // namespace furrow::testing
