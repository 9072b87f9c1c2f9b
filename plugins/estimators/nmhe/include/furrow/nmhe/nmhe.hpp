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
#include "furrow/nmhe/arrival_forgetting.hpp"
#include "furrow/nmhe/gnss_gate.hpp"
#include "furrow/nmhe/learnt_traction.hpp"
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
  long rejected_gnss = 0;         ///< Cumulative: fixes refused by the innovation gate.
  long reinitialisations = 0;     ///< Cumulative: restarts after repeated rejections.
  double nis = 0.0;               ///< NIS of the last fix against the prediction (0: none).
  int gnss_used = 0;              ///< 1 when the last feedback fused a GNSS fix.
  /// Standard deviation of the newest node's tractor heading given the window: large at rest,
  /// where nothing but the antenna pair (0.2 m apart in the forward layout) shows the heading.
  double heading_std_rad = 0.0;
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
  enum class FixVerdict { none, used, rejected, restart };

  /// Opens the window on `measurement`'s fix; `keep` (a restart) carries the heading, speed
  /// and traction over from the last estimate, nullptr starts as at the first fix.
  void start(const runtime::Measurement& measurement, const runtime::Estimate* keep) noexcept;
  /// The innovation gate on the newest fix (after set_newest_interval); clears the GNSS
  /// weights of a refused fix.
  FixVerdict gate_fix() noexcept;
  /// Counts a refused fix into the run of agreeing refusals; true when the window should restart.
  bool refusal_restarts() noexcept;
  /// The arrival cost's process noise for the coming shift (ArrivalForgetting); returns the
  /// excitation it used (all 1 when it does not apply).
  Excitation set_forgetting() noexcept;
  /// Before the shift: the window's kappa and eta into learnt_, as far as `excitation` says
  /// the data showed them.
  void learn_traction(const Excitation& excitation) noexcept;
  /// After the shift: a traction parameter whose excitation has just fallen below
  /// kHoldExcitation is held with the window's variance: kappa and eta at what was learnt of
  /// them (learnt_; the window's estimate before anything was), mu at the window's estimate.
  /// kappa or eta excited on new ground (relearn_) get the prior variance relearn_variance.
  void hold_unexcited(const Excitation& excitation) noexcept;
  /// A held eta's prior relaxes towards an excited kappa (unexcited_eta_follows_kappa_s).
  void let_unexcited_eta_follow_kappa() noexcept;
  void fill_node_data(const runtime::Measurement& measurement) noexcept;
  void fill_interval_data(const runtime::Measurement& measurement) noexcept;
  void publish(runtime::Estimate& estimate, double time_s) noexcept;
  /// Counters, the published estimate and the tick's status after the QP.
  /// The diagnostics of a completed window (the QP's KKT residual, its cost, the arrival cost).
  void record_window(const ocp::OcpSolveResult& window) noexcept;
  runtime::TickStatus conclude(const ocp::OcpSolveResult& result, FixVerdict verdict, double time_s,
                               runtime::Estimate& estimate) noexcept;

  NmheOptions options_;
  model::VehicleConstants constants_;
  ocp::Rk4Integrator<ocp::VehicleKinematics> integrator_;
  ocp::MheAugmentedDynamics dynamics_;
  std::unique_ptr<ocp::MheRtiSolver> solver_;
  std::unique_ptr<ArrivalForgetting> forgetting_;
  GnssGate gate_;
  Eigen::VectorXd process_noise_;  ///< Scratch for set_forgetting().
  /// Refused fixes in a row whose innovations agree with each other (gate_fix()).
  int consecutive_rejections_ = 0;
  Eigen::Vector4d last_refused_innovation_ = Eigen::Vector4d::Zero();
  bool held_[3] = {false, false, false};  ///< mu, kappa, eta held by hold_unexcited().
  /// kappa, eta: what the curves taught them. mu's excitation falls only when the fixes go or
  /// the vehicle stops, after data that showed it fully: it is held at the window's value.
  LearntTraction learnt_[2];
  /// The mu of the ground learnt_ describes (its first window's); a mu further than
  /// 0.1 from it is new ground, and learnt_ starts again.
  double learnt_ground_mu_ = 0.0;
  /// kappa, eta: the ground changed since they were last excited; hold_unexcited() opens their
  /// prior at the next shift whose data excites them.
  bool relearn_[2] = {false, false};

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
