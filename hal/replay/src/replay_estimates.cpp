#include "furrow/replay/replay_estimates.hpp"

#include <cmath>
#include <limits>

#include "furrow/replay/replay_columns.hpp"

namespace furrow::replay {

using runtime::Status;
using runtime::TickStatus;

namespace {
constexpr std::array<std::string_view, model::kStateSize + model::kParameterSize> kEstimateColumns =
    {"est_xt", "est_yt", "est_psit",  "est_xi",  "est_yi",  "est_psii",
     "est_v",  "est_mu", "est_kappa", "est_eta", "est_beta"};

/// An estimator that does not learn traction publishes mu = kappa = eta = 1 on every row
/// (docs/outputs.md); anything else was learnt, and controllers may use it.
bool learnt_traction(const RecordedLog& log, const std::array<std::size_t, 4>& columns) {
  for (std::size_t row = 0; row < log.rows(); ++row) {
    for (int i : {model::param::mu, model::param::kappa, model::param::eta}) {
      const double value = log.at(row, columns[static_cast<std::size_t>(i)]);
      if (!std::isnan(value) && value != 1.0) return true;
    }
  }
  return false;
}
}  // namespace

runtime::ParameterSchema ReplayEstimates::schema() {
  return replay_parameter_schema("Recorded log.csv whose est_* columns are published");
}

std::vector<runtime::ParameterIssue> ReplayEstimates::validate(
    const runtime::ParameterSet& parameters, const runtime::PluginContext& context) {
  (void)context;
  return replay_log_issues(parameters, kEstimateColumns);
}

Status ReplayEstimates::configure(const runtime::ParameterSet& parameters,
                                  const runtime::PluginContext& context) {
  const std::string name = context.instance_name.empty() ? "estimator" : context.instance_name;
  if (Status status = read_replay_log(parameters, name, kEstimateColumns, log_); !status) {
    return status;
  }
  state_columns_ = column_indices(log_, kEstimateStateColumns);
  parameter_columns_ = column_indices(log_, kEstimateParameterColumns);
  traction_estimated_ = learnt_traction(log_, parameter_columns_);
  row_ = RecordedLog::npos;
  return Status::ok();
}

TickStatus ReplayEstimates::feedback(const runtime::Measurement& measurement,
                                     const runtime::Command& previous_command,
                                     runtime::Estimate& estimate) noexcept {
  (void)previous_command;
  const std::size_t row = log_.row_at(measurement.time_s, row_ == RecordedLog::npos ? 0 : row_);
  if (row == RecordedLog::npos) return TickStatus::failed("replay_estimates: before the log");
  row_ = row;
  for (int i = 0; i < model::kStateSize; ++i) {
    estimate.state(i) = log_.at(row, state_columns_[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < model::kParameterSize; ++i) {
    estimate.parameters(i) = log_.at(row, parameter_columns_[static_cast<std::size_t>(i)]);
  }
  if (estimate.state.hasNaN() || estimate.parameters.hasNaN()) {
    return TickStatus::failed("replay_estimates: no estimate recorded on this row");
  }
  estimate.time_s = measurement.time_s;
  estimate.traction_estimated = traction_estimated_;
  return TickStatus::ok();
}

void ReplayEstimates::diagnostics(std::span<double> values) const noexcept {
  if (values.empty()) return;
  values[0] = row_ == RecordedLog::npos ? std::numeric_limits<double>::quiet_NaN()
                                        : static_cast<double>(log_.line_of(row_));
}

}  // namespace furrow::replay
