#pragma once
// The paper's nonlinear moving horizon estimator (Sec. III-A, eq. 7) on the OCP engine:
// eq. (1) integrated by the engine's RK4 with AutoDiff sensitivities, traction (mu, kappa, eta)
// as window-constant augmented states, the drawbar angle beta per interval (or window-constant,
// see DrawbarModel), the measured actuator positions as measurements of the input decision
// variables, and one Gauss-Newton real-time iteration per sample (MheRtiSolver).
//
// Tick: feedback(y_k) inserts the newest measurement and solves one QP; the estimate is the
// window's last node (time t_k). prepare() then shifts the window (arrival-cost update),
// predicts the new last node, integrates and assembles the next QP. Both are noexcept and
// allocate nothing. A failed QP returns TickStatus::failed and republishes the last good
// estimate; estimates always lie within the bounds.

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/nmhe/nmhe_options.hpp"
#include "furrow/ocp/mhe_augmented_dynamics.hpp"
#include "furrow/ocp/mhe_rti_solver.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"
#include "furrow/runtime/signals.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::nmhe {

/// What the last ticks did, for the plugin's diagnostics.
struct NmheCounters {
  int last_status = -1;           ///< TickCode of the last feedback (-1 before the first).
  int qp_iterations = 0;          ///< Interior-point iterations of the last QP (0: recursion).
  double kkt_residual = 0.0;      ///< Of the last QP.
  double arrival_cost = 0.0;      ///< ||z_0 - z_bar||^2_P at the last solution.
  double cost = 0.0;              ///< Objective at the last solution.
  int measured_nodes = 0;         ///< Nodes of the window that hold a measurement.
  long failed_qps = 0;            ///< Cumulative.
  long arrival_updates_kept = 0;  ///< Cumulative: arrival updates refused (non-finite).
  long backend_qp_solves = 0;     ///< Cumulative: QPs with an active bound before node N.
  double feedback_time_s = 0.0;   ///< Wall time of the last QP solve.
};

class Nmhe {
 public:
  /// `options` must be valid (validate()); throws std::invalid_argument otherwise.
  Nmhe(const NmheOptions& options, const model::VehicleConstants& constants);
  /// With a given QP backend in place of options.qp_solver's (tests inject failures this way).
  Nmhe(const NmheOptions& options, const model::VehicleConstants& constants,
       std::unique_ptr<ocp::OcpQpSolver> qp_backend);
  Nmhe(const Nmhe&) = delete;
  Nmhe& operator=(const Nmhe&) = delete;

  /// Forget everything; the next measurement with a GNSS fix starts the window.
  void reset() noexcept;

  runtime::TickStatus feedback(const runtime::Measurement& measurement,
                               runtime::Estimate& estimate) noexcept;
  runtime::TickStatus prepare() noexcept;

  bool started() const noexcept { return started_; }
  const NmheCounters& counters() const noexcept { return counters_; }
  const NmheOptions& options() const noexcept { return options_; }
  const ocp::MheRtiSolver& solver() const noexcept { return *solver_; }
  int intervals() const noexcept { return solver_->horizon(); }
  /// Index of mu, kappa, eta (and beta when window-constant) in the augmented state.
  int state_index_of_parameter(int parameter) const noexcept;

 private:
  void start(const runtime::Measurement& measurement) noexcept;
  void fill_node_data(const runtime::Measurement& measurement) noexcept;
  void fill_interval_data(const runtime::Measurement& measurement) noexcept;
  void publish(runtime::Estimate& estimate, double time_s) noexcept;

  NmheOptions options_;
  model::VehicleConstants constants_;
  ocp::Rk4Integrator<ocp::VehicleKinematics> integrator_;
  ocp::MheAugmentedDynamics dynamics_;
  std::unique_ptr<ocp::MheRtiSolver> solver_;

  // Which measurement feeds which residual.
  Eigen::VectorXi node_outputs_;      ///< Output index of each node residual row.
  Eigen::VectorXi interval_outputs_;  ///< Output index of each augmented input.
  Eigen::VectorXd output_weight_;     ///< sigma^-2 per output (paper's H).
  Eigen::VectorXd initial_weight_;    ///< Arrival weight at the start (D_update mapped).

  Eigen::VectorXd node_measurement_;
  Eigen::VectorXd node_weight_;
  Eigen::VectorXd interval_measurement_;
  Eigen::VectorXd interval_weight_;
  Eigen::VectorXd state_guess_;
  Eigen::VectorXd input_guess_;
  Eigen::MatrixXd arrival_weight_;
  runtime::Measurement previous_measurement_{};

  bool started_ = false;
  bool prepare_pending_ = false;
  runtime::Estimate last_good_{};
  NmheCounters counters_{};
};

}  // namespace furrow::nmhe
