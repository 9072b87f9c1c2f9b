#pragma once
// The checks every QP backend makes before it touches the data: the QP's sizes and values
// (check_qp_data) and the solution's sizes, and the messages of what they find.

#include <string_view>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {

// check_qp_data's findings, shared with the backends that make the same checks while loading.
inline constexpr std::string_view kQpSizesMessage =
    "QP sizes differ from the dimensions given at setup";
inline constexpr std::string_view kNonFiniteDataMessage =
    "QP data hold NaN or infinity outside the bounds";
inline constexpr std::string_view kNanBoundMessage = "QP bounds hold NaN";
inline constexpr std::string_view kInconsistentBoundsMessage =
    "a lower bound exceeds its upper bound";

/// Fills `report` and returns false when `qp` or `solution` cannot be solved as set up. The
/// checks run in check_qp_data's order: the QP's sizes, then `check_data()` (check_qp_data, or
/// a backend's own that makes the same checks while it loads the data), then the solution's
/// sizes.
template <class DataCheck>
bool accept_solve_inputs(const OcpQp& qp, const OcpQpSolution& solution,
                         const OcpQpDimensions& dimensions, QpSolveReport& report,
                         DataCheck&& check_data) noexcept {
  const QpDataCheck check = has_dimensions(qp, dimensions)
                                ? check_data()
                                : QpDataCheck{QpStatus::invalid_input, kQpSizesMessage};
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

inline bool accept_solve_inputs(const OcpQp& qp, const OcpQpSolution& solution,
                                const OcpQpDimensions& dimensions, QpSolveReport& report) noexcept {
  return accept_solve_inputs(qp, solution, dimensions, report,
                             [&] { return check_qp_data(qp, dimensions); });
}

}  // namespace furrow::ocp
