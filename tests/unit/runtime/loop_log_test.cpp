// log.csv from its one column table: the header is the table's columns in order (diagnostics
// prefixed by slot, truth columns only with truth), and a row puts each value of a finished
// tick in the column of that name; what did not run is an empty cell.

#include "loop_log.hpp"

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

std::string header_of(const std::vector<rt::LogColumn>& columns) {
  std::string header;
  for (const auto& column : columns) header += (header.empty() ? "" : ",") + column.name;
  return header;
}

TEST(LoopLog, TheHeaderIsTheColumnTableInOrder) {
  const std::string expected =
      "t,segment,ref_xt,ref_yt,ref_psit,ref_xi,ref_yi,ref_psii,ref_v,"
      "meas_xt,meas_yt,meas_xi,meas_yi,meas_v,meas_delta_t,meas_delta_i,meas_hp,meas_beta,"
      "est_xt,est_yt,est_psit,est_xi,est_yi,est_psii,est_v,est_mu,est_kappa,est_eta,est_beta,"
      "cmd_delta_t,cmd_delta_i,cmd_hp,cmd_mode,est_result,ctl_result,hw_result,fallback,cmd_source,"
      "est_prepare_us,est_feedback_us,ctl_prepare_us,ctl_feedback_us,hw_read_us,hw_write_us,"
      "prepare_us,feedback_latency_us,tick_compute_us,jitter_us,overrun,deadline_miss,"
      "phase_deadline_miss,sensor_age_s,err_tractor_m,err_trailer_m";
  EXPECT_EQ(header_of(rt::loop_log_columns({}, false)), expected);
}

TEST(LoopLog, DiagnosticsArePrefixedBySlotAndTruthComesLast) {
  const rt::DiagnosticNames names{{"nis"}, {"iterations", "kkt"}, {"packets"}};
  const auto columns = rt::loop_log_columns(names, true);
  const std::string header = header_of(columns);
  EXPECT_NE(header.find(",err_trailer_m,est_nis,ctl_iterations,ctl_kkt,hw_packets,true_xt,"),
            std::string::npos)
      << header;
  EXPECT_EQ(columns.back().name, "true_beta");
  EXPECT_EQ(columns[1].kind, rt::ColumnKind::text);
}

TEST(LoopLog, ARowPutsEachValueInItsNamedColumn) {
  const auto path = log_path_for("loop_log_row");
  rt::LoopLog log(rt::DiagnosticNames{{}, {"iterations"}, {}});
  ASSERT_TRUE(log.open(path, true));

  rt::TickRecord tick;
  tick.time_s = 0.4;
  tick.control_ran = true;
  tick.ctl_status = rt::TickStatus::degraded("iteration limit");
  tick.fell_back = true;
  tick.read_us = 12.0;
  reference::ReferencePoint ref;
  ref.state(model::state::xt) = 2.5;
  rt::Measurement measurement;
  measurement.values(model::output::v) = 0.9;
  measurement.valid[model::output::v] = true;
  rt::Estimate estimate;
  estimate.parameters(model::param::mu) = 0.7;
  rt::Command command;
  command.input(model::input::hp) = 40.0;
  rt::TruthSample truth;
  truth.state(model::state::yt) = -0.25;
  const rt::TickSample sample{tick, ref, measurement, estimate, command, &truth, {0.125, 1.5}};
  const std::vector<double> iterations{3.0};
  ASSERT_TRUE(log.write({sample, {}, iterations, {}}));

  const auto rows = read_cells(path);
  ASSERT_EQ(rows.size(), 2u);
  auto cell = [&](const std::string& name) { return rows[1].at(column_of(rows, name)); };
  EXPECT_EQ(cell("t"), "0.4");
  EXPECT_EQ(cell("segment"), "straight");
  EXPECT_EQ(cell("ref_xt"), "2.5");
  EXPECT_EQ(cell("meas_v"), "0.9");
  EXPECT_EQ(cell("meas_xt"), "");  // Not valid in this measurement.
  EXPECT_EQ(cell("est_mu"), "0.7");
  EXPECT_EQ(cell("cmd_hp"), "40");
  EXPECT_EQ(cell("ctl_result"), "1");
  EXPECT_EQ(cell("fallback"), "1");
  EXPECT_EQ(cell("hw_read_us"), "12");
  EXPECT_EQ(cell("hw_write_us"), "");  // Did not run.
  EXPECT_EQ(cell("err_tractor_m"), "0.125");
  EXPECT_EQ(cell("ctl_iterations"), "3");
  EXPECT_EQ(cell("true_yt"), "-0.25");
}

TEST(LoopLog, TheFinalTickHasNoEstimateOrControlResults) {
  const auto path = log_path_for("loop_log_final");
  rt::LoopLog log(rt::DiagnosticNames{});
  ASSERT_TRUE(log.open(path, false));
  rt::TickRecord tick;  // control_ran = false: the safe-stop tick.
  rt::Estimate estimate;
  estimate.state.setOnes();
  const rt::TickSample sample{tick, {}, {}, estimate, {}, nullptr, {}};
  ASSERT_TRUE(log.write({sample, {}, {}, {}}));
  const auto rows = read_cells(path);
  EXPECT_EQ(rows[1].at(column_of(rows, "est_xt")), "");
  EXPECT_EQ(rows[1].at(column_of(rows, "est_result")), "");
  EXPECT_EQ(rows[1].at(column_of(rows, "hw_result")), "0");
}

}  // namespace
}  // namespace furrow::testing
