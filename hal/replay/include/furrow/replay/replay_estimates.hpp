#pragma once
// Estimator plugin "replay_estimates": publishes the estimates a log.csv recorded (est_*
// columns) at the measurement's time, so any controller can be run on recorded estimates.

#include <array>
#include <cstddef>

#include "furrow/replay/recorded_log.hpp"
#include "furrow/replay/replay_columns.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::replay {

class ReplayEstimates final : public runtime::Estimator {
 public:
  static runtime::ParameterSchema schema();
  /// The log must read with the columns configure() needs.
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context);

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  runtime::TickStatus feedback(const runtime::Measurement& measurement,
                               const runtime::Command& previous_command,
                               runtime::Estimate& estimate) noexcept override;

  /// est_line: the log line whose estimate was published.
  std::vector<std::string> diagnostic_names() const override { return {"line"}; }
  void diagnostics(std::span<double> values) const noexcept override;

 private:
  RecordedLog log_;
  std::array<std::size_t, model::kStateSize> state_columns_{};
  std::array<std::size_t, model::kParameterSize> parameter_columns_{};
  bool traction_estimated_ = false;
  std::size_t row_ = RecordedLog::npos;
};

}  // namespace furrow::replay
