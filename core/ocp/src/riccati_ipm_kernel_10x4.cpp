// riccati_ipm's kernel compiled for nx = 10, nu = 4: the NMHE QP (drawbar angle per interval).

#include "riccati_ipm_kernel.hpp"

namespace furrow::ocp::riccati_detail {

template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<10, 4>(const OcpQpDimensions&,
                                                                      const QpSolverOptions&);

}  // namespace furrow::ocp::riccati_detail
