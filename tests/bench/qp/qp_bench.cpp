// Time per solve() of each QP backend on the NMPC-shaped QP (N = 15, nx = 10, nu = 3), cold and
// warm started, and its growth in the horizon N. Run with --benchmark_repetitions=5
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
// problem padded with one extra input that does nothing, to show what the fixed sizes buy.
void BM_NmpcQpDynamicKernel(benchmark::State& state) {
  const OcpQp base = testing::nmpc_shaped_qp(15);
  OcpQp qp(OcpQpDimensions{15, 10, 4});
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

}  // namespace
}  // namespace furrow::ocp

BENCHMARK_MAIN();
