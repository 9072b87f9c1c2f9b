#pragma once
// The typed outcome of one OCP solve (an RTI step or a full NLP solve), in the manner of
// Ceres' Solver::Summary: a termination, the numbers that justify it, and whether the first
// input may be sent to actuators.

#include <string_view>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {

enum class OcpTermination : int {
  converged = 0,         ///< KKT residual below tolerance.
  max_iterations = 1,    ///< Iteration limit; the iterate is finite and feasible enough to use.
  infeasible = 2,        ///< Bounds inconsistent or no feasible point found.
  non_finite = 3,        ///< NaN or infinity in the data, the iterate or the step.
  numerical_error = 4,   ///< Factorisation or line search failed.
  invalid_input = 5,     ///< Dimensions differ from setup, or the call came out of order.
  max_time_reached = 6,  ///< The QP's time budget ran out; the iterate is usable (as above).
};

std::string_view ocp_termination_name(OcpTermination termination) noexcept;
OcpTermination termination_from(QpStatus status) noexcept;

/// Which solver produced an RTI feedback's QP step.
enum class FeedbackPath : int {
  qp_backend = 0,           ///< The QP backend (no prepared active set for this QP).
  prepared_active_set = 1,  ///< The prepared active set's solution passed its check.
  /// The prepared active set's solution failed its check (a bound changed), and so did every
  /// correction of it (RtiOptions::active_set_corrections): the backend.
  qp_backend_after_check = 2,
  /// The prepared active set failed its check; a correction of it (a primal-dual active-set
  /// step, refactorised in feedback) passed. OcpSolveResult::iterations counts the corrections.
  corrected_active_set = 3,
};

std::string_view feedback_path_name(FeedbackPath path) noexcept;

struct OcpSolveResult {
  OcpTermination termination = OcpTermination::invalid_input;
  int iterations = 0;  ///< QP iterations (RTI) or NLP iterations (Ipopt).
  /// Max-norm, of the QP (RTI) or of the NLP (Ipopt). On FeedbackPath::prepared_active_set the
  /// bound and multiplier-sign parts (the rest holds by construction, to round-off).
  double kkt_residual = 0.0;
  double cost = 0.0;                             ///< NLP objective at the new iterate.
  double time_s = 0.0;                           ///< Wall time of the call, steady_clock.
  std::string_view message{};                    ///< String literal.
  bool usable = false;                           ///< The first input may be applied.
  FeedbackPath path = FeedbackPath::qp_backend;  ///< RTI feedback only.
};

/// Outcome of RtiSolver::prepare().
struct PrepareResult {
  OcpTermination termination = OcpTermination::invalid_input;  ///< converged = ready.
  double time_s = 0.0;
  std::string_view message{};
  bool ready() const noexcept { return termination == OcpTermination::converged; }
};

}  // namespace furrow::ocp
