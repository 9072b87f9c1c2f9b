#pragma once
// The moving horizon estimator's QP (OcpQp with a free initial state, S_k = 0) solved directly,
// without iterating, by the forward Riccati recursion of an information filter and the
// backward pass of a Rauch-Tung-Striebel smoother, split in the real-time-iteration way:
//
//   prepare(qp)  eliminates node 0 .. N-1 and intervals 0 .. N-2 (everything the newest
//                measurement does not touch): V_k(dz) = 0.5 dz'P_k dz + p_k'dz is the cost of
//                nodes 0..k and intervals 0..k-1 minimised over all earlier variables, and
//                P_{k+1} = M_k^-1 + Q_{k+1},  M_k = A_k P_k^-1 A_k' + B_k R_k^-1 B_k';
//   factor_newest_interval(qp), factor_newest_node(qp)  factorise interval N-1 (M_{N-1}, with
//                R_{N-1}) and node N (P_N = M_{N-1}^-1 + Q_N and its inverse): the matrices
//                only, which depend on the newest terms' weights but not on their data, so a
//                caller that knows the weights can run them before the data arrive;
//   predict_newest(qp)  (optional) node N's prediction from every term but its own, for an
//                innovation test;
//   solve_newest(qp)  the vector work with the newest q_N, r_{N-1}: minimises V_N over node N's
//                box bounds exactly (an enumerated box QP in the <= kMaxBoxedStates bounded
//                components) and takes the smoother's step for interval N-1: x_N and u_{N-1}
//                of the QP's solution, all a real-time estimator must publish at once;
//   complete(qp) runs the smoother back to node 0, checks the other bounds and forms the
//                multipliers (pi from stationarity, the box multipliers of node N);
//   solve(qp)    all four after prepare().
//
// The bounds of nodes 0..N-1 and of the inputs are only checked: the result is the exact QP
// solution when they hold (a relaxation whose minimiser is feasible is optimal), and
// bound_elsewhere otherwise, for the caller to solve the QP with an interior point instead. In
// the MHE the window-constant parameters carry the same value at every node, so their bounds
// are met wherever node N's are. Data not fitting the method (S != 0, a P_k or M_k that is not
// positive definite) yields not_applicable. make_mhe_recursive_qp() picks a kernel compiled for
// the NMHE's sizes where it can. Construction allocates; prepare() and solve() do not.

#include <Eigen/Core>
#include <memory>
#include <string_view>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

enum class MheRecursiveStatus {
  solved = 0,           ///< `solution` is the QP's solution (primal and dual).
  bound_elsewhere = 1,  ///< A bound other than node N's is violated; `solution` is not usable.
  not_applicable = 2,   ///< S != 0, a factorisation failed, too many bounded components at node N,
                        ///< or solve() without a successful prepare().
};

struct MheRecursiveResult {
  MheRecursiveStatus status = MheRecursiveStatus::not_applicable;
  std::string_view message{};  ///< String literal.
  bool solved() const noexcept { return status == MheRecursiveStatus::solved; }
};

class MheRecursiveQp {
 public:
  /// Most bounded components of node N that solve() treats exactly (3^4 active sets at most).
  static constexpr int kMaxBoxedStates = 4;
  /// Largest state and input sizes (dense small-matrix kernels).
  static constexpr int kMaxStates = 64;

  virtual ~MheRecursiveQp() = default;
  virtual const OcpQpDimensions& dimensions() const noexcept = 0;
  /// Whether the kernel was compiled for these sizes (the NMHE's 10 x 4 and 11 x 3).
  virtual bool fixed_size() const noexcept = 0;
  /// Uses every field of `qp` except Q_N, q_N, R_{N-1}, r_{N-1} and the bounds.
  virtual MheRecursiveResult prepare(const OcpQp& qp) noexcept = 0;
  /// Needs prepare() on the same qp and R_{N-1} in its final value (r_{N-1} may change until
  /// solve_newest()); invalidates node N's factorisation.
  virtual MheRecursiveResult factor_newest_interval(const OcpQp& qp) noexcept = 0;
  /// Needs factor_newest_interval() and Q_N in its final value (q_N may change).
  virtual MheRecursiveResult factor_newest_node(const OcpQp& qp) noexcept = 0;
  /// Needs prepare() (factorises interval N-1 unless done) and r_{N-1} in its final value: node
  /// N's step as predicted by every term except node N's own, `mean` (nz), and the covariance
  /// of that prediction in the QP's units, `covariance` = M_{N-1} (nz x nz; the inverse
  /// Hessian of the cost-to-arrive).
  virtual MheRecursiveResult predict_newest(const OcpQp& qp, Eigen::Ref<Eigen::VectorXd> mean,
                                            Eigen::Ref<Eigen::MatrixXd> covariance) noexcept = 0;
  /// Needs factor_newest_node() on the current R_{N-1}, Q_N; vector work only: solution.x[N]
  /// and solution.u[N-1] (and solution.x[N-1]) of the QP's solution, unless a bound other
  /// than node N's is active (complete() says so). `feasibility_tolerance`: how far
  /// (absolute) a checked bound may be exceeded.
  virtual MheRecursiveResult solve_newest(const OcpQp& qp, OcpQpSolution& solution,
                                          double feasibility_tolerance) noexcept = 0;
  /// Needs solve_newest() on the same qp and solution (its x[N-1], x[N], u[N-1] untouched
  /// since): every other stage, the bounds check and the multipliers.
  virtual MheRecursiveResult complete(const OcpQp& qp, OcpQpSolution& solution,
                                      double feasibility_tolerance) noexcept = 0;
  /// Needs prepare() on the same qp, with only Q_N, q_N, R_{N-1}, r_{N-1} and the bounds changed
  /// since: factor_newest_interval(), factor_newest_node(), solve_newest() and complete().
  virtual MheRecursiveResult solve(const OcpQp& qp, OcpQpSolution& solution,
                                   double feasibility_tolerance) noexcept = 0;
  /// After factor_newest_node(): the inverse Hessian of V_N, node N's covariance in the QP's
  /// units given every term of the window. False otherwise.
  virtual bool newest_covariance(Eigen::Ref<Eigen::MatrixXd> covariance) const noexcept = 0;
};
/// Throws std::invalid_argument for horizon < 1, nx < 1, nu < 0, or sizes above kMaxStates.
std::unique_ptr<MheRecursiveQp> make_mhe_recursive_qp(const OcpQpDimensions& dimensions);

}  // namespace furrow::ocp
