// riccati_ipm's general kernel (Eigen::Dynamic sizes) for every shape without a fixed-size one.

#include "riccati_ipm_kernel.hpp"

namespace furrow::ocp::riccati_detail {

template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<Eigen::Dynamic, Eigen::Dynamic>(
    const OcpQpDimensions&, const QpSolverOptions&);

}  // namespace furrow::ocp::riccati_detail
