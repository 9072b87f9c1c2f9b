// qp.record_file: the nmpc controller writes the QP of every qp.record_every-th tick, with the
// solution it applied, to a QP sequence file when it is deactivated; a path it cannot open and
// the Ipopt mode are refused at configuration, naming the key.

#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "furrow/ocp/qp_file.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "scratch_directory.hpp"

namespace furrow::nmpc {
namespace {

using runtime::defaults;
using testing::CircleReference;
using testing::context_for;

TEST(NmpcQpRecord, WritesEveryNthTicksQpWithTheSolutionItApplied) {
  const auto path = furrow::testing::fresh_directory("nmpc-qp-record") / "ticks.qps";
  const CircleReference circle(8.0, 1.0);
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kQpRecordFile, path.string());
  parameters.set(keys::kQpRecordEvery, std::int64_t{2});
  NmpcController controller;
  ASSERT_TRUE(controller.configure(parameters, context_for(circle)));
  runtime::Estimate estimate;
  estimate.parameters = model::full_traction(0.0);
  runtime::Command previous;
  previous.input << std::atan(1.4 / 8.0), 0.0, 62.5;
  for (int tick = 0; tick < 5; ++tick) {
    const double time_s = 0.2 * tick;
    estimate.state = circle.at(time_s).state;
    runtime::Command command = previous;
    ASSERT_TRUE(controller.feedback({time_s, &estimate, &circle, &previous}, command).usable());
    ASSERT_TRUE(controller.prepare(time_s + 0.2).usable());
    previous = command;
  }
  controller.deactivate();

  std::vector<ocp::QpFileContents> ticks;
  const ocp::QpFileStatus status = ocp::read_qp_sequence_file(path, ticks);
  ASSERT_TRUE(status.ok) << status.message;
  ASSERT_EQ(ticks.size(), 3u);  // ticks 0, 2 and 4
  for (const auto& tick : ticks) {
    EXPECT_EQ(tick.qp.dims, (ocp::OcpQpDimensions{15, 13, 3}));
    ASSERT_TRUE(tick.solution.has_value());
    // The solution recorded is the one the tick used: converged to qp.tolerance (1e-6).
    EXPECT_LE(ocp::kkt_residual(tick.qp, *tick.solution), 1e-6);
  }
}

TEST(NmpcQpRecord, RefusesAPathItCannotOpen) {
  const CircleReference circle(8.0, 1.0);
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kQpRecordFile, std::string("/nonexistent-furrow-dir/ticks.qps"));
  NmpcController controller;
  const runtime::Status status = controller.configure(parameters, context_for(circle));
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(),
            "nmpc: qp.record_file: directory '/nonexistent-furrow-dir' does not exist (the file "
            "is written when the run ends)");
}

TEST(NmpcQpRecord, RefusesTheIpoptMode) {
  const CircleReference circle(8.0, 1.0);
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kQpRecordFile, std::string("ticks.qps"));
  parameters.set(keys::kSolver, std::string("ipopt"));
  NmpcController controller;
  const runtime::Status status = controller.configure(parameters, context_for(circle));
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(), "nmpc: qp.record_file: needs solver = \"rti\" (Ipopt solves no QPs)");
}

}  // namespace
}  // namespace furrow::nmpc
