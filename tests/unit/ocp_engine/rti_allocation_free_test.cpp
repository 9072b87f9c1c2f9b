// After construction, RtiSolver::prepare(), feedback() and shift() allocate nothing: every
// global operator new and every malloc-family call in this process is counted around them.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <tuple>

#include "allocation_counter.hpp"
#include "dense_reference_qp_solver.hpp"
#include "furrow/ocp/rti_solver.hpp"
#include "tracking_problem.hpp"

// The shared counter counts operator new and the whole malloc family, Eigen's allocations
// included.
namespace {
std::atomic<long>& g_allocations = furrow::testing::allocation_count;
}

namespace furrow::ocp {
namespace {

using testing::TrackingProblem;

std::unique_ptr<OcpQpSolver> backend(const std::string& name) {
  if (name == "dense_reference") return std::make_unique<testing::DenseReferenceQpSolver>();
  return make_qp_solver(name);
}

// (backend, warm-started QP, prepared active set): the warm start shifts the multipliers in
// shift() and centres them in feedback() after rollout_from(); the prepared active set
// factorises in prepare() and rolls out in feedback(); all must stay allocation-free.
class RtiAllocation : public ::testing::TestWithParam<std::tuple<std::string, bool, bool>> {};

TEST_P(RtiAllocation, PrepareFeedbackAndShiftAllocateNothing) {
  TrackingProblem problem;
  std::unique_ptr<OcpQpSolver> qp_solver = backend(std::get<0>(GetParam()));
  ASSERT_NE(qp_solver, nullptr) << std::get<0>(GetParam());
  QpSolverOptions qp_options;
  qp_options.warm_start = std::get<1>(GetParam());
  RtiOptions options;
  options.prepared_active_set = std::get<2>(GetParam());
  RtiSolver rti(problem.ocp, std::move(qp_solver), qp_options, options);
  const Eigen::VectorXd x_hat = TrackingProblem::displaced_state(0.3, 0.05);
  rti.rollout_from(x_hat);
  Eigen::VectorXd shifted_estimate = x_hat;

  const long before = g_allocations.load();
  int usable = 0;
  int prepared_path = 0;
  for (int tick = 0; tick < 10; ++tick) {
    const PrepareResult prepared = rti.prepare();
    const OcpSolveResult result = rti.feedback(shifted_estimate);
    usable += prepared.ready() && result.usable ? 1 : 0;
    prepared_path += result.path == FeedbackPath::prepared_active_set ? 1 : 0;
    if (!result.usable) ADD_FAILURE() << "tick " << tick << ": " << result.message;
    shifted_estimate = rti.iterate().x[1];
    rti.shift();
    problem.set_straight_reference(1.0, testing::kIntervalS * (tick + 1));
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(usable, 10) << "every tick must solve, or the count proves nothing";
  if (options.prepared_active_set) EXPECT_EQ(prepared_path, 9) << "all but the first QP";
  EXPECT_EQ(allocations, 0);
}

INSTANTIATE_TEST_SUITE_P(QpBackends, RtiAllocation,
                         ::testing::Combine(::testing::Values("dense_reference", "riccati_ipm"),
                                            ::testing::Bool(), ::testing::Bool()));

TEST(RtiAllocation, TheCounterSeesAnAllocation) {
  const long before = g_allocations.load();
  auto probe = std::make_unique<Eigen::VectorXd>(Eigen::VectorXd::Zero(100));
  EXPECT_EQ(g_allocations.load() - before, 2);  // the object (new) and its coefficients (malloc)
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(RtiAllocationNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::ocp
