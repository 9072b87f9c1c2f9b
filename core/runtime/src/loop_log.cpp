#include "loop_log.hpp"

#include <algorithm>
#include <array>

namespace furrow::runtime {

namespace {

/// Where an entry's column names come from: one column named `name`, or `name` as the prefix
/// of each name of a vector or of a slot's diagnostics.
enum class Names { one, states, outputs, parameters, inputs, est_diag, ctl_diag, hw_diag, fb_diag };

/// An entry's cells in the row being built.
struct Cells {
  CsvLogWriter& log;
  std::size_t first;
  void set(std::size_t offset, double value) const noexcept { log.set(first + offset, value); }
  void flag(bool value) const noexcept { set(0, value ? 1.0 : 0.0); }
  template <class Vector>
  void vector(const Vector& values) const noexcept {
    for (Eigen::Index i = 0; i < values.size(); ++i) set(static_cast<std::size_t>(i), values(i));
  }
  void span(std::span<const double> values) const noexcept {
    for (std::size_t i = 0; i < values.size(); ++i) set(i, values[i]);
  }
};

using Fill = void (*)(const LogRow& row, const Cells& cells) noexcept;

struct ColumnEntry {
  const char* name;
  Names names;
  ColumnKind kind;
  bool truth_only;  ///< Present only when the driver has ground truth.
  Fill fill;
};

template <double TickRecord::*field>
void tick_value(const LogRow& row, const Cells& cells) noexcept {
  cells.set(0, row.sample.tick.*field);
}

template <bool TickRecord::*field>
void tick_flag(const LogRow& row, const Cells& cells) noexcept {
  cells.flag(row.sample.tick.*field);
}

template <TickStatus TickRecord::*field>
void control_result(const LogRow& row, const Cells& cells) noexcept {
  // The final (safe-stop) tick runs no estimator or controller: no result to print.
  if (row.sample.tick.control_ran) cells.set(0, static_cast<double>((row.sample.tick.*field).code));
}

void measured(const LogRow& row, const Cells& cells) noexcept {
  if (!row.sample.tick.read_status.usable()) return;
  const Measurement& measurement = row.sample.measurement;
  for (int i = 0; i < model::kOutputSize; ++i) {
    if (measurement.valid[i]) cells.set(i, measurement.values(i));
  }
}

bool estimate_usable(const LogRow& row) noexcept {
  return row.sample.tick.control_ran && row.sample.tick.est_status.usable();
}

void hardware_result(const LogRow& row, const Cells& cells) noexcept {
  const TickRecord& tick = row.sample.tick;
  cells.set(0, static_cast<double>(std::max(tick.read_status.code, tick.write_status.code)));
}

// The log's schema, in column order (docs/outputs.md).
constexpr std::array kColumns = {
    ColumnEntry{"t", Names::one, ColumnKind::real, false, &tick_value<&TickRecord::time_s>},
    ColumnEntry{"segment", Names::one, ColumnKind::text, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  cells.log.set_text(cells.first, reference::segment_name(row.sample.ref.segment));
                }},
    ColumnEntry{
        "ref_", Names::states, ColumnKind::real, false,
        [](const LogRow& row, const Cells& cells) noexcept { cells.vector(row.sample.ref.state); }},
    ColumnEntry{"meas_", Names::outputs, ColumnKind::real, false, &measured},
    ColumnEntry{"est_", Names::states, ColumnKind::real, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  if (estimate_usable(row)) cells.vector(row.sample.estimate.state);
                }},
    ColumnEntry{"est_", Names::parameters, ColumnKind::real, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  if (estimate_usable(row)) cells.vector(row.sample.estimate.parameters);
                }},
    ColumnEntry{"cmd_", Names::inputs, ColumnKind::real, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  cells.vector(row.sample.command.input);
                }},
    ColumnEntry{"cmd_mode", Names::one, ColumnKind::integer, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  cells.set(0, static_cast<double>(row.sample.command.mode));
                }},
    ColumnEntry{"est_result", Names::one, ColumnKind::integer, false,
                &control_result<&TickRecord::est_status>},
    ColumnEntry{"ctl_result", Names::one, ColumnKind::integer, false,
                &control_result<&TickRecord::ctl_status>},
    ColumnEntry{"hw_result", Names::one, ColumnKind::integer, false, &hardware_result},
    ColumnEntry{"fallback", Names::one, ColumnKind::integer, false,
                &tick_flag<&TickRecord::fell_back>},
    ColumnEntry{"cmd_source", Names::one, ColumnKind::integer, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  const TickRecord& tick = row.sample.tick;
                  if (tick.control_ran) cells.set(0, static_cast<double>(tick.command_source));
                }},
    ColumnEntry{"est_prepare_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::est_prepare_us>},
    ColumnEntry{"est_feedback_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::est_feedback_us>},
    ColumnEntry{"ctl_prepare_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::ctl_prepare_us>},
    ColumnEntry{"ctl_feedback_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::ctl_feedback_us>},
    ColumnEntry{"hw_read_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::read_us>},
    ColumnEntry{"hw_write_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::write_us>},
    ColumnEntry{"prepare_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::prepare_us>},
    ColumnEntry{"feedback_latency_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::latency_us>},
    ColumnEntry{"tick_compute_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::compute_us>},
    ColumnEntry{"jitter_us", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::jitter_us>},
    ColumnEntry{"overrun", Names::one, ColumnKind::integer, false,
                &tick_flag<&TickRecord::overran>},
    ColumnEntry{"deadline_miss", Names::one, ColumnKind::integer, false,
                &tick_flag<&TickRecord::deadline_missed>},
    ColumnEntry{"phase_deadline_miss", Names::one, ColumnKind::integer, false,
                &tick_flag<&TickRecord::phase_deadline_missed>},
    ColumnEntry{"sensor_age_s", Names::one, ColumnKind::real, false,
                &tick_value<&TickRecord::sensor_age_s>},
    ColumnEntry{"err_tractor_m", Names::one, ColumnKind::real, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  cells.set(0, row.sample.error.tractor_m);
                }},
    ColumnEntry{"err_trailer_m", Names::one, ColumnKind::real, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  cells.set(0, row.sample.error.trailer_m);
                }},
    ColumnEntry{"est_", Names::est_diag, ColumnKind::real, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  cells.span(row.est_diagnostics);
                }},
    ColumnEntry{"ctl_", Names::ctl_diag, ColumnKind::real, false,
                [](const LogRow& row, const Cells& cells) noexcept {
                  cells.span(row.ctl_diagnostics);
                }},
    ColumnEntry{
        "hw_", Names::hw_diag, ColumnKind::real, false,
        [](const LogRow& row, const Cells& cells) noexcept { cells.span(row.hw_diagnostics); }},
    ColumnEntry{
        "", Names::fb_diag, ColumnKind::real, false,
        [](const LogRow& row, const Cells& cells) noexcept { cells.span(row.fb_diagnostics); }},
    ColumnEntry{"true_", Names::states, ColumnKind::real, true,
                [](const LogRow& row, const Cells& cells) noexcept {
                  if (row.sample.truth != nullptr) cells.vector(row.sample.truth->state);
                }},
    ColumnEntry{"true_", Names::parameters, ColumnKind::real, true,
                [](const LogRow& row, const Cells& cells) noexcept {
                  if (row.sample.truth != nullptr) cells.vector(row.sample.truth->parameters);
                }},
};

/// The column names an entry stands for.
std::vector<std::string> names_of(const ColumnEntry& entry, const DiagnosticNames& diagnostics) {
  auto prefixed = [&](auto begin, auto end) {
    std::vector<std::string> names;
    for (auto name = begin; name != end; ++name) names.push_back(entry.name + std::string(*name));
    return names;
  };
  switch (entry.names) {
    case Names::one:
      return {entry.name};
    case Names::states:
      return prefixed(std::begin(model::kStateNames), std::end(model::kStateNames));
    case Names::outputs:
      return prefixed(std::begin(model::kOutputNames), std::end(model::kOutputNames));
    case Names::parameters:
      return prefixed(std::begin(model::kParameterNames), std::end(model::kParameterNames));
    case Names::inputs:
      return prefixed(std::begin(model::kInputNames), std::end(model::kInputNames));
    case Names::est_diag:
      return prefixed(diagnostics.estimator.begin(), diagnostics.estimator.end());
    case Names::ctl_diag:
      return prefixed(diagnostics.controller.begin(), diagnostics.controller.end());
    case Names::hw_diag:
      return prefixed(diagnostics.hardware.begin(), diagnostics.hardware.end());
    case Names::fb_diag:
      return diagnostics.fallbacks;
  }
  return {};
}

}  // namespace

std::vector<LogColumn> loop_log_columns(const DiagnosticNames& diagnostics, bool with_truth) {
  std::vector<LogColumn> columns;
  for (const ColumnEntry& entry : kColumns) {
    if (entry.truth_only && !with_truth) continue;
    for (std::string& name : names_of(entry, diagnostics)) {
      columns.push_back({std::move(name), entry.kind});
    }
  }
  return columns;
}

Status LoopLog::open(const std::filesystem::path& path, bool with_truth) {
  first_column_.assign(kColumns.size(), CsvLogWriter::npos);
  std::size_t next = 0;
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    if (kColumns[i].truth_only && !with_truth) continue;
    first_column_[i] = next;
    next += names_of(kColumns[i], diagnostics_).size();
  }
  Status opened = writer_.open(path, loop_log_columns(diagnostics_, with_truth));
  open_ = static_cast<bool>(opened);
  return opened;
}

bool LoopLog::write(const LogRow& row) noexcept {
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    if (first_column_[i] != CsvLogWriter::npos) kColumns[i].fill(row, {writer_, first_column_[i]});
  }
  return writer_.commit();
}

}  // namespace furrow::runtime
