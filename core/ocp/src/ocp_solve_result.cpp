#include "furrow/ocp/ocp_solve_result.hpp"

namespace furrow::ocp {

std::string_view ocp_termination_name(OcpTermination termination) noexcept {
  switch (termination) {
    case OcpTermination::converged:
      return "converged";
    case OcpTermination::max_iterations:
      return "max_iterations";
    case OcpTermination::infeasible:
      return "infeasible";
    case OcpTermination::non_finite:
      return "non_finite";
    case OcpTermination::numerical_error:
      return "numerical_error";
    case OcpTermination::invalid_input:
      return "invalid_input";
    case OcpTermination::max_time_reached:
      return "max_time_reached";
  }
  return "unknown";
}

std::string_view feedback_path_name(FeedbackPath path) noexcept {
  switch (path) {
    case FeedbackPath::qp_backend:
      return "qp_backend";
    case FeedbackPath::prepared_active_set:
      return "prepared_active_set";
    case FeedbackPath::qp_backend_after_check:
      return "qp_backend_after_check";
    case FeedbackPath::corrected_active_set:
      return "corrected_active_set";
  }
  return "unknown";
}

OcpTermination termination_from(QpStatus status) noexcept {
  switch (status) {
    case QpStatus::converged:
      return OcpTermination::converged;
    case QpStatus::max_iterations:
      return OcpTermination::max_iterations;
    case QpStatus::infeasible:
      return OcpTermination::infeasible;
    case QpStatus::non_finite:
      return OcpTermination::non_finite;
    case QpStatus::numerical_error:
      return OcpTermination::numerical_error;
    case QpStatus::invalid_input:
      return OcpTermination::invalid_input;
    case QpStatus::max_time_reached:
      return OcpTermination::max_time_reached;
  }
  return OcpTermination::numerical_error;
}

}  // namespace furrow::ocp
