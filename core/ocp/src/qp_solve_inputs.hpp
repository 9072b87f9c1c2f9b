#pragma once
// The checks every QP backend makes before it touches the data: the QP's sizes and values
// (check_qp_data) and the solution's sizes, and the messages of what they find.

#include <string_view>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {

// check_qp_data's findings, shared with the backends that make the same checks while loading.
inline constexpr std::string_view kNonFiniteDataMessage =
    "QP data hold NaN or infinity outside the bounds";
inline constexpr std::string_view kNanBoundMessage = "QP bounds hold NaN";
inline constexpr std::string_view kInconsistentBoundsMessage =
    "a lower bound exceeds its upper bound";

/// Fills `report` and returns false when `qp` or `solution` cannot be solved as set up.
inline bool accept_solve_inputs(const OcpQp& qp, const OcpQpSolution& solution,
                                const OcpQpDimensions& dimensions, QpSolveReport& report) noexcept {
  const QpDataCheck check = check_qp_data(qp, dimensions);
  if (!check.ok()) {
    report.status = check.status;
    report.message = check.message;
    return false;
  }
  if (!has_dimensions(solution, dimensions)) {
    report.status = QpStatus::invalid_input;
    report.message = "solution sizes differ from the dimensions given at setup";
    return false;
  }
  return true;
}

}  // namespace furrow::ocp
