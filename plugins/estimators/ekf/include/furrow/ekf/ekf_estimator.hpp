#pragma once
// The "ekf" estimator plugin: the runtime's Estimator interface over the Ekf filter.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "furrow/ekf/ekf.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::ekf {

class EkfEstimator final : public runtime::Estimator {
 public:
  static runtime::ParameterSchema schema();
  /// read_options' issues, each at its key (what configure() refuses).
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context);

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  /// Starts from scratch: the next valid GNSS fix initialises the state.
  runtime::Status activate() override;
  void cleanup() noexcept override;

  runtime::TickStatus feedback(const runtime::Measurement& measurement,
                               const runtime::Command& previous_command,
                               runtime::Estimate& estimate) noexcept override;

  /// rejected_gnss, rejected_speed (cumulative counts), nis (GNSS group, last tick),
  /// nis_speed, gnss_used, speed_used (0/1, last tick), resets (cumulative non-finite resets),
  /// reinitialisations (cumulative restarts after repeated GNSS rejections), heading_std_rad,
  /// traction_projections (cumulative updates whose traction the bounds projected back).
  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

  /// The configured filter, or nullptr before configure / after cleanup.
  const Ekf* filter() const noexcept { return filter_ ? &*filter_ : nullptr; }

 private:
  /// sqrt(P) of the tractor heading: what the filter knows of psi^t (diagnostic).
  double heading_std_rad() const noexcept;

  std::optional<Ekf> filter_;
};

}  // namespace furrow::ekf
