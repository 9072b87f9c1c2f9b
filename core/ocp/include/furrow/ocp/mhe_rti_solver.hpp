#pragma once
// Gauss-Newton real-time iteration for moving horizon estimation on the OCP engine's shooting
// QP (OcpQp with a free initial state, any OcpQpSolver), with the same split as RtiSolver:
//
//   min  ||z_0 - z_bar||^2_Pi + sum_{k=0..N} ||C z_k - y_k||^2_{W_k} + sum_{k<N} ||w_k -
//   m_k||^2_{V_k} s.t. z_{k+1} = F(z_k, w_k),  z_lower <= z_k <= z_upper,  w_lower <= w_k <=
//   w_upper
//
// z: (augmented) state at the N+1 nodes, w: (augmented) input on the N intervals, y_k / m_k
// the node and interval measurements with diagonal weights W_k, V_k (0 = missing: that residual
// drops out). The arrival cost is an MheArrivalCost, updated whenever a measured node leaves.
//
//   prepare()   integrate every interval with sensitivities, assemble the QP in deltas with
//               every cost term except the newest node's and the newest interval's data, and
//               (MheRtiOptions::prepared_recursion) eliminate every stage those terms do not
//               touch by an information-filter recursion (MheRecursiveQp), including the
//               factorisations of the newest interval and node for the weights the last
//               feedback() had;
//   set_newest_node() / set_newest_interval(), then feedback(): add those terms and solve the
//               QP for node N and interval N-1 (vector work; the factorisations again only
//               where the weights changed, e.g. a GNSS fix lost or refused); z_N is the
//               estimate at t_k. When every bounded component is one the dynamics carry
//               unchanged from node to node (so that node N's bounds are every node's) the
//               rest of the window is left to complete_window(), which prepare() and shift()
//               call first: the smoother back to node 0, the multipliers, the KKT acceptance
//               test and the full step. Otherwise (or with defer_window_completion false)
//               feedback() does it all at once. The QP is solved by the recursion (exact
//               unless a bound other than node N's is active) and by the QP backend only where
//               that cannot;
//   shift()     drop node 0 (updating the arrival cost once the window is full), move every
//               node one interval back and predict the new last node (linearising its interval
//               once, for the prediction and for the next prepare()).
//
// Start: initialize() fills every node with one guess and marks all but the newest node as
// padding. A padded interval is the identity z_{k+1} = z_k with its input out of the problem,
// so the window behaves as if it began at its first measured node (it "grows" until full
// while the QP keeps its size), and the arrival cost acts on that node unchanged.
// Construction allocates everything; the tick calls allocate nothing and never throw.

#include <Eigen/Core>
#include <chrono>
#include <memory>
#include <vector>

#include "furrow/ocp/discrete_dynamics.hpp"
#include "furrow/ocp/mhe_arrival_cost.hpp"
#include "furrow/ocp/mhe_recursive_qp.hpp"
#include "furrow/ocp/ocp_qp.hpp"
#include "furrow/ocp/ocp_solve_result.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "furrow/ocp/shooting_trajectory.hpp"

namespace furrow::ocp {

struct MheRtiOptions {
  /// Added to every measured interval's Hessian diagonal (R must be positive definite even
  /// where an input measurement is missing).
  double input_regularization = 1e-8;
  /// Solve the QP by the recursion prepared in prepare(), falling back to the QP backend when a
  /// bound other than the newest node's is active; false: always the backend (the recursion is
  /// still prepared, for predict_newest()).
  bool prepared_recursion = true;
  /// Let feedback() return once node N is solved and leave the rest of the window to
  /// complete_window() where that gives the same node N (see above); false: feedback()
  /// completes the window itself.
  bool defer_window_completion = true;
};

class MheRtiSolver {
 public:
  /// `dynamics` (parameter_size() may be anything: an empty parameter vector is passed) must
  /// outlive the solver. output_map: ny x nz. Throws std::invalid_argument for a null backend,
  /// a horizon < 1, mismatched sizes or a negative regularisation.
  MheRtiSolver(DiscreteDynamics& dynamics, int horizon, Eigen::MatrixXd output_map,
               std::unique_ptr<OcpQpSolver> qp_solver, const QpSolverOptions& qp_options,
               MheArrivalCostOptions arrival_options, const MheRtiOptions& options = {});

  int horizon() const noexcept { return horizon_; }
  int state_size() const noexcept { return nz_; }
  int input_size() const noexcept { return nw_; }
  int output_size() const noexcept { return ny_; }

  /// Box bounds of every node / interval (+-kInfinity where unbounded). Setup-time.
  Eigen::VectorXd state_lower;
  Eigen::VectorXd state_upper;
  Eigen::VectorXd input_lower;
  Eigen::VectorXd input_upper;

