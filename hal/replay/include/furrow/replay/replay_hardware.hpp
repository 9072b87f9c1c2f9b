#pragma once
// Hardware plugin "replay": serves a recorded log.csv's measurements (meas_* columns, an empty
// field = not valid) tick by tick at their recorded times, and its ground truth when the log
// has the true_* columns (a simulated run). Commands are accepted and not applied: the run is
// open loop, and the loop's own log records them next to the recorded ones.

#include <array>
#include <cstddef>

#include "furrow/replay/recorded_log.hpp"
#include "furrow/replay/replay_columns.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::replay {

class ReplayHardware final : public runtime::Hardware {
 public:
  static runtime::ParameterSchema schema();
  /// The log must read with the columns configure() needs.
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context) {
    (void)context;
    return replay_log_issues(parameters, kMeasurementColumns);
  }

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  runtime::Status activate() override;

  runtime::TickStatus read(double time_s, runtime::Measurement& measurement) noexcept override;
  runtime::TickStatus write(const runtime::Command& command) noexcept override;
  bool truth(runtime::TruthSample& sample) const noexcept override;

  /// hw_line: the log line served; hw_recorded_cmd_*: the command recorded on it.
  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

 private:
  RecordedLog log_;
  std::array<std::size_t, model::kOutputSize> measurement_columns_{};
  std::array<std::size_t, model::kInputSize> command_columns_{};
  std::array<std::size_t, model::kStateSize> truth_state_columns_{};
  std::array<std::size_t, model::kParameterSize> truth_parameter_columns_{};
  bool has_truth_ = false;
  std::size_t row_ = 0;
  bool served_ = false;
};

}  // namespace furrow::replay
