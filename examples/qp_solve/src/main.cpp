// Solves one OCP QP with the SDK's riccati_ipm: a double integrator (position, speed) driven
// to rest from 5 m away with the acceleration bounded to +-1 m/s^2, 20 steps of 0.2 s.
// The QP's matrices are allocated by the library (OcpQp's constructor) and freed here, so
// both sides must agree on Eigen's layout: the program checks that first.
//
// Prints "status <name> iterations <n> kkt <residual> u0 <first input>"; exits 0 when the
// solve converged, 2 when the program's ABI differs from the SDK's, 1 otherwise.

#include <cstdio>

#include "furrow/ocp/qp_solver.hpp"
#include "furrow/runtime/abi_fingerprint.hpp"

namespace {

constexpr int kSteps = 20;
constexpr double kStepS = 0.2;
constexpr double kStartPositionM = 5.0;
constexpr double kMaxAccelerationMps2 = 1.0;

furrow::ocp::OcpQp double_integrator_qp() {
  furrow::ocp::OcpQp qp({kSteps, 2, 1});
  for (int k = 0; k < kSteps; ++k) {
    qp.A[k] << 1.0, kStepS, 0.0, 1.0;
    qp.B[k] << 0.5 * kStepS * kStepS, kStepS;
    qp.Q[k].setIdentity();
    qp.R[k].setConstant(0.1);
    qp.u_lower[k].setConstant(-kMaxAccelerationMps2);
    qp.u_upper[k].setConstant(kMaxAccelerationMps2);
  }
  qp.Q[kSteps] = 10.0 * Eigen::Matrix2d::Identity();
  qp.initial_state = Eigen::Vector2d(kStartPositionM, 0.0);
  return qp;
}

}  // namespace

int main() {
  const furrow::runtime::Status abi = furrow::runtime::check_sdk_abi();
  if (!abi) {
    std::fprintf(stderr, "furrow_qp_solve: %s\n", abi.message().c_str());
    return 2;
  }
  const furrow::ocp::OcpQp qp = double_integrator_qp();
  furrow::ocp::OcpQpSolution solution(qp.dims);
  auto solver = furrow::ocp::make_qp_solver("riccati_ipm");
  solver->setup(qp.dims, furrow::ocp::QpSolverOptions{});
  const furrow::ocp::QpSolveReport report = solver->solve(qp, solution);
  std::printf("status %s iterations %d kkt %.3g u0 %.6f\n",
              std::string(furrow::ocp::qp_status_name(report.status)).c_str(), report.iterations,
              furrow::ocp::kkt_residual(qp, solution), solution.u[0](0));
  return report.status == furrow::ocp::QpStatus::converged ? 0 : 1;
}
