#pragma once
// The "nmpc" controller: the paper's NMPC (eq. 9) solved by one Gauss-Newton real-time
// iteration per tick (or by Ipopt to convergence, for comparison).
//
// feedback(t_k): z_0 = (x_hat, the actuator positions from ActuatorObserver); if the estimate
// jumped far from the predicted
//   x_0 (or nothing is prepared yet) the guess is rebuilt by a feed-forward rollout from z_0 and
//   prepared; then one QP; u_k = u_prev + du_0. A failed or non-finite solve returns
//   TickStatus::failed and leaves the command untouched; the next tick starts from a fresh
//   rollout.
// prepare(t_{k+1}): shift the iterate, load the reference window at t_{k+1} and the latest
//   parameters (mu, kappa, eta, beta) from the estimate, linearise and build the QP.

#include <memory>
#include <optional>

#include "furrow/nmpc/actuator_observer.hpp"
#include "furrow/nmpc/nmpc_problem.hpp"
#include "furrow/nmpc/nmpc_settings.hpp"
#include "furrow/ocp/ipopt_ocp_solver.hpp"
#include "furrow/ocp/qp_recorder.hpp"
#include "furrow/ocp/rti_solver.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::nmpc {

class NmpcController final : public runtime::Controller {
 public:
  static runtime::ParameterSchema schema() { return nmpc_parameter_schema(); }
  /// read_settings_issues of the table for the run's period (what configure() refuses).
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context) {
    NmpcSettings settings;
    return read_settings_issues(parameters, context.period_s, settings);
  }

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  runtime::Status activate() override;
  /// Writes the recorded QPs (qp.record_file); throws std::runtime_error when that fails.
  void deactivate() override;
  void cleanup() noexcept override;

  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

  runtime::TickStatus feedback(const runtime::ControlRequest& request,
                               runtime::Command& command) noexcept override;
  runtime::TickStatus prepare(double next_time_s) noexcept override;

  const NmpcSettings& settings() const noexcept { return settings_; }
  /// The current iterate (predicted z and du), for tests and logs.
  const ocp::ShootingTrajectory& prediction() const noexcept;
  const ocp::OcpSolveResult& last_result() const noexcept { return last_result_; }
  /// How often the guess was rebuilt from the estimate (start, jump, failure).
  long reinitialisations() const noexcept { return reinitialisations_; }
  /// Ticks whose QP stopped at qp.max_time_us (usable or not).
  long qp_timeouts() const noexcept { return qp_timeouts_; }

 private:
  bool estimate_jumped(const AugmentedState& z0) const noexcept;
  void reinitialise(const reference::Reference& reference, double time_s,
                    const AugmentedState& z0) noexcept;
  runtime::TickStatus fail(std::string_view message) noexcept;
  runtime::Status open_qp_record(const NmpcSettings& settings, const ocp::RtiSolver* rti);

  NmpcSettings settings_{};
  runtime::PluginContext context_{};
  std::unique_ptr<NmpcProblem> problem_;
  std::unique_ptr<ocp::RtiSolver> rti_;
  std::unique_ptr<ocp::IpoptOcpSolver> ipopt_;
  ocp::ShootingTrajectory ipopt_iterate_;
  int shift_intervals_ = 1;
  ActuatorObserver actuators_;
  ocp::QpRecorder qp_recorder_;  ///< Open when qp.record_file is set.

  const reference::Reference* last_reference_ = nullptr;
  model::ParameterVector last_parameters_ = model::full_traction(0.0);
  bool guess_valid_ = false;  ///< The iterate is a usable warm start.
  ocp::OcpSolveResult last_result_{};
  int last_status_ = 0;
  long reinitialisations_ = 0;
  long qp_timeouts_ = 0;
};

}  // namespace furrow::nmpc
