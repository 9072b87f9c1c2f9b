#pragma once
// The checks every QP backend makes before it touches the data: the QP's sizes and values
// (check_qp_data) and the solution's sizes, and the messages of what they find.

#include <algorithm>
#include <chrono>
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
inline constexpr std::string_view kTimeBudgetMessage =
    "time budget (max_time_us) spent before the KKT residual met the tolerance";

/// The wall-time budget of one solve (QpSolverOptions::max_time_us), started with the solve:
/// spent once another iteration, at the mean pace of those done, would end past it. The first
/// iteration always runs (a cold start's zero iterate is no answer). No clock is read without
/// a budget.
/// The dynamics and bound residual below which an unconverged iterate is usable by a controller.
inline double usable_residual(const QpSolverOptions& options) noexcept {
  return std::max(1e-6, 100.0 * options.tolerance);
}

/// The time budget of one solve. spent() is asked only of a usable iterate: a budget that ran
/// out before the iterate met its dynamics and bounds lets the solve go on until it does (or to
/// max_iterations), so that it returns the best usable iterate rather than an unusable one.
class QpTimeBudget {
 public:
  explicit QpTimeBudget(double max_time_us) noexcept
      : max_time_us_(max_time_us), start_(max_time_us > 0.0 ? Clock::now() : Clock::time_point{}) {}

  bool spent(int iterations_done) const noexcept {
    if (!(max_time_us_ > 0.0) || iterations_done < 1) return false;
    const double elapsed_us =
        std::chrono::duration<double, std::micro>(Clock::now() - start_).count();
    return elapsed_us * (1.0 + 1.0 / iterations_done) > max_time_us_;
  }

 private:
  using Clock = std::chrono::steady_clock;
  double max_time_us_;
  Clock::time_point start_;
};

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
