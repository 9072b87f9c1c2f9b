// Time per solve() of each QP backend on the NMPC-shaped QP (N = 15, nx = 10, nu = 3), cold and
// warm started, and its growth in the horizon N; riccati_ipm on the other shapes Furrow solves
// (NMHE, LMPC) and on a shape of its general kernel. Run with --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true for medians.

#include <benchmark/benchmark.h>

#include "furrow/ocp/qp_solver.hpp"
#include "qp_test_problems.hpp"

namespace furrow::ocp {
namespace {

void solve_repeatedly(benchmark::State& state, const char* backend, const OcpQp& qp, bool warm) {
  QpSolverOptions options;
  options.warm_start = warm;
  auto solver = make_qp_solver(backend);
  solver->setup(qp.dims, options);
  OcpQpSolution reference(qp.dims);
  QpSolveReport report = solver->solve(qp, reference);
  if (report.status != QpStatus::converged) {
    state.SkipWithError("the QP did not converge");
    return;
  }
  // Warm: start from the solution of a neighbouring QP (the state moved by 2 cm and 0.01 rad),
  // as the NMPC does between samples.
  OcpQp next = qp;
  next.initial_state[1] += 0.02;
  next.initial_state[2] -= 0.01;
  OcpQpSolution solution(qp.dims);
  for (auto _ : state) {
    if (warm) solution = reference;  // Copy into existing storage; not part of solve().
    report = solver->solve(next, solution);
    benchmark::DoNotOptimize(solution.u[0].data());
  }
  state.counters["iterations"] = report.iterations;
  state.counters["kkt_residual"] = report.kkt_residual;
}

void BM_NmpcQp(benchmark::State& state, const char* backend, bool warm) {
  solve_repeatedly(state, backend, testing::nmpc_shaped_qp(15), warm);
}
BENCHMARK_CAPTURE(BM_NmpcQp, riccati_ipm_cold, "riccati_ipm", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_NmpcQp, riccati_ipm_warm, "riccati_ipm", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_NmpcQp, sparse_ipm_cold, "sparse_ipm", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_NmpcQp, sparse_ipm_warm, "sparse_ipm", true)->Unit(benchmark::kMicrosecond);

void BM_NmpcQpHorizon(benchmark::State& state, const char* backend) {
  solve_repeatedly(state, backend, testing::nmpc_shaped_qp(static_cast<int>(state.range(0))),
                   false);
  state.SetComplexityN(state.range(0));
}
BENCHMARK_CAPTURE(BM_NmpcQpHorizon, riccati_ipm, "riccati_ipm")
    ->Arg(10)
    ->Arg(20)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);
BENCHMARK_CAPTURE(BM_NmpcQpHorizon, sparse_ipm, "sparse_ipm")
    ->Arg(10)
    ->Arg(20)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);

// The general (Eigen::Dynamic) Riccati kernel on the same QP, through a 7 + 3 = 10 state
// problem padded with two extra inputs that do nothing (10 x 5 has no fixed-size kernel), to show
// what the fixed sizes buy.
void BM_NmpcQpDynamicKernel(benchmark::State& state) {
  const OcpQp base = testing::nmpc_shaped_qp(15);
  OcpQp qp(OcpQpDimensions{15, 10, 5});
  for (int k = 0; k <= 15; ++k) {
    qp.Q[k] = base.Q[k];
    qp.q[k] = base.q[k];
    if (k == 15) break;
    qp.A[k] = base.A[k];
    qp.B[k].leftCols(3) = base.B[k];
    qp.b[k] = base.b[k];
    qp.S[k].topRows(3) = base.S[k];
    qp.R[k].topLeftCorner(3, 3) = base.R[k];
    qp.u_lower[k].head(3) = base.u_lower[k];
    qp.u_upper[k].head(3) = base.u_upper[k];
  }
  qp.initial_state = base.initial_state;
  solve_repeatedly(state, "riccati_ipm", qp, false);
}
BENCHMARK(BM_NmpcQpDynamicKernel)->Unit(benchmark::kMicrosecond);

// The other fixed-size kernels on seeded random QPs of their shapes (N = 15, active state and
// input bounds): the NMHE's (free arrival state x_0; nx x nu = 10 x 4 with the drawbar angle per
// interval, 11 x 3 window-constant) and the LMPC's (12 x 4, fixed x_0).
void BM_ShapeQp(benchmark::State& state, int nx, int nu, bool initial_state_fixed, bool warm) {
  testing::RandomQpOptions options;
  options.initial_state_fixed = initial_state_fixed;
  solve_repeatedly(state, "riccati_ipm",
                   testing::random_qp(OcpQpDimensions{15, nx, nu}, 7, options), warm);
}
BENCHMARK_CAPTURE(BM_ShapeQp, nmhe_10x4_cold, 10, 4, false, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ShapeQp, nmhe_10x4_warm, 10, 4, false, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ShapeQp, nmhe_11x3_cold, 11, 3, false, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ShapeQp, lmpc_12x4_cold, 12, 4, true, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ShapeQp, lmpc_12x4_warm, 12, 4, true, true)->Unit(benchmark::kMicrosecond);
// The same LMPC-shaped QP through the general kernel (12 x 5, one idle input), for comparison.
void BM_LmpcShapeDynamicKernel(benchmark::State& state) {
  testing::RandomQpOptions options;
  const OcpQp base = testing::random_qp(OcpQpDimensions{15, 12, 4}, 7, options);
  OcpQp qp(OcpQpDimensions{15, 12, 5});
  for (int k = 0; k <= 15; ++k) {
    qp.Q[k] = base.Q[k];
    qp.q[k] = base.q[k];
    qp.x_lower[k] = base.x_lower[k];
    qp.x_upper[k] = base.x_upper[k];
    if (k == 15) break;
    qp.A[k] = base.A[k];
    qp.B[k].leftCols(4) = base.B[k];
    qp.b[k] = base.b[k];
    qp.S[k].topRows(4) = base.S[k];
    qp.R[k].topLeftCorner(4, 4) = base.R[k];
    qp.r[k].head(4) = base.r[k];
    qp.u_lower[k].head(4) = base.u_lower[k];
    qp.u_upper[k].head(4) = base.u_upper[k];
  }
  qp.initial_state = base.initial_state;
  solve_repeatedly(state, "riccati_ipm", qp, false);
}
BENCHMARK(BM_LmpcShapeDynamicKernel)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace furrow::ocp

BENCHMARK_MAIN();
