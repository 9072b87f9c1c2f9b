#include "furrow/nmhe/nmhe_estimator.hpp"

#include <cstddef>
#include <exception>
#include <string>

#include "furrow/nmhe/nmhe_parameters.hpp"

namespace furrow::nmhe {

namespace {
constexpr const char* kDiagnosticNames[] = {"status",
                                            "qp_iterations",
                                            "kkt_residual",
                                            "arrival_cost",
                                            "cost",
                                            "measured_nodes",
                                            "failed_qps",
                                            "arrival_updates_kept",
                                            "backend_qp_solves",
                                            "rejected_gnss",
                                            "nis",
                                            "gnss_used",
                                            "reinitialisations",
                                            "heading_std_rad"};
constexpr std::size_t kDiagnosticCount = std::size(kDiagnosticNames);
}  // namespace

runtime::ParameterSchema NmheEstimator::schema() {
  return nmhe_parameter_schema();
}

std::vector<runtime::ParameterIssue> NmheEstimator::validate(
    const runtime::ParameterSet& parameters, const runtime::PluginContext& context) {
  NmheOptions options;
  return read_options(parameters, context.period_s, options);
}

runtime::Status NmheEstimator::configure(const runtime::ParameterSet& parameters,
                                         const runtime::PluginContext& context) {
  nmhe_.reset();
  NmheOptions options;
  runtime::Status read =
      runtime::issues_status("nmhe", read_options(parameters, context.period_s, options));
  if (!read) return read;
  try {
    nmhe_ = std::make_unique<Nmhe>(options, context.vehicle);
  } catch (const std::exception& error) {
    return runtime::Status::error(std::string("nmhe: ") + error.what());
  }
  return runtime::Status::ok();
}

runtime::Status NmheEstimator::activate() {
  if (!nmhe_) return runtime::Status::error("nmhe: activate before a successful configure");
  nmhe_->reset();
  return runtime::Status::ok();
}

void NmheEstimator::cleanup() noexcept {
  nmhe_.reset();
}

runtime::TickStatus NmheEstimator::feedback(const runtime::Measurement& measurement,
                                            const runtime::Command& /*previous_command*/,
                                            runtime::Estimate& estimate) noexcept {
  // The measured actuator positions in y_k are the input measurements; the command is not used.
  if (!nmhe_) return runtime::TickStatus::failed("nmhe not configured");
  return nmhe_->feedback(measurement, estimate);
}

runtime::TickStatus NmheEstimator::prepare() noexcept {
  if (!nmhe_) return runtime::TickStatus::failed("nmhe not configured");
  return nmhe_->prepare();
}

std::vector<std::string> NmheEstimator::diagnostic_names() const {
  return {std::begin(kDiagnosticNames), std::end(kDiagnosticNames)};
}

void NmheEstimator::diagnostics(std::span<double> values) const noexcept {
  const NmheCounters c = nmhe_ ? nmhe_->counters() : NmheCounters{};
  const double all[kDiagnosticCount] = {static_cast<double>(c.last_status),
                                        static_cast<double>(c.qp_iterations),
                                        c.kkt_residual,
                                        c.arrival_cost,
                                        c.cost,
                                        static_cast<double>(c.measured_nodes),
                                        static_cast<double>(c.failed_qps),
                                        static_cast<double>(c.arrival_updates_kept),
                                        static_cast<double>(c.backend_qp_solves),
                                        static_cast<double>(c.rejected_gnss),
                                        c.nis,
                                        static_cast<double>(c.gnss_used),
                                        static_cast<double>(c.reinitialisations),
                                        c.heading_std_rad};
  for (std::size_t i = 0; i < values.size() && i < kDiagnosticCount; ++i) values[i] = all[i];
}

}  // namespace furrow::nmhe
