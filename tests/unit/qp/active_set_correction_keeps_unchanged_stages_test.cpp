// ActiveSetRiccati::correct() factorises again only the stages from the last one whose active
// set changed down to stage 0; the stages above keep their factors. The result is the very
// same solution (bit for bit) as a fresh factorisation of the corrected active set.

#include <gtest/gtest.h>

#include "furrow/ocp/active_set_riccati.hpp"
#include "qp_test_problems.hpp"

namespace furrow::ocp {
namespace {

constexpr double kCheckTolerance = 1e-8;

/// Largest difference of the primal solution, the costates and the bound multipliers.
double max_difference(const OcpQpSolution& a, const OcpQpSolution& b) {
  double difference = testing::max_primal_difference(a, b);
  for (std::size_t k = 0; k < a.pi.size(); ++k) {
    difference = std::max(difference, (a.pi[k] - b.pi[k]).cwiseAbs().maxCoeff());
  }
  for (std::size_t k = 0; k < a.lam_u_lower.size(); ++k) {
    difference = std::max(difference, (a.lam_u_lower[k] - b.lam_u_lower[k]).cwiseAbs().maxCoeff());
    difference = std::max(difference, (a.lam_u_upper[k] - b.lam_u_upper[k]).cwiseAbs().maxCoeff());
  }
  for (std::size_t k = 0; k < a.lam_x_lower.size(); ++k) {
    difference = std::max(difference, (a.lam_x_lower[k] - b.lam_x_lower[k]).cwiseAbs().maxCoeff());
    difference = std::max(difference, (a.lam_x_upper[k] - b.lam_x_upper[k]).cwiseAbs().maxCoeff());
  }
  return difference;
}

/// The last stage k with a nonzero multiplier on u_k or x_{k+1}: the last stage with an active
/// bound in a rolled-out solution (whose inactive bounds have zero multipliers), or -1.
int last_stage_with_active_bound(const OcpQpSolution& s) {
  for (int k = static_cast<int>(s.u.size()) - 1; k >= 0; --k) {
    const auto at = static_cast<std::size_t>(k);
    if (s.lam_u_lower[at].cwiseAbs().maxCoeff() > 0.0 ||
        s.lam_u_upper[at].cwiseAbs().maxCoeff() > 0.0 ||
        s.lam_x_lower[at + 1].cwiseAbs().maxCoeff() > 0.0 ||
        s.lam_x_upper[at + 1].cwiseAbs().maxCoeff() > 0.0) {
      return k;
    }
  }
  return -1;
}

struct Corrected {
  ActiveSetFeedbackResult corrected;
  OcpQpSolution solution;
  ActiveSetFeedbackResult fresh_checked;
  OcpQpSolution fresh;  ///< A fresh ActiveSetRiccati's solution for the same active set.
};

/// From no active bound: a feedback that fails its check, one correction of `corrected_qp`, and a
/// fresh factorisation of `corrected_qp` for the active set that correction took.
Corrected correct_once(const OcpQp& qp, const OcpQp& corrected_qp) {
  ActiveSetRiccati riccati;
  riccati.setup(qp.dims, kCheckTolerance);
  Corrected out{{}, OcpQpSolution(qp.dims), {}, OcpQpSolution(qp.dims)};
  EXPECT_TRUE(riccati.prepare(qp, OcpQpSolution(qp.dims)).ready());
  EXPECT_FALSE(riccati.feedback(qp, out.solution).accepted());
  const OcpQpSolution rolled_out = out.solution;  // The guess the correction reads.
  out.corrected = riccati.correct(corrected_qp, out.solution);

  ActiveSetRiccati fresh;
  fresh.setup(qp.dims, kCheckTolerance);
  EXPECT_TRUE(fresh.prepare(corrected_qp, rolled_out).ready());
  out.fresh_checked = fresh.feedback(corrected_qp, out.fresh);
  return out;
}

// The NMPC-shaped QP from a guess without active bounds: the correction makes the bounds that
// the roll-out crossed active, all of them in the first stages of the horizon.
TEST(ActiveSetCorrection, FactorisesOnlyUpToTheLastChangedStage) {
  const OcpQp qp = testing::nmpc_shaped_qp(30);
  const Corrected out = correct_once(qp, qp);
  const int last_changed = last_stage_with_active_bound(out.fresh);
  ASSERT_GE(last_changed, 0) << "the correction must make some bound active";
  ASSERT_LT(last_changed, qp.dims.horizon - 1) << "some stage must keep its factors";
  EXPECT_EQ(out.corrected.factorised_stages, last_changed + 1);
  EXPECT_EQ(max_difference(out.solution, out.fresh), 0.0);
  EXPECT_EQ(out.corrected.check, out.fresh_checked.check);
  EXPECT_EQ(out.corrected.objective, out.fresh_checked.objective);
  EXPECT_EQ(out.corrected.bound_violation, out.fresh_checked.bound_violation);
}

// Negative control: a correction is only for the QP of the roll-out. Handed a QP whose last
// stage's gradient changed, it keeps that stage's stale factors and differs from a fresh
// factorisation of the changed QP.
TEST(ActiveSetCorrection, KeptFactorsBelongToTheRolledOutQp) {
  const OcpQp qp = testing::nmpc_shaped_qp(30);
  OcpQp changed = qp;
  changed.q[static_cast<std::size_t>(qp.dims.horizon - 1)].array() += 0.5;
  const Corrected out = correct_once(qp, changed);
  ASSERT_LT(out.corrected.factorised_stages, qp.dims.horizon);
  EXPECT_GT(max_difference(out.solution, out.fresh), 1e-6);
}

// A correction of an accepted solution takes the same active set: nothing to factorise again.
TEST(ActiveSetCorrection, AnUnchangedActiveSetFactorisesNoStage) {
  const OcpQp qp = testing::nmpc_shaped_qp(30);
  ActiveSetRiccati riccati;
  riccati.setup(qp.dims, kCheckTolerance);
  OcpQpSolution solution(qp.dims);
  ASSERT_TRUE(riccati.prepare(qp, OcpQpSolution(qp.dims)).ready());
  ActiveSetFeedbackResult checked = riccati.feedback(qp, solution);
  for (int corrections = 0; !checked.accepted() && corrections < 10; ++corrections) {
    checked = riccati.correct(qp, solution);
  }
  ASSERT_TRUE(checked.accepted()) << checked.message;
  const OcpQpSolution accepted = solution;
  const ActiveSetFeedbackResult again = riccati.correct(qp, solution);
  EXPECT_TRUE(again.accepted());
  EXPECT_EQ(again.factorised_stages, 0);
  EXPECT_EQ(max_difference(solution, accepted), 0.0);
}

}  // namespace
}  // namespace furrow::ocp
