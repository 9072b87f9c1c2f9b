// A QP written to a QP file reads back bit for bit, with its solution; bad files are refused with
// a message that names the line.

#include "furrow/ocp/qp_file.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "furrow/ocp/qp_solver.hpp"
#include "qp_test_problems.hpp"

namespace furrow::ocp {
namespace {

void expect_same(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << "stage " << k;
}
void expect_same(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << "stage " << k;
}

TEST(QpFile, RoundTripsAQpWithInfiniteBoundsAndItsSolutionExactly) {
  OcpQp qp = testing::nmpc_shaped_qp();
  qp.x_lower[3][2] = -0.25;  // A finite state bound among the infinite ones.
  auto solver = make_qp_solver("riccati_ipm");
  solver->setup(qp.dims, {});
  OcpQpSolution solution(qp.dims);
  ASSERT_EQ(solver->solve(qp, solution).status, QpStatus::converged);

  const auto path = std::filesystem::path(FURROW_BINARY_DIR) / "tests" / "nmpc_qp_roundtrip.qp";
  ASSERT_TRUE(write_qp_file(path, qp, &solution).ok);
  QpFileContents read;
  const QpFileStatus status = read_qp_file(path, read);
  ASSERT_TRUE(status.ok) << status.message;
  EXPECT_EQ(read.qp.dims, qp.dims);
  EXPECT_EQ(read.qp.initial_state_fixed, qp.initial_state_fixed);
  EXPECT_EQ(read.qp.initial_state, qp.initial_state);
  expect_same(read.qp.A, qp.A);
  expect_same(read.qp.B, qp.B);
  expect_same(read.qp.Q, qp.Q);
  expect_same(read.qp.S, qp.S);
  expect_same(read.qp.R, qp.R);
  expect_same(read.qp.b, qp.b);
  expect_same(read.qp.q, qp.q);
  expect_same(read.qp.r, qp.r);
  expect_same(read.qp.x_lower, qp.x_lower);
  expect_same(read.qp.x_upper, qp.x_upper);
  expect_same(read.qp.u_lower, qp.u_lower);
  expect_same(read.qp.u_upper, qp.u_upper);
  ASSERT_TRUE(read.solution.has_value());
  expect_same(read.solution->x, solution.x);
  expect_same(read.solution->u, solution.u);
  expect_same(read.solution->pi, solution.pi);
  expect_same(read.solution->lam_u_upper, solution.lam_u_upper);
  EXPECT_EQ(read.solution->lam_initial, solution.lam_initial);
  // Bit-exact data give the same KKT residual, so a failure reproduces outside the loop.
  EXPECT_EQ(kkt_residual(read.qp, *read.solution), kkt_residual(qp, solution));
  std::filesystem::remove(path);
}

TEST(QpFile, RoundTripsAQpWithoutSolutionWithAFreeInitialStateAndNoInputs) {
  OcpQp qp = testing::random_qp({4, 3, 0}, 8, {false, true, false});
  std::stringstream file;
  write_qp(file, qp);
  QpFileContents read;
  const QpFileStatus status = read_qp(file, read);
  ASSERT_TRUE(status.ok) << status.message;
  EXPECT_FALSE(read.solution.has_value());
  EXPECT_FALSE(read.qp.initial_state_fixed);
  expect_same(read.qp.x_upper, qp.x_upper);
  expect_same(read.qp.A, qp.A);
}

TEST(QpFile, RefusesAFileWhoseBlockHasTheWrongSizeNamingTheLine) {
  std::stringstream file;
  write_qp(file, testing::random_qp({2, 2, 1}, 1));
  std::string text = file.str();
  text.replace(text.find("R 1 1"), 5, "R 1 2");
  std::istringstream broken(text);
  QpFileContents read;
  const QpFileStatus status = read_qp(broken, read);
  EXPECT_FALSE(status.ok);
  EXPECT_NE(status.message.find("R must be 1 x 1, the file says 1 x 2"), std::string::npos)
      << status.message;
  EXPECT_EQ(status.message.rfind("line ", 0), 0u) << status.message;
}

TEST(QpFile, RefusesTextThatIsNotANumber) {
  std::stringstream file;
  write_qp(file, testing::random_qp({2, 2, 1}, 1));
  std::string text = file.str();
  const auto at = text.find("\nq 2\n") + 5;
  text.replace(at + 2, 1, "x");  // Corrupt the first entry of q_0.
  std::istringstream broken(text);
  QpFileContents read;
  const QpFileStatus status = read_qp(broken, read);
  EXPECT_FALSE(status.ok);
  EXPECT_NE(status.message.find("expected a number"), std::string::npos) << status.message;
  EXPECT_FALSE(read_qp_file("/nonexistent/dir/x.qp", read).ok);
}

}  // namespace
}  // namespace furrow::ocp
