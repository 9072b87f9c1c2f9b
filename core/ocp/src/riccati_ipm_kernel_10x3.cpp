// riccati_ipm's kernel compiled for nx = 10, nu = 3: the NMHE QP with the link's yaw (and any 10 x
// 3 QP).

#include "riccati_ipm_kernel.hpp"

namespace furrow::ocp::riccati_detail {

template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<10, 3>(const OcpQpDimensions&,
                                                                      const QpSolverOptions&);

}  // namespace furrow::ocp::riccati_detail
