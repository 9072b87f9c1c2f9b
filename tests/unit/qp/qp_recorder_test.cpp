// QpRecorder keeps every n-th QP offered, up to its capacity, copies them without allocating,
// and writes a QP sequence file that reads back bit for bit.

#include "furrow/ocp/qp_recorder.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "allocation_counter.hpp"
#include "qp_test_problems.hpp"
#include "scratch_directory.hpp"

namespace furrow::ocp {
namespace {

/// The k-th QP of a sequence: the NMPC-shaped QP with a distinct initial state.
OcpQp numbered_qp(int k) {
  OcpQp qp = testing::nmpc_shaped_qp();
  qp.initial_state[0] = static_cast<double>(k);
  return qp;
}

TEST(QpRecorder, KeepsEveryNthQpUpToItsCapacityAndReadsBackExactly) {
  const auto path = furrow::testing::fresh_directory("qp-recorder") / "loop.qps";
  const OcpQp first = numbered_qp(0);
  QpRecorder recorder;
  recorder.open({path, 3, 2}, first.dims);
  OcpQpSolution solution(first.dims);
  solution.u[0][1] = 0.125;
  for (int k = 0; k < 7; ++k) recorder.offer(numbered_qp(k), solution);
  EXPECT_EQ(recorder.offered(), 7);
  EXPECT_EQ(recorder.recorded(), 2);  // QPs 0 and 3
  EXPECT_EQ(recorder.dropped(), 1);   // QP 6: no room
  ASSERT_TRUE(recorder.flush().ok);

  std::vector<QpFileContents> read;
  const QpFileStatus status = read_qp_sequence_file(path, read);
  ASSERT_TRUE(status.ok) << status.message;
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].qp.initial_state, numbered_qp(0).initial_state);
  EXPECT_EQ(read[1].qp.initial_state, numbered_qp(3).initial_state);
  EXPECT_EQ(read[1].qp.A, first.A);
  EXPECT_EQ(read[1].qp.u_upper, first.u_upper);
  ASSERT_TRUE(read[1].solution.has_value());
  EXPECT_EQ(read[1].solution->u[0][1], 0.125);
}

TEST(QpRecorder, OffersAllocateNothingAfterOpen) {
  const auto path = furrow::testing::fresh_directory("qp-recorder-alloc") / "loop.qps";
  const OcpQp qp = numbered_qp(1);
  const OcpQpSolution solution(qp.dims);
  QpRecorder recorder;
  recorder.open({path, 1, 4}, qp.dims);
  const long allocations = furrow::testing::allocations_during([&] {
    for (int k = 0; k < 6; ++k) recorder.offer(qp, solution);  // 4 kept, 2 dropped
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(recorder.recorded(), 4);
  // Negative control: the counter sees a dynamic Eigen temporary.
  EXPECT_GT(furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

TEST(QpRecorder, DropsAQpOfOtherSizes) {
  const auto path = furrow::testing::fresh_directory("qp-recorder-sizes") / "loop.qps";
  QpRecorder recorder;
  recorder.open({path, 1, 4}, OcpQpDimensions{15, 10, 3});
  const OcpQp other = testing::nmpc_shaped_qp(20);
  recorder.offer(other, OcpQpSolution(other.dims));
  EXPECT_EQ(recorder.recorded(), 0);
  EXPECT_EQ(recorder.dropped(), 1);
}

TEST(QpRecorder, RefusesAnUnwritablePathAndBadCounts) {
  QpRecorder recorder;
  const OcpQpDimensions dims{15, 10, 3};
  try {
    recorder.open({"/nonexistent-furrow-dir/loop.qps", 1, 4}, dims);
    FAIL() << "opened an unwritable path";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(),
                 "cannot open QP record file '/nonexistent-furrow-dir/loop.qps' for writing");
  }
  EXPECT_THROW(recorder.open({"loop.qps", 0, 4}, dims), std::invalid_argument);
  EXPECT_THROW(recorder.open({"loop.qps", 1, 0}, dims), std::invalid_argument);
}

TEST(QpSequenceFile, NamesTheQpAndTheLineOfAnError) {
  std::stringstream text;
  const OcpQp qp = testing::nmpc_shaped_qp(1);
  write_qp(text, qp);
  text << "furrow_ocp_qp 1\ndimensions 0 1 1\n";
  std::vector<QpFileContents> read;
  const QpFileStatus status = read_qp_sequence(text, read);
  ASSERT_FALSE(status.ok);
  EXPECT_NE(status.message.find("QP 2, line "), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("dimensions need horizon >= 1"), std::string::npos);
}

}  // namespace
}  // namespace furrow::ocp
