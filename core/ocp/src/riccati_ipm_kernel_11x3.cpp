// riccati_ipm's kernel compiled for nx = 11, nu = 3: the NMHE QP (window-constant drawbar angle).

#include "riccati_ipm_kernel.hpp"

namespace furrow::ocp::riccati_detail {

template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<11, 3>(const OcpQpDimensions&,
                                                                      const QpSolverOptions&);

}  // namespace furrow::ocp::riccati_detail
