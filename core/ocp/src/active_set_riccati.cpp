// ActiveSetRiccati's entry point: validates the setup and picks the kernel for the QP's shape.

#include "furrow/ocp/active_set_riccati.hpp"

#include <stdexcept>

#include "active_set_riccati_kernel.hpp"
#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {

std::string_view active_set_status_name(ActiveSetStatus status) noexcept {
  switch (status) {
    case ActiveSetStatus::factorised:
      return "factorised";
    case ActiveSetStatus::not_representable:
      return "not_representable";
    case ActiveSetStatus::not_positive_definite:
      return "not_positive_definite";
    case ActiveSetStatus::invalid_input:
      return "invalid_input";
    case ActiveSetStatus::non_finite:
      return "non_finite";
  }
  return "unknown";
}

std::string_view active_set_check_name(ActiveSetCheck check) noexcept {
  switch (check) {
    case ActiveSetCheck::accepted:
      return "accepted";
    case ActiveSetCheck::not_prepared:
      return "not_prepared";
    case ActiveSetCheck::bound_violated:
      return "bound_violated";
    case ActiveSetCheck::wrong_multiplier_sign:
      return "wrong_multiplier_sign";
    case ActiveSetCheck::non_finite:
      return "non_finite";
  }
  return "unknown";
}

ActiveSetRiccati::ActiveSetRiccati() = default;
ActiveSetRiccati::~ActiveSetRiccati() = default;
ActiveSetRiccati::ActiveSetRiccati(ActiveSetRiccati&&) noexcept = default;
ActiveSetRiccati& ActiveSetRiccati::operator=(ActiveSetRiccati&&) noexcept = default;

void ActiveSetRiccati::setup(const OcpQpDimensions& d, double tolerance) {
  QpSolverOptions options;
  options.tolerance = tolerance;
  require_valid_setup(d, options);
  using active_set_detail::make_kernel;
  // The NMPC QP (13 x 3) and the engine tests' tracking QP (10 x 3) unroll; the rest is general.
  if (d.nx == 13 && d.nu == 3) {
    kernel_ = make_kernel<13, 3>(d, tolerance);
  } else if (d.nx == 10 && d.nu == 3) {
    kernel_ = make_kernel<10, 3>(d, tolerance);
  } else {
    kernel_ = make_kernel<Eigen::Dynamic, Eigen::Dynamic>(d, tolerance);
  }
}

ActiveSetPrepareResult ActiveSetRiccati::prepare(const OcpQp& qp,
                                                 const OcpQpSolution& guess) noexcept {
  if (!kernel_) {
    ActiveSetPrepareResult result;
    result.message = "prepare() called before setup()";
    return result;
  }
  return kernel_->prepare(qp, guess, false);
}

ActiveSetFeedbackResult ActiveSetRiccati::correct(const OcpQp& qp,
                                                  OcpQpSolution& solution) noexcept {
  ActiveSetFeedbackResult result;
  if (!kernel_ || !kernel_->rolled_out) {
    result.message = "a correction without a roll-out of this QP";
    return result;
  }
  // prepare() reads the solution's active set before feedback() overwrites it.
  const ActiveSetPrepareResult prepared = kernel_->prepare(qp, solution, true);
  if (!prepared.ready()) {
    result.message = "the corrected active set could not be factorised";
    return result;
  }
  result = kernel_->feedback(qp, solution);
  result.factorised_stages = prepared.factorised_stages;
  return result;
}

ActiveSetFeedbackResult ActiveSetRiccati::feedback(const OcpQp& qp,
                                                   OcpQpSolution& solution) noexcept {
  if (!kernel_) {
    ActiveSetFeedbackResult result;
    result.message = "feedback() called before setup()";
    return result;
  }
  return kernel_->feedback(qp, solution);
}

void ActiveSetRiccati::invalidate() noexcept {
  if (!kernel_) return;
  kernel_->prepared = false;
  kernel_->rolled_out = false;
}

bool ActiveSetRiccati::prepared() const noexcept {
  return kernel_ && kernel_->prepared;
}

}  // namespace furrow::ocp
