// Status names, setup validation and the backend factory.

#include "furrow/ocp/qp_solver.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "furrow/ocp/qp_solver_names.hpp"
#include "furrow/ocp/riccati_ipm.hpp"
#include "furrow/ocp/sparse_ipm.hpp"

namespace furrow::ocp {

std::string_view qp_status_name(QpStatus status) noexcept {
  switch (status) {
    case QpStatus::converged:
      return "converged";
    case QpStatus::max_iterations:
      return "max_iterations";
    case QpStatus::infeasible:
      return "infeasible";
    case QpStatus::non_finite:
      return "non_finite";
    case QpStatus::numerical_error:
      return "numerical_error";
    case QpStatus::invalid_input:
      return "invalid_input";
    case QpStatus::max_time_reached:
      return "max_time_reached";
  }
  return "unknown";
}

void require_valid_setup(const OcpQpDimensions& d, const QpSolverOptions& o) {
  if (d.horizon < 1) {
    throw std::invalid_argument("OcpQpDimensions::horizon must be >= 1, got " +
                                std::to_string(d.horizon));
  }
  if (d.nx < 1)
    throw std::invalid_argument("OcpQpDimensions::nx must be >= 1, got " + std::to_string(d.nx));
  if (d.nu < 0)
    throw std::invalid_argument("OcpQpDimensions::nu must be >= 0, got " + std::to_string(d.nu));
  if (o.max_iterations < 1) {
    throw std::invalid_argument("QpSolverOptions::max_iterations must be >= 1, got " +
                                std::to_string(o.max_iterations));
  }
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) {
    throw std::invalid_argument("QpSolverOptions::tolerance must be finite and > 0");
  }
  if (!(o.regularization >= 0.0) || !std::isfinite(o.regularization)) {
    throw std::invalid_argument("QpSolverOptions::regularization must be finite and >= 0");
  }
  if (!(o.max_time_us >= 0.0) || !std::isfinite(o.max_time_us)) {
    throw std::invalid_argument("QpSolverOptions::max_time_us must be finite and >= 0");
  }
}

const std::vector<std::string>& qp_solver_names() {
  static const std::vector<std::string> names = {"riccati_ipm", "sparse_ipm"};
  return names;
}

std::unique_ptr<OcpQpSolver> make_qp_solver(std::string_view name) {
  if (name == "riccati_ipm") return std::make_unique<RiccatiIpmSolver>();
  if (name == "sparse_ipm") return std::make_unique<SparseIpmSolver>();
  return nullptr;
}

}  // namespace furrow::ocp
