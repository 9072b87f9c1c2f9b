// riccati_ipm's kernel compiled for nx = 13, nu = 3: the NMPC QP with its actuator lags
// (vehicle 7, actuator positions 3, previous commands 3).

#include "riccati_ipm_kernel.hpp"

namespace furrow::ocp::riccati_detail {

template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<13, 3>(const OcpQpDimensions&,
                                                                      const QpSolverOptions&);

}  // namespace furrow::ocp::riccati_detail
