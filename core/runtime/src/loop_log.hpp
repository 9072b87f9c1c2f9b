#pragma once
// log.csv (docs/outputs.md), written from one column table: each entry names a column or a
// group of columns and how its cells are filled from a finished tick, so the header and the
// rows cannot disagree. Opening resolves each entry's first column; a row is array stores
// and one write(2), never an allocation.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "furrow/runtime/csv_log_writer.hpp"
#include "tick_record.hpp"

namespace furrow::runtime {

/// Diagnostic column names of each plugin slot (without their "est_"/"ctl_"/"hw_" prefix), and
/// of the chain's fallbacks, whole ("fb1_qp_iterations": link 1's, the controller.fallback).
struct DiagnosticNames {
  std::vector<std::string> estimator, controller, hardware;
  std::vector<std::string> fallbacks;
};

/// One row's sources: the tick and each slot's diagnostic values (the fallbacks' one after the
/// other, in chain order).
struct LogRow {
  const TickSample& sample;
  std::span<const double> est_diagnostics, ctl_diagnostics, hw_diagnostics;
  std::span<const double> fb_diagnostics = {};
};

/// The log's columns in order; `with_truth` adds the ground-truth columns.
std::vector<LogColumn> loop_log_columns(const DiagnosticNames& diagnostics, bool with_truth);

class LoopLog {
 public:
  explicit LoopLog(DiagnosticNames diagnostics) : diagnostics_(std::move(diagnostics)) {}

  /// Creates the file with its header; `with_truth` fixes whether truth columns exist.
  Status open(const std::filesystem::path& path, bool with_truth);
  bool is_open() const noexcept { return open_; }
  /// Writes one row. Returns false when the write failed.
  bool write(const LogRow& row) noexcept;

 private:
  DiagnosticNames diagnostics_;
  CsvLogWriter writer_;
  std::vector<std::size_t> first_column_;  ///< Per table entry; npos when absent.
  bool open_ = false;
};

}  // namespace furrow::runtime
