// riccati_ipm's entry point: validates the setup and picks the kernel for the QP's shape.

#include "furrow/ocp/riccati_ipm.hpp"

#include "riccati_ipm_kernel.hpp"

namespace furrow::ocp {
namespace {

std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel_for(const OcpQpDimensions& d,
                                                          const QpSolverOptions& o) {
  using riccati_detail::make_kernel;
  if (d.nx == 10 && d.nu == 3) return make_kernel<10, 3>(d, o);
  if (d.nx == 13 && d.nu == 3) return make_kernel<13, 3>(d, o);
  if (d.nx == 10 && d.nu == 4) return make_kernel<10, 4>(d, o);
  if (d.nx == 11 && d.nu == 3) return make_kernel<11, 3>(d, o);
  if (d.nx == 12 && d.nu == 4) return make_kernel<12, 4>(d, o);
  return make_kernel<Eigen::Dynamic, Eigen::Dynamic>(d, o);
}

}  // namespace

RiccatiIpmSolver::RiccatiIpmSolver() = default;
RiccatiIpmSolver::~RiccatiIpmSolver() = default;

void RiccatiIpmSolver::setup(const OcpQpDimensions& dimensions, const QpSolverOptions& options) {
  require_valid_setup(dimensions, options);
  kernel_ = make_kernel_for(dimensions, options);
}

QpSolveReport RiccatiIpmSolver::solve(const OcpQp& qp, OcpQpSolution& solution) noexcept {
  if (!kernel_) {
    QpSolveReport report;
    report.status = QpStatus::invalid_input;
    report.message = "solve() called before setup()";
    report.kkt_residual = kInfinity;
    return report;
  }
  return kernel_->solve(qp, solution);
}

bool RiccatiIpmSolver::uses_fixed_size_kernel() const noexcept {
  return kernel_ && kernel_->fixed_size();
}

}  // namespace furrow::ocp
