#pragma once
// The log.csv columns replay reads (docs/outputs.md), in the order of the signal vectors
// they fill, and the one parameter every replay plugin takes.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/model/vehicle_layout.hpp"
#include "furrow/replay/recorded_log.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::replay {

inline constexpr std::array<std::string_view, model::kOutputSize> kMeasurementColumns = {
    "meas_xt",      "meas_yt",      "meas_xi", "meas_yi",  "meas_v",
    "meas_delta_t", "meas_delta_i", "meas_hp", "meas_beta"};
inline constexpr std::array<std::string_view, model::kInputSize> kCommandColumns = {
    "cmd_delta_t", "cmd_delta_i", "cmd_hp"};
inline constexpr std::array<std::string_view, model::kStateSize> kEstimateStateColumns = {
    "est_xt", "est_yt", "est_psit", "est_xi", "est_yi", "est_psii", "est_v"};
inline constexpr std::array<std::string_view, model::kParameterSize> kEstimateParameterColumns = {
    "est_mu", "est_kappa", "est_eta", "est_beta"};
inline constexpr std::array<std::string_view, model::kStateSize> kTruthStateColumns = {
    "true_xt", "true_yt", "true_psit", "true_xi", "true_yi", "true_psii", "true_v"};
inline constexpr std::array<std::string_view, model::kParameterSize> kTruthParameterColumns = {
    "true_mu", "true_kappa", "true_eta", "true_beta"};

/// The parameter of every replay plugin: `log_path`, the recorded log.csv. The core resolves
/// a `*_path` parameter against the file that sets it and refuses a missing file (check too).
runtime::ParameterSchema replay_parameter_schema(const std::string& doc);

/// Column indices of `names` in `log` (each npos when absent).
template <std::size_t N>
std::array<std::size_t, N> column_indices(const RecordedLog& log,
                                          const std::array<std::string_view, N>& names) {
  std::array<std::size_t, N> indices{};
  for (std::size_t i = 0; i < N; ++i) indices[i] = log.index_of(names[i]);
  return indices;
}

/// Reads the log named by the `log_path` parameter, requiring `t` and `columns`; the error
/// starts with the instance name.
template <std::size_t N>
runtime::Status read_replay_log(const runtime::ParameterSet& parameters,
                                const std::string& instance_name,
                                const std::array<std::string_view, N>& columns, RecordedLog& log) {
  runtime::Status status =
      RecordedLog::read(parameters.string("log_path"), std::span(columns), log);
  if (!status) return runtime::Status::error(instance_name + ".log_path: " + status.message());
  return status;
}

/// The validate hook of every replay plugin: the log named by `log_path` must read with `t`
/// and `columns` (a malformed log is refused by `furrow check`, at its line and column).
template <std::size_t N>
std::vector<runtime::ParameterIssue> replay_log_issues(
    const runtime::ParameterSet& parameters, const std::array<std::string_view, N>& columns) {
  RecordedLog log;
  const runtime::Status status =
      RecordedLog::read(parameters.string("log_path"), std::span(columns), log);
  if (status) return {};
  return {{"log_path", status.message()}};
}

}  // namespace furrow::replay
