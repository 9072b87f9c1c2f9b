// [run] parallel_prepare: the estimator's and the controller's preparations run at the same
// time (loop thread and worker thread), and the run is exactly the serial one.

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

rt::RunReport run_loop(LoopDoubles& doubles, rt::RunSettings settings, const std::string& name) {
  rt::ControlLoop loop(settings, doubles.participants());
  const std::atomic<bool> stop{false};
  return loop.run(log_path_for(name), stop);
}

TEST(ParallelPreparation, RunsTheTwoPreparationsAtTheSameTime) {
  LoopDoubles doubles(4.0);
  PreparationProbe probe;
  probe.meet = true;
  doubles.estimator.probe = &probe;
  doubles.controller.probe = &probe;
  rt::RunSettings settings = quiet_settings(0.2, 4.0);
  settings.parallel_prepare = true;
  const rt::RunReport report = run_loop(doubles, settings, "parallel_meet");
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_TRUE(report.parallel_prepare);
  // Ticks at 0, 0.2, ..., 4.0. Each prepare() waits up to 1 s for the other to have arrived
  // for the same tick: only calls that are in flight together meet, on every tick.
  ASSERT_EQ(report.ticks, 21u);
  EXPECT_EQ(probe.estimator_met.load(), 21);
  EXPECT_EQ(probe.controller_met.load(), 21);
}

TEST(ParallelPreparation, SerialOrderRunsTheEstimatorsPreparationFirst) {
  LoopDoubles doubles(0.4);
  PreparationProbe probe;
  probe.meet = true;
  doubles.estimator.probe = &probe;
  doubles.controller.probe = &probe;
  const rt::RunReport report = run_loop(doubles, quiet_settings(0.2, 0.4), "serial_meet");
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_FALSE(report.parallel_prepare);
  // 3 ticks: the estimator waits its full second in vain each time (the controller's turn
  // comes after it), the controller finds the estimator already done, and they never overlap.
  ASSERT_EQ(report.ticks, 3u);
  EXPECT_EQ(probe.estimator_met.load(), 0);
  EXPECT_EQ(probe.controller_met.load(), 3);
  EXPECT_EQ(probe.overlaps.load(), 0);
}

/// Every cell except the measured times (columns ending in _us).
std::vector<std::vector<std::string>> without_timings(
    const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::vector<std::string>> kept;
  const std::vector<std::string>& header = rows.front();
  for (const auto& row : rows) {
    std::vector<std::string> cells;
    for (std::size_t i = 0; i < row.size() && i < header.size(); ++i) {
      const std::string& name = header[i];
      if (name.size() < 3 || name.compare(name.size() - 3, 3, "_us") != 0) cells.push_back(row[i]);
    }
    kept.push_back(std::move(cells));
  }
  return kept;
}

TEST(ParallelPreparation, GivesTheSerialRunsLogAndCommandsExactly) {
  LoopDoubles serial(10.0);
  LoopDoubles parallel(10.0);
  rt::RunSettings settings = quiet_settings(0.2, 10.0);
  const rt::RunReport serial_report = run_loop(serial, settings, "serial_log");
  settings.parallel_prepare = true;
  const rt::RunReport parallel_report = run_loop(parallel, settings, "parallel_log");
  ASSERT_EQ(serial_report.outcome, rt::RunOutcome::completed) << serial_report.message;
  ASSERT_EQ(parallel_report.outcome, rt::RunOutcome::completed) << parallel_report.message;

  // Each preparation feeds the next feedback (the estimator's correction, the controller's
  // feedforward), so a preparation that had not finished, or ran twice, changes the commands.
  ASSERT_EQ(serial.hardware.written.size(), 52u);  // 51 ticks and the final safe stop.
  ASSERT_EQ(parallel.hardware.written.size(), serial.hardware.written.size());
  for (std::size_t k = 0; k < serial.hardware.written.size(); ++k) {
    for (int i = 0; i < model::kInputSize; ++i) {
      ASSERT_EQ(parallel.hardware.written[k].input(i), serial.hardware.written[k].input(i))
          << "command " << k << " input " << i;
    }
  }
  EXPECT_EQ(parallel.controller.next_times, serial.controller.next_times);

  const auto serial_log = read_cells(log_path_for("serial_log"));
  const auto parallel_log = read_cells(log_path_for("parallel_log"));
  ASSERT_EQ(serial_log.size(), 52u);  // Header and 51 rows.
  EXPECT_EQ(without_timings(parallel_log), without_timings(serial_log));

  // The worker times the controller's preparation on its own thread.
  const std::size_t ctl_prepare = column_of(parallel_log, "ctl_prepare_us");
  ASSERT_NE(ctl_prepare, std::string::npos);
  for (std::size_t row = 1; row < parallel_log.size(); ++row) {
    EXPECT_GT(std::stod(parallel_log[row][ctl_prepare]), 0.0) << "row " << row;
  }
  EXPECT_EQ(parallel_report.timing.ctl_prepare_us.count(), 51u);
}

}  // namespace
}  // namespace furrow::testing