  /// Every node = state_guess (clamped), every input = input_guess (clamped), all data
  /// cleared, only node N counts as measured; arrival cost (arrival_state, arrival_weight).
  void initialize(const Eigen::Ref<const Eigen::VectorXd>& state_guess,
                  const Eigen::Ref<const Eigen::VectorXd>& input_guess,
                  const Eigen::Ref<const Eigen::VectorXd>& arrival_state,
                  const Eigen::Ref<const Eigen::MatrixXd>& arrival_weight) noexcept;

  PrepareResult prepare() noexcept;
  /// y_N and the diagonal of W_N (ny each).
  void set_newest_node(const Eigen::Ref<const Eigen::VectorXd>& measurement,
                       const Eigen::Ref<const Eigen::VectorXd>& weight) noexcept;
  /// m_{N-1} and the diagonal of V_{N-1} (nw each); ignored while interval N-1 is padding.
  void set_newest_interval(const Eigen::Ref<const Eigen::VectorXd>& measurement,
                           const Eigen::Ref<const Eigen::VectorXd>& weight) noexcept;
  /// After set_newest_interval() (optional, before feedback()): node N as predicted by every
  /// term of the window except node N's own measurement, for an innovation test on it. False
  /// when the prepared recursion does not apply (then there is no prediction this tick).
  bool predict_newest() noexcept;
  /// The last predict_newest()'s state z_N + dz_N and covariance (Gaussian units: the cost is
  /// -2 log p, so the QP's inverse Hessian M gives 2 M).
  const Eigen::VectorXd& predicted_state() const noexcept { return predicted_state_; }
  const Eigen::MatrixXd& predicted_covariance() const noexcept { return predicted_covariance_; }
  /// Needs a prepare() since the last feedback(). A failed QP leaves the iterate untouched.
  /// When the window's completion is deferred (window_pending() after it) only z_N and
  /// w_{N-1} of the iterate are new, and the result's kkt_residual and cost are NaN:
  /// complete_window() gives them.
  OcpSolveResult feedback() noexcept;
  /// The rest of a deferred feedback(): every other node and interval of the step, the KKT
  /// acceptance test, the objective. Should the test fail (numerical trouble, never seen on
  /// the NMHE's data) the backend solves the QP and its step replaces the published node N's
  /// (counted in late_corrections()). Without a pending window: the last completed result.
  OcpSolveResult complete_window() noexcept;
  /// A deferred feedback() has not been completed yet: iterate() is new at z_N and w_{N-1} only.
  bool window_pending() const noexcept { return window_pending_; }
  /// Covariance of node N after the last feedback() (Gaussian units): the recursion's, given
  /// every term of the window; the prediction's when only the backend ran; zero before.
  const Eigen::MatrixXd& newest_covariance() const noexcept { return newest_covariance_; }
  /// The arrival cost's process-noise covariance for the next shift() becomes diag(variance).
  void set_arrival_process_noise(const Eigen::Ref<const Eigen::VectorXd>& variance) noexcept {
    arrival_.set_process_noise_variance(variance);
  }
  /// MheArrivalCost::anchor on the current arrival cost (after shift(), before prepare()).
  void anchor_arrival(int index, double value, double variance) noexcept {
    arrival_.anchor(index, value, variance);
  }
  /// Diagonal of W_k as set (0 where node k's output was missing or refused).
  const Eigen::VectorXd& node_weight(int node) const noexcept { return node_weight_[node]; }
  /// Moves the window; returns how the arrival cost fared (updated while it was padding).
  ArrivalUpdateStatus shift() noexcept;

  const ShootingTrajectory& iterate() const noexcept { return iterate_; }
  /// z_N: the estimate at the newest node.
  const Eigen::VectorXd& newest_state() const noexcept { return iterate_.x[horizon_]; }
  /// w_{N-1}: the estimate over the newest interval.
  const Eigen::VectorXd& newest_input() const noexcept { return iterate_.u[horizon_ - 1]; }
  /// Index of the oldest measured node (N right after initialize(), 0 once the window is full).
  int first_measured_node() const noexcept { return first_measured_; }
  bool window_full() const noexcept { return first_measured_ == 0; }
  const MheArrivalCost& arrival_cost() const noexcept { return arrival_; }
  /// ||z_0 - z_bar||^2_Pi at the current iterate.
  double arrival_cost_value() const noexcept { return arrival_.value(iterate_.x[0]); }
  const OcpQp& qp() const noexcept { return qp_; }
  const QpSolveReport& last_qp_report() const noexcept { return last_report_; }
  /// Whether the last feedback() solved its QP with the backend (not the prepared recursion).
  bool last_solve_used_backend() const noexcept { return last_used_backend_; }
  /// QPs the backend solved since construction (in feedback() or complete_window()).
  long backend_solves() const noexcept { return backend_solves_; }
  /// complete_window() calls whose recursion step failed the acceptance test after node N was
  /// published (each also counts as a backend solve).
  long late_corrections() const noexcept { return late_corrections_; }

