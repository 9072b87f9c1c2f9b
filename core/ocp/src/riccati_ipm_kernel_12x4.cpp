// riccati_ipm's kernel compiled for nx = 12, nu = 4: the LMPC QP.

#include "riccati_ipm_kernel.hpp"

namespace furrow::ocp::riccati_detail {

template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<12, 4>(const OcpQpDimensions&,
                                                                      const QpSolverOptions&);

}  // namespace furrow::ocp::riccati_detail
