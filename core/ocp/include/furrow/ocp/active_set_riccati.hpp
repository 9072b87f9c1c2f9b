#pragma once
// The box-constrained OCP QP with a fixed initial state, solved for a guessed active set: the
// bounds the guess calls active become equalities, each eliminated through the stage input
// that drives it, and a backward Riccati recursion over the resulting equality-constrained QP
// leaves its solution as an affine map of the initial state. prepare() does all of that
// before the initial state is known; feedback() rolls the map out from qp.initial_state and
// checks the two conditions that make the result the QP's solution: every bound the guess
// calls inactive holds, and every active bound's multiplier has the sign of a constraint
// pushing the solution inwards. When both hold, the KKT conditions of the QP hold (to round-off
// and the tolerance given at setup), so the result is the solution an interior point would
// converge to; when one fails, the guess's active set is wrong and the caller solves the QP
// another way.
//
// Eliminable active bounds: a bound on u_k(i), and a bound on x_{k+1}(j) whose row j of B_k
// has a single nonzero (the input that drives the state alone, as the previous-input states of
// the input-rate augmentation). One active bound per input and stage; a second one on the
// same input is left to the check. Bounds on x_0 are never enforced with a fixed x_0.
//
// setup() sizes all memory; prepare() and feedback() allocate nothing and never throw.

#include <memory>
#include <string_view>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

/// Outcome of ActiveSetRiccati::prepare().
enum class ActiveSetStatus : int {
  factorised = 0,             ///< feedback() can roll the solution out.
  not_representable = 1,      ///< An active state bound no single input drives.
  not_positive_definite = 2,  ///< A stage's reduced input Hessian is not positive definite.
  invalid_input = 3,          ///< Sizes differ from setup, or the initial state is free.
  non_finite = 4,             ///< The recursion produced NaN or infinity.
};

/// Outcome of ActiveSetRiccati::feedback().
enum class ActiveSetCheck : int {
  accepted = 0,               ///< The rolled-out solution satisfies the QP's KKT conditions.
  not_prepared = 1,           ///< No successful prepare() for this QP.
  bound_violated = 2,         ///< An inactive bound is violated: it becomes active.
  wrong_multiplier_sign = 3,  ///< An active bound's multiplier is negative: it becomes inactive.
  non_finite = 4,             ///< The initial state or the rolled-out solution is not finite.
};

std::string_view active_set_status_name(ActiveSetStatus status) noexcept;
std::string_view active_set_check_name(ActiveSetCheck check) noexcept;

struct ActiveSetPrepareResult {
  ActiveSetStatus status = ActiveSetStatus::invalid_input;
  int active_bounds = 0;  ///< Bounds the guess made active (and the recursion eliminated).
  /// Stages factorised by this call: all of them for a new QP; for a correction, those from the
  /// last one whose active set changed down to stage 0 (the others keep their factors).
  int factorised_stages = 0;
  std::string_view message{};  ///< String literal.
  bool ready() const noexcept { return status == ActiveSetStatus::factorised; }
};

struct ActiveSetFeedbackResult {
  ActiveSetCheck check = ActiveSetCheck::not_prepared;
  /// Largest violation of an inactive bound and largest negative part of an active bound's
  /// multiplier: the parts of the KKT residual the recursion does not meet by construction
  /// (stationarity, dynamics and complementarity hold to round-off).
  double bound_violation = 0.0;
  double multiplier_violation = 0.0;
  double objective = 0.0;  ///< qp_objective() of the solution, from the value function.
  /// For correct(): the stages it factorised again (ActiveSetPrepareResult::factorised_stages).
  int factorised_stages = 0;
  std::string_view message{};
  bool accepted() const noexcept { return check == ActiveSetCheck::accepted; }
};

class ActiveSetRiccati {
 public:
  ActiveSetRiccati();
  ~ActiveSetRiccati();
  ActiveSetRiccati(ActiveSetRiccati&&) noexcept;
  ActiveSetRiccati& operator=(ActiveSetRiccati&&) noexcept;

  /// Sizes all memory. `tolerance` (> 0) is what the check allows a bound's violation and a
  /// multiplier's wrong sign. Throws std::invalid_argument as require_valid_setup does.
  void setup(const OcpQpDimensions& dimensions, double tolerance);

  /// Active set from `guess` (a bound is active where its multiplier exceeds the guess's
  /// distance from it; for the RTI's QP in deltas around the shifted iterate the guess is a zero
  /// step with the previous multipliers, shifted) and the factorisation of the
  /// equality-constrained QP. `qp` is read again by feedback(): it must stay alive and
  /// unchanged apart from initial_state.
  ActiveSetPrepareResult prepare(const OcpQp& qp, const OcpQpSolution& guess) noexcept;

  /// The solution for qp.initial_state, written into `solution` (primal, costates, bound
  /// multipliers, lam_initial) whatever the check says; the whole horizon is rolled out, as
  /// the check needs it.
  ActiveSetFeedbackResult feedback(const OcpQp& qp, OcpQpSolution& solution) noexcept;

  /// One primal-dual active-set step after a feedback() (or correct()) of the same `qp` whose
  /// check failed: the active set from `solution` (a bound is active where its multiplier
  /// exceeds the rolled-out solution's distance from it: violated bounds enter, bounds with a
  /// negative multiplier leave), factorised again and rolled out into `solution`, with the
  /// check of feedback(). not_prepared without such a roll-out or when the factorisation fails.
  /// Only the stages from the last one whose active set changed down to stage 0 are factorised
  /// again; the others keep their factors, which are the same numbers.
  ActiveSetFeedbackResult correct(const OcpQp& qp, OcpQpSolution& solution) noexcept;

  /// Drops the factorisation: feedback() reports not_prepared until the next prepare().
  void invalidate() noexcept;
  bool prepared() const noexcept;

  class Kernel;

 private:
  std::unique_ptr<Kernel> kernel_;
};

}  // namespace furrow::ocp
