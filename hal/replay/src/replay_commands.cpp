#include "furrow/replay/replay_commands.hpp"

#include <cmath>
#include <limits>

#include "furrow/replay/replay_columns.hpp"

namespace furrow::replay {

using runtime::Status;
using runtime::TickStatus;

runtime::ParameterSchema ReplayCommands::schema() {
  return replay_parameter_schema("Recorded log.csv whose cmd_* columns are sent at their times");
}

Status ReplayCommands::configure(const runtime::ParameterSet& parameters,
                                 const runtime::PluginContext& context) {
  const std::string name = context.instance_name.empty() ? "controller" : context.instance_name;
  if (Status status = read_replay_log(parameters, name, kCommandColumns, log_); !status) {
    return status;
  }
  columns_ = column_indices(log_, kCommandColumns);
  row_ = RecordedLog::npos;
  return Status::ok();
}

TickStatus ReplayCommands::feedback(const runtime::ControlRequest& request,
                                    runtime::Command& command) noexcept {
  const std::size_t row = log_.row_at(request.time_s, row_ == RecordedLog::npos ? 0 : row_);
  if (row == RecordedLog::npos) return TickStatus::failed("replay_commands: before the log");
  row_ = row;
  for (int i = 0; i < model::kInputSize; ++i) {
    const double value = log_.at(row, columns_[static_cast<std::size_t>(i)]);
    if (std::isnan(value)) return TickStatus::failed("replay_commands: no command recorded");
    command.input(i) = value;
  }
  command.mode = runtime::CommandMode::run;
  return TickStatus::ok();
}

void ReplayCommands::diagnostics(std::span<double> values) const noexcept {
  if (values.empty()) return;
  values[0] = row_ == RecordedLog::npos ? std::numeric_limits<double>::quiet_NaN()
                                        : static_cast<double>(log_.line_of(row_));
}

}  // namespace furrow::replay