 private:
  void assemble_node_hessian(int node, const Eigen::VectorXd& weight) noexcept;
  void assemble_node_gradient(int node) noexcept;
  void assemble_node_cost(int node) noexcept;
  void assemble_interval_hessian(int interval, const Eigen::VectorXd& weight) noexcept;
  void assemble_interval_gradient(int interval) noexcept;
  void assemble_interval_cost(int interval) noexcept;
  void linearize_interval(int interval) noexcept;
  /// Q_N, R_{N-1} for the expected weights, the recursion and its newest factorisations.
  void prepare_newest_terms() noexcept;
  /// Whether node N's bounds imply every node's and no input is bounded (see above).
  bool bounds_carried() const noexcept;
  /// R_{N-1} (Q_N) and its factorisation for the weights set now, where they changed, and
  /// r_{N-1} (q_N) for the data.
  void refresh_newest_interval() noexcept;
  void refresh_newest_node() noexcept;
  /// Node N's and interval N-1's step by the recursion into qp_solution_; false: not solved.
  bool solve_newest_by_recursion() noexcept;
  /// The rest of the recursion's solution into last_report_ and qp_solution_, accepted by the
  /// KKT residual; false: use the backend.
  bool complete_by_recursion() noexcept;
  void update_newest_covariance() noexcept;
  /// The deferred feedback's step at node N and interval N-1.
  OcpSolveResult publish_newest(std::chrono::steady_clock::time_point start) noexcept;
  /// qp_solution_ (per last_report_) added to the iterate, clamped; node N and interval N-1
  /// left alone when `newest_applied`.
  OcpSolveResult apply_step(bool newest_applied,
                            std::chrono::steady_clock::time_point start) noexcept;
  double window_cost() noexcept;
  bool padded_interval(int interval) const noexcept { return interval < first_measured_; }

  DiscreteDynamics& dynamics_;
  int horizon_;
  int nz_;
  int nw_;
  int ny_;
  Eigen::MatrixXd output_map_;
  std::unique_ptr<OcpQpSolver> qp_solver_;
  MheRtiOptions options_;
  MheArrivalCost arrival_;
  OcpQp qp_;
  OcpQpSolution qp_solution_;
  ShootingTrajectory iterate_;
  QpSolveReport last_report_{};
  std::unique_ptr<MheRecursiveQp> recursion_;
  double qp_tolerance_;
  int first_measured_;
  bool prepared_ = false;
  bool recursion_prepared_ = false;
  bool last_used_backend_ = false;
  long backend_solves_ = 0;
  long late_corrections_ = 0;
  bool window_pending_ = false;
  bool window_bounds_carried_ = false;
  /// The recursion holds interval N-1's / node N's factorisation for qp_'s R_{N-1} / Q_N.
  bool interval_factored_ = false;
  bool node_factored_ = false;
  bool qp_interval_padded_ = false;  ///< R_{N-1} in qp_ is a padded interval's.
  OcpSolveResult window_result_{};
  /// shift() linearised the new last interval (at the iterate prepare() sees).
  bool last_interval_linearized_ = false;

  std::vector<Eigen::VectorXd> node_measurement_;   ///< N+1 of ny.
  std::vector<Eigen::VectorXd> node_weight_;        ///< N+1 of ny.
  std::vector<Eigen::VectorXd> input_measurement_;  ///< N of nw.
  std::vector<Eigen::VectorXd> input_weight_;       ///< N of nw.

  Eigen::VectorXd no_parameters_;
  Eigen::MatrixXd no_parameter_sensitivity_;
  Eigen::VectorXd next_state_;
  Eigen::VectorXd output_residual_;
  /// The nonzero entries of output_map_ row by row (compressed rows): the node costs touch
  /// only these.
  std::vector<int> output_row_start_;
  std::vector<int> output_column_;
  std::vector<double> output_value_;
  Eigen::VectorXd arrival_gradient_;
  Eigen::MatrixXd shift_A_;
  Eigen::MatrixXd shift_B_;
  Eigen::VectorXd last_interval_next_;  ///< F of the new last interval, from shift().
  Eigen::VectorXd predicted_state_;
  Eigen::VectorXd predicted_step_;
  Eigen::MatrixXd predicted_covariance_;
  Eigen::MatrixXd newest_covariance_;
  /// Weights of the last feedback()'s newest terms, and those R_{N-1}, Q_N in qp_ were built with.
  Eigen::VectorXd expected_node_weight_;
  Eigen::VectorXd expected_input_weight_;
  Eigen::VectorXd qp_node_weight_;
  Eigen::VectorXd qp_input_weight_;
  /// z_N, w_{N-1} before a deferred feedback's step (for a late correction).
  Eigen::VectorXd newest_state_before_;
  Eigen::VectorXd newest_input_before_;
  bool predicted_ = false;  ///< predict_newest() succeeded since the last prepare().
};

}  // namespace furrow::ocp
