// After construction, RtiSolver::prepare(), feedback() and shift() allocate nothing: every
// global operator new and every malloc-family call in this process is counted around them.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <tuple>

#include "dense_reference_qp_solver.hpp"
#include "furrow/ocp/rti_solver.hpp"
#include "tracking_problem.hpp"

// Eigen allocates through malloc, not operator new, so the whole malloc family is counted
// (operator new ends in malloc too). glibc's __libc_* entry points do the real work.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" {
void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return ::operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace furrow::ocp {
namespace {

using testing::TrackingProblem;

std::unique_ptr<OcpQpSolver> backend(const std::string& name) {
  if (name == "dense_reference") return std::make_unique<testing::DenseReferenceQpSolver>();
  return make_qp_solver(name);
}

// (backend, warm-started QP): the warm start shifts the multipliers in shift() and centres them
// in feedback() after rollout_from(); both must stay allocation-free.
class RtiAllocation : public ::testing::TestWithParam<std::tuple<std::string, bool>> {};

TEST_P(RtiAllocation, PrepareFeedbackAndShiftAllocateNothing) {
  TrackingProblem problem;
  std::unique_ptr<OcpQpSolver> qp_solver = backend(std::get<0>(GetParam()));
  ASSERT_NE(qp_solver, nullptr) << std::get<0>(GetParam());
  QpSolverOptions qp_options;
  qp_options.warm_start = std::get<1>(GetParam());
  RtiSolver rti(problem.ocp, std::move(qp_solver), qp_options);
  const Eigen::VectorXd x_hat = TrackingProblem::displaced_state(0.3, 0.05);
  rti.rollout_from(x_hat);
  Eigen::VectorXd shifted_estimate = x_hat;

  const long before = g_allocations.load();
  int usable = 0;
  for (int tick = 0; tick < 10; ++tick) {
    const PrepareResult prepared = rti.prepare();
    const OcpSolveResult result = rti.feedback(shifted_estimate);
    usable += prepared.ready() && result.usable ? 1 : 0;
    if (!result.usable) ADD_FAILURE() << "tick " << tick << ": " << result.message;
    shifted_estimate = rti.iterate().x[1];
    rti.shift();
    problem.set_straight_reference(1.0, testing::kIntervalS * (tick + 1));
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(usable, 10) << "every tick must solve, or the count proves nothing";
  EXPECT_EQ(allocations, 0);
}

INSTANTIATE_TEST_SUITE_P(QpBackends, RtiAllocation,
                         ::testing::Combine(::testing::Values("dense_reference", "riccati_ipm"),
                                            ::testing::Bool()));

TEST(RtiAllocation, TheCounterSeesAnAllocation) {
  const long before = g_allocations.load();
  auto probe = std::make_unique<Eigen::VectorXd>(Eigen::VectorXd::Zero(100));
  EXPECT_EQ(g_allocations.load() - before, 2);  // the object (new) and its coefficients (malloc)
}

}  // namespace
}  // namespace furrow::ocp
