#pragma once
// The banded QP of one multiple-shooting iteration, stage by stage (as acados' ocp_qp):
//
//   min  sum_{k<N} [ 0.5 x_k'Q_k x_k + u_k'S_k x_k + 0.5 u_k'R_k u_k + q_k'x_k + r_k'u_k ]
//        + 0.5 x_N'Q_N x_N + q_N'x_N
//   s.t. x_{k+1} = A_k x_k + B_k u_k + b_k           k = 0..N-1
//        x_lower_k <= x_k <= x_upper_k               k = 0..N   (entries may be +-infinity)
//        u_lower_k <= u_k <= u_upper_k               k = 0..N-1
//        x_0 = initial_state                          when initial_state_fixed
//
// When initial_state_fixed, x_0 is data, not a variable: x_lower_0/x_upper_0 are not enforced
// (a measured state slightly outside a state bound must not make the QP infeasible).
// Dimensions are fixed at construction; all storage is allocated there and never again.

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace furrow::ocp {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct OcpQpDimensions {
  int horizon = 0;  ///< N, number of intervals.
  int nx = 0;       ///< States per stage.
  int nu = 0;       ///< Inputs per stage.
  bool operator==(const OcpQpDimensions&) const = default;
};

struct OcpQp {
  OcpQp() = default;
  explicit OcpQp(const OcpQpDimensions& dimensions);

  OcpQpDimensions dims{};
  std::vector<Eigen::MatrixXd> A;        ///< N of nx x nx.
  std::vector<Eigen::MatrixXd> B;        ///< N of nx x nu.
  std::vector<Eigen::VectorXd> b;        ///< N of nx.
  std::vector<Eigen::MatrixXd> Q;        ///< N+1 of nx x nx, symmetric positive semi-definite.
  std::vector<Eigen::MatrixXd> S;        ///< N of nu x nx.
  std::vector<Eigen::MatrixXd> R;        ///< N of nu x nu, symmetric positive definite.
  std::vector<Eigen::VectorXd> q;        ///< N+1 of nx.
  std::vector<Eigen::VectorXd> r;        ///< N of nu.
  std::vector<Eigen::VectorXd> x_lower;  ///< N+1 of nx.
  std::vector<Eigen::VectorXd> x_upper;  ///< N+1 of nx.
  std::vector<Eigen::VectorXd> u_lower;  ///< N of nu.
  std::vector<Eigen::VectorXd> u_upper;  ///< N of nu.
  bool initial_state_fixed = true;
  Eigen::VectorXd initial_state;  ///< nx.
};

/// Primal-dual solution. Multipliers use the convention of the Lagrangian
///   L = cost + sum_k pi_k'(A_k x_k + B_k u_k + b_k - x_{k+1})
///       + lam_x_upper'(x - x_upper) + lam_x_lower'(x_lower - x) + (same for u),
/// so bound multipliers are >= 0. A multiplier of an infinite bound is 0. With initial_state_fixed
/// the term lam_initial'(initial_state - x_0) is added (the same sign as the dynamics, so
/// lam_initial is the gradient of the optimal cost with respect to initial_state); without it
/// lam_initial is 0.
struct OcpQpSolution {
  OcpQpSolution() = default;
  explicit OcpQpSolution(const OcpQpDimensions& dimensions);

  std::vector<Eigen::VectorXd> x;            ///< N+1 of nx.
  std::vector<Eigen::VectorXd> u;            ///< N of nu.
  std::vector<Eigen::VectorXd> pi;           ///< N of nx.
  std::vector<Eigen::VectorXd> lam_x_lower;  ///< N+1 of nx.
  std::vector<Eigen::VectorXd> lam_x_upper;  ///< N+1 of nx.
  std::vector<Eigen::VectorXd> lam_u_lower;  ///< N of nu.
  std::vector<Eigen::VectorXd> lam_u_upper;  ///< N of nu.
  Eigen::VectorXd lam_initial;               ///< nx; multiplier of x_0 = initial_state.
};

/// True when every stage matrix and vector of `qp` has the sizes `dimensions` implies.
bool has_dimensions(const OcpQp& qp, const OcpQpDimensions& dimensions) noexcept;
/// True when every vector of `solution` has the sizes `dimensions` implies.
bool has_dimensions(const OcpQpSolution& solution, const OcpQpDimensions& dimensions) noexcept;
/// Cost of the primal part of `solution` (sizes must match `qp`). Allocates nothing.
double qp_objective(const OcpQp& qp, const OcpQpSolution& solution) noexcept;

}  // namespace furrow::ocp
