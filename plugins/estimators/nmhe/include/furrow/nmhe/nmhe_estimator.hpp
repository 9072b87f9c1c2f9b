#pragma once
// The "nmhe" estimator plugin: the runtime's Estimator interface over the Nmhe estimator.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "furrow/nmhe/nmhe.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::nmhe {

class NmheEstimator final : public runtime::Estimator {
 public:
  static runtime::ParameterSchema schema();
  /// read_options' issues for the run's period, each at its key (what configure() refuses).
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context);

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  /// Starts from scratch: the next measurement with a GNSS fix opens the window.
  runtime::Status activate() override;
  void cleanup() noexcept override;

  runtime::TickStatus feedback(const runtime::Measurement& measurement,
                               const runtime::Command& previous_command,
                               runtime::Estimate& estimate) noexcept override;
  runtime::TickStatus prepare() noexcept override;

  /// status (TickCode of the last feedback, -1 before the first), qp_iterations,
  /// kkt_residual, arrival_cost, cost, measured_nodes, failed_qps, arrival_updates_kept,
  /// backend_qp_solves, rejected_gnss, nis, gnss_used, reinitialisations, heading_std_rad
  /// (docs/nmhe.md, "Statuses").
  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

  const Nmhe* estimator() const noexcept { return nmhe_ ? nmhe_.get() : nullptr; }

 private:
  std::unique_ptr<Nmhe> nmhe_;
};

}  // namespace furrow::nmhe
