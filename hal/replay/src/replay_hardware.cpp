#include "furrow/replay/replay_hardware.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "furrow/replay/replay_columns.hpp"

namespace furrow::replay {

using runtime::Status;
using runtime::TickStatus;

runtime::ParameterSchema ReplayHardware::schema() {
  return replay_parameter_schema(
      "Recorded log.csv whose meas_* columns are served at their recorded times (and true_* "
      "as ground truth when present)");
}

Status ReplayHardware::configure(const runtime::ParameterSet& parameters,
                                 const runtime::PluginContext& context) {
  const std::string name = context.instance_name.empty() ? "hardware" : context.instance_name;
  if (Status status = read_replay_log(parameters, name, kMeasurementColumns, log_); !status) {
    return status;
  }
  measurement_columns_ = column_indices(log_, kMeasurementColumns);
  command_columns_ = column_indices(log_, kCommandColumns);
  truth_state_columns_ = column_indices(log_, kTruthStateColumns);
  truth_parameter_columns_ = column_indices(log_, kTruthParameterColumns);
  auto present = [](const auto& indices) {
    return std::none_of(indices.begin(), indices.end(),
                        [](std::size_t i) { return i == RecordedLog::npos; });
  };
  // Truth only when the log has all of it: a field log has none, a sim log all.
  has_truth_ = present(truth_state_columns_) && present(truth_parameter_columns_);
  return Status::ok();
}

Status ReplayHardware::activate() {
  row_ = 0;
  served_ = false;
  return Status::ok();
}

TickStatus ReplayHardware::read(double time_s, runtime::Measurement& measurement) noexcept {
  const std::size_t row = log_.row_at(time_s, row_);
  if (row == RecordedLog::npos)
    return TickStatus::failed("replay: tick before the log's first row");
  if (served_ && row == row_) {
    // Nothing newer recorded: the log has ended or is sparser than the run's period.
    return TickStatus::degraded(row + 1 == log_.rows() ? "replay: the recorded log has ended"
                                                       : "replay: no newer row in the log");
  }
  row_ = row;
  served_ = true;
  measurement.time_s = log_.time_s(row);
  for (int i = 0; i < model::kOutputSize; ++i) {
    const double value = log_.at(row, measurement_columns_[static_cast<std::size_t>(i)]);
    measurement.valid[static_cast<std::size_t>(i)] = !std::isnan(value);
    measurement.values(i) = std::isnan(value) ? 0.0 : value;
  }
  return TickStatus::ok();
}

TickStatus ReplayHardware::write(const runtime::Command& command) noexcept {
  (void)command;  // Open loop: the recorded measurements do not depend on it.
  return TickStatus::ok();
}

bool ReplayHardware::truth(runtime::TruthSample& sample) const noexcept {
  if (!has_truth_) return false;
  for (int i = 0; i < model::kStateSize; ++i) {
    sample.state(i) = log_.at(row_, truth_state_columns_[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < model::kParameterSize; ++i) {
    sample.parameters(i) = log_.at(row_, truth_parameter_columns_[static_cast<std::size_t>(i)]);
  }
  return true;
}

std::vector<std::string> ReplayHardware::diagnostic_names() const {
  return {"line", "recorded_cmd_delta_t", "recorded_cmd_delta_i", "recorded_cmd_hp"};
}

void ReplayHardware::diagnostics(std::span<double> values) const noexcept {
  if (values.size() < 4) return;
  values[0] =
      served_ ? static_cast<double>(log_.line_of(row_)) : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < command_columns_.size(); ++i) {
    const std::size_t column = command_columns_[i];
    values[i + 1] = served_ && column != RecordedLog::npos
                        ? log_.at(row_, column)
                        : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace furrow::replay
