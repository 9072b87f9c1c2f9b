#pragma once
// A parametric condensed QP solved as its independent parts:
//
//   min 0.5 x'H x + (G p)'x   s.t.   lower - O p <= C x <= upper - O p
//
// with H, C, G, O, lower, upper fixed at setup and the parameter p given per solve. Setup finds
// the blocks of variables that neither H nor any row of C couple (the LMPC's four axes: x^t,
// y^t, x^i, y^i, each 15 variables and 15 speed rows), keeps per block only the columns of G and
// O that reach it, and sets up one core/ocp CondensedActiveSetQp per block. The blocks are
// separate QPs with the sum of their objectives, so the solution is the whole QP's; the work
// per solve drops from (4 15)^2 to 4 (15^2) per product.

#include <Eigen/Core>
#include <vector>

#include "furrow/ocp/condensed_active_set_qp.hpp"

namespace furrow::lmpc {

class SplitCondensedQp {
 public:
  /// Throws std::invalid_argument on inconsistent sizes, a zero row of C, or what
  /// CondensedActiveSetQp::setup rejects (H not positive definite, bad options).
  SplitCondensedQp(const Eigen::MatrixXd& hessian, const Eigen::MatrixXd& constraints,
                   const Eigen::MatrixXd& gradient_map, const Eigen::MatrixXd& offset_map,
                   const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                   const ocp::CondensedActiveSetOptions& options);

  int blocks() const noexcept { return static_cast<int>(blocks_.size()); }

  /// Replaces the fixed parts of the row bounds (whole-QP row order, sizes as at setup) for the
  /// solves that follow: the LMPC's input bounds move with the speed. Sizes are not checked.
  void set_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) noexcept;

  /// Solves every block for `parameters` (p). The report: the first block's failure, or
  /// converged; iterations summed, KKT residual the largest, objective the sum. With
  /// `working_set` each block starts from its working set (see shift_working_sets).
  ocp::QpSolveReport solve(const Eigen::VectorXd& parameters, ocp::ActiveSetStart start) noexcept;

  /// Each block's next working set: its active rows moved by -`row_shift` (in the whole QP's
  /// row numbering), dropping those that leave the range or the block.
  void shift_working_sets(int row_shift) noexcept;
  void clear_working_sets() noexcept;

  const Eigen::VectorXd& solution() const noexcept { return solution_; }
  /// Signed multipliers in the whole QP's row order (> 0 at upper, < 0 at lower).
  const Eigen::VectorXd& multipliers() const noexcept { return multipliers_; }
  int active_count() const noexcept;

 private:
  struct Block {
    ocp::CondensedActiveSetQp solver;
    std::vector<int> variables;         ///< Whole-QP indices of its variables.
    std::vector<int> rows;              ///< Whole-QP indices of its rows.
    std::vector<int> gradient_columns;  ///< Columns of G that reach its variables.
    Eigen::MatrixXd gradient_map;       ///< G restricted to (variables, gradient_columns).
    std::vector<int> offset_columns;
    Eigen::MatrixXd offset_map;    ///< O restricted to (rows, offset_columns).
    Eigen::VectorXd lower, upper;  ///< Fixed parts of the bounds, per row.
    Eigen::VectorXd gradient_parameters, offset_parameters;
    Eigen::VectorXd gradient, offset, row_lower, row_upper;
    std::vector<ocp::ActiveBound> shifted;
  };

  std::vector<Block> blocks_;
  std::vector<int> block_of_row_;  ///< Block of each whole-QP row.
  std::vector<int> local_row_;     ///< Its index inside that block.
  Eigen::Index parameters_ = 0;
  Eigen::VectorXd solution_;
  Eigen::VectorXd multipliers_;
};

}  // namespace furrow::lmpc
