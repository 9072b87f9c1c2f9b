#include "furrow/ekf/ekf_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "furrow/ekf/ekf_parameters.hpp"

namespace furrow::ekf {

namespace {
constexpr const char* kDiagnosticNames[] = {
    "rejected_gnss",   "rejected_speed",      "nis",    "nis_speed",
    "gnss_used",       "speed_used",          "resets", "reinitialisations",
    "heading_std_rad", "traction_projections"};
constexpr std::size_t kDiagnosticCount = std::size(kDiagnosticNames);
}  // namespace

runtime::ParameterSchema EkfEstimator::schema() {
  return ekf_parameter_schema();
}

std::vector<runtime::ParameterIssue> EkfEstimator::validate(const runtime::ParameterSet& parameters,
                                                            const runtime::PluginContext& context) {
  EkfOptions options;
  return read_options(parameters, context.period_s, options);
}

runtime::Status EkfEstimator::configure(const runtime::ParameterSet& parameters,
                                        const runtime::PluginContext& context) {
  filter_.reset();
  EkfOptions options;
  runtime::Status read =
      runtime::issues_status("ekf", read_options(parameters, context.period_s, options));
  if (!read) return read;
  filter_.emplace(options, context.vehicle);
  return runtime::Status::ok();
}

runtime::Status EkfEstimator::activate() {
  if (!filter_) return runtime::Status::error("ekf: activate before a successful configure");
  filter_->reset();
  return runtime::Status::ok();
}

void EkfEstimator::cleanup() noexcept {
  filter_.reset();
}

runtime::TickStatus EkfEstimator::feedback(const runtime::Measurement& measurement,
                                           const runtime::Command& previous_command,
                                           runtime::Estimate& estimate) noexcept {
  if (!filter_) return runtime::TickStatus::failed("ekf not configured");
  return filter_->feedback(measurement, previous_command, estimate);
}

std::vector<std::string> EkfEstimator::diagnostic_names() const {
  return {std::begin(kDiagnosticNames), std::end(kDiagnosticNames)};
}

double EkfEstimator::heading_std_rad() const noexcept {
  // At rest the heading is unobservable: the two antennas are 0.2 m apart in the forward
  // layout (0.2 rad of noise) and the track does not move, so this stays near its initial
  // 0.5 rad until the vehicle drives; 0 before the first fix.
  if (!filter_ || !filter_->initialised()) return 0.0;
  const double variance = filter_->covariance()(model::state::psit, model::state::psit);
  return std::sqrt(std::max(0.0, variance));
}

void EkfEstimator::diagnostics(std::span<double> values) const noexcept {
  const EkfCounters counters = filter_ ? filter_->counters() : EkfCounters{};
  const double all[kDiagnosticCount] = {static_cast<double>(counters.rejected_gnss),
                                        static_cast<double>(counters.rejected_speed),
                                        counters.nis_gnss,
                                        counters.nis_speed,
                                        counters.gnss_used ? 1.0 : 0.0,
                                        counters.speed_used ? 1.0 : 0.0,
                                        static_cast<double>(counters.resets),
                                        static_cast<double>(counters.reinitialisations),
                                        heading_std_rad(),
                                        static_cast<double>(counters.projections)};
  for (std::size_t i = 0; i < values.size() && i < kDiagnosticCount; ++i) values[i] = all[i];
}

}  // namespace furrow::ekf
