#pragma once
// The names of the OCP QP backends, for every parameter that chooses one.

#include <string>
#include <vector>

namespace furrow::ocp {

/// The backends make_qp_solver knows: "riccati_ipm" (structure-exploiting, ours), "sparse_ipm"
/// (KKT factorised by CHOLMOD).
const std::vector<std::string>& qp_solver_names();

}  // namespace furrow::ocp
