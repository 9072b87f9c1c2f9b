// After setup(), solve() allocates nothing: every allocation of this executable (operator new
// and the malloc family, tests/support/allocation_counter.hpp) is counted around solve();
// CHOLMOD's are also counted apart through SuiteSparse's configurable allocator.

#include <SuiteSparse_config.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "qp_test_problems.hpp"

namespace {
// Every allocation of the process (operator new and the malloc family) is counted while the
// gate is open; CHOLMOD's, which go through malloc too, are also counted apart.
std::atomic<bool>& counting = furrow::testing::allocation_gate;
std::atomic<long>& all_calls = furrow::testing::gated_allocations;
std::atomic<long> cholmod_calls{0};

void* (*cholmod_malloc)(size_t) = nullptr;
void* (*cholmod_calloc)(size_t, size_t) = nullptr;
void* (*cholmod_realloc)(void*, size_t) = nullptr;
void* counting_malloc(size_t n) {
  if (counting.load()) cholmod_calls.fetch_add(1);
  return cholmod_malloc(n);
}
void* counting_calloc(size_t n, size_t s) {
  if (counting.load()) cholmod_calls.fetch_add(1);
  return cholmod_calloc(n, s);
}
void* counting_realloc(void* p, size_t n) {
  if (counting.load()) cholmod_calls.fetch_add(1);
  return cholmod_realloc(p, n);
}
}  // namespace

namespace furrow::ocp {
namespace {

struct Counts {
  long outside_cholmod = 0;  ///< operator new and malloc, CHOLMOD's own calls left out.
  long cholmod = 0;
};

/// Solves `qp` with counting armed; returns the allocations seen.
Counts counted_solve(OcpQpSolver& solver, const OcpQp& qp, OcpQpSolution& solution,
                     QpSolveReport& report) {
  all_calls = 0;
  cholmod_calls = 0;
  counting = true;
  report = solver.solve(qp, solution);
  counting = false;
  return {all_calls.load() - cholmod_calls.load(), cholmod_calls.load()};
}

/// The problems a controller meets between two setups: cold and warm, fixed and free x_0,
/// a different pattern of infinite bounds, and a rejected (NaN) QP.
void expect_allocation_free(const char* backend, bool check_cholmod) {
  cholmod_malloc = SuiteSparse_config.malloc_func;
  cholmod_calloc = SuiteSparse_config.calloc_func;
  cholmod_realloc = SuiteSparse_config.realloc_func;
  SuiteSparse_config.malloc_func = counting_malloc;
  SuiteSparse_config.calloc_func = counting_calloc;
  SuiteSparse_config.realloc_func = counting_realloc;

  // The NMPC QP, a shape of the general kernel, and the other fixed-size kernels' shapes.
  const OcpQp shapes[] = {testing::nmpc_shaped_qp(), testing::random_qp({12, 5, 2}, 3),
                          testing::random_qp({15, 10, 4}, 4), testing::random_qp({15, 11, 3}, 5),
                          testing::random_qp({15, 12, 4}, 6)};
  for (const OcpQp& qp : shapes) {
    for (const bool warm : {false, true}) {
      QpSolverOptions options;
      options.warm_start = warm;
      auto solver = make_qp_solver(backend);
      solver->setup(qp.dims, options);
      OcpQpSolution solution(qp.dims);
      QpSolveReport report;
      const OcpQp first = qp;
      ASSERT_EQ(solver->solve(first, solution).status, QpStatus::converged);  // First, uncounted.

      OcpQp changed = qp;
      changed.initial_state[0] += 0.01;
      changed.u_lower[3][0] = -kInfinity;
      changed.x_upper[4][1] = 2.0;  // An infinite bound becomes finite.
      OcpQp free_start = qp;
      free_start.initial_state_fixed = false;
      for (int k = 0; k <= free_start.dims.horizon; ++k) free_start.Q[k].diagonal().array() += 1.0;
      OcpQp broken = qp;
      broken.b[2][0] = std::numeric_limits<double>::quiet_NaN();

      const OcpQp* problems[] = {&first, &changed, &free_start, &free_start, &broken};
      for (const OcpQp* problem : problems) {
        const Counts counts = counted_solve(*solver, *problem, solution, report);
        SCOPED_TRACE(::testing::Message()
                     << backend << " nx=" << qp.dims.nx << " nu=" << qp.dims.nu << " warm=" << warm
                     << " status=" << qp_status_name(report.status));
        EXPECT_NE(report.status, QpStatus::max_iterations);
        EXPECT_EQ(counts.outside_cholmod, 0);
        if (check_cholmod) EXPECT_EQ(counts.cholmod, 0);
        if (!check_cholmod && counts.cholmod > 0) {
          std::printf("%s: CHOLMOD allocated %ld times in one solve of %d iterations\n", backend,
                      counts.cholmod, report.iterations);
        }
      }
    }
  }
  SuiteSparse_config.malloc_func = cholmod_malloc;
  SuiteSparse_config.calloc_func = cholmod_calloc;
  SuiteSparse_config.realloc_func = cholmod_realloc;
}

TEST(QpSolveAllocation, RiccatiIpmSolveAllocatesNothingAfterSetup) {
  expect_allocation_free("riccati_ipm", true);
}

TEST(QpSolveAllocation, SparseIpmSolveAllocatesNothingOutsideCholmod) {
  expect_allocation_free("sparse_ipm", false);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(QpSolveAllocationNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::gated_allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::ocp
