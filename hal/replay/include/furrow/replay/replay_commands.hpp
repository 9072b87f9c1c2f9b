#pragma once
// Controller plugin "replay_commands": sends the commands a log.csv recorded (cmd_* columns)
// at their recorded times. With hardware "replay" it gives an estimator exactly the inputs the
// recorded vehicle received, so any estimator can be run on recorded data.

#include <array>
#include <cstddef>

#include "furrow/replay/recorded_log.hpp"
#include "furrow/replay/replay_columns.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::replay {

class ReplayCommands final : public runtime::Controller {
 public:
  static runtime::ParameterSchema schema();
  /// The log must read with the columns configure() needs.
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context) {
    (void)context;
    return replay_log_issues(parameters, kCommandColumns);
  }

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  runtime::TickStatus feedback(const runtime::ControlRequest& request,
                               runtime::Command& command) noexcept override;

  /// ctl_line: the log line whose command was sent.
  std::vector<std::string> diagnostic_names() const override { return {"line"}; }
  void diagnostics(std::span<double> values) const noexcept override;

 private:
  RecordedLog log_;
  std::array<std::size_t, model::kInputSize> columns_{};
  std::size_t row_ = RecordedLog::npos;
};

}  // namespace furrow::replay
