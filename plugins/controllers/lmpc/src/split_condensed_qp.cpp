#include "furrow/lmpc/split_condensed_qp.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace furrow::lmpc {

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

void join(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

/// Columns of `map` with a nonzero entry in one of `rows`, and `map` restricted to them.
std::vector<int> reaching_columns(const Eigen::MatrixXd& map, const std::vector<int>& rows,
                                  Eigen::MatrixXd& restricted) {
  std::vector<int> columns;
  for (Eigen::Index c = 0; c < map.cols(); ++c) {
    for (int r : rows) {
      if (map(r, c) != 0.0) {
        columns.push_back(static_cast<int>(c));
        break;
      }
    }
  }
  restricted.resize(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j)
    for (std::size_t i = 0; i < rows.size(); ++i) restricted(i, j) = map(rows[i], columns[j]);
  return columns;
}

}  // namespace

SplitCondensedQp::SplitCondensedQp(const Eigen::MatrixXd& hessian,
                                   const Eigen::MatrixXd& constraints,
                                   const Eigen::MatrixXd& gradient_map,
                                   const Eigen::MatrixXd& offset_map, const Eigen::VectorXd& lower,
                                   const Eigen::VectorXd& upper,
                                   const ocp::CondensedActiveSetOptions& options) {
  const Eigen::Index n = hessian.rows(), m = constraints.rows();
  if (hessian.cols() != n || constraints.cols() != n || gradient_map.rows() != n ||
      offset_map.rows() != m || offset_map.cols() != gradient_map.cols() || lower.size() != m ||
      upper.size() != m) {
    throw std::invalid_argument("split condensed QP: inconsistent matrix sizes");
  }
  parameters_ = gradient_map.cols();

  // Variables joined by H or by a common row of C belong to one block.
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i)
      if (hessian(i, j) != 0.0) join(parent, static_cast<int>(i), static_cast<int>(j));
  std::vector<int> first_variable(static_cast<std::size_t>(m), -1);
  for (Eigen::Index r = 0; r < m; ++r) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (constraints(r, j) == 0.0) continue;
      if (first_variable[r] < 0) first_variable[r] = static_cast<int>(j);
      join(parent, first_variable[r], static_cast<int>(j));
    }
    if (first_variable[r] < 0) {
      throw std::invalid_argument("split condensed QP: constraint row " + std::to_string(r) +
                                  " is zero");
    }
  }
  std::vector<int> block_of_root(static_cast<std::size_t>(n), -1);
  std::vector<int> block_of_variable(static_cast<std::size_t>(n));
  int count = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const int root = find_root(parent, static_cast<int>(j));
    if (block_of_root[root] < 0) block_of_root[root] = count++;
    block_of_variable[j] = block_of_root[root];
  }
  blocks_.resize(static_cast<std::size_t>(count));
  for (Eigen::Index j = 0; j < n; ++j) blocks_[block_of_variable[j]].variables.push_back(j);
  block_of_row_.resize(static_cast<std::size_t>(m));
  local_row_.resize(static_cast<std::size_t>(m));
  for (Eigen::Index r = 0; r < m; ++r) {
    Block& block = blocks_[block_of_variable[first_variable[r]]];
    block_of_row_[r] = block_of_variable[first_variable[r]];
    local_row_[r] = static_cast<int>(block.rows.size());
    block.rows.push_back(static_cast<int>(r));
  }

  for (Block& b : blocks_) {
    const auto nv = static_cast<Eigen::Index>(b.variables.size());
    const auto nr = static_cast<Eigen::Index>(b.rows.size());
    Eigen::MatrixXd h(nv, nv), c(nr, nv);
    for (Eigen::Index j = 0; j < nv; ++j) {
      for (Eigen::Index i = 0; i < nv; ++i) h(i, j) = hessian(b.variables[i], b.variables[j]);
      for (Eigen::Index i = 0; i < nr; ++i) c(i, j) = constraints(b.rows[i], b.variables[j]);
    }
    b.solver.setup(h, c, options);
    b.gradient_columns = reaching_columns(gradient_map, b.variables, b.gradient_map);
    b.offset_columns = reaching_columns(offset_map, b.rows, b.offset_map);
    b.lower.resize(nr);
    b.upper.resize(nr);
    for (Eigen::Index i = 0; i < nr; ++i) {
      b.lower(i) = lower(b.rows[i]);
      b.upper(i) = upper(b.rows[i]);
    }
    b.gradient_parameters.setZero(static_cast<Eigen::Index>(b.gradient_columns.size()));
    b.offset_parameters.setZero(static_cast<Eigen::Index>(b.offset_columns.size()));
    b.gradient.setZero(nv);
    b.offset.setZero(nr);
    b.row_lower.setZero(nr);
    b.row_upper.setZero(nr);
    b.shifted.assign(static_cast<std::size_t>(std::min(nv, nr)), ocp::ActiveBound{});
  }
  solution_.setZero(n);
  multipliers_.setZero(m);
}

ocp::QpSolveReport SplitCondensedQp::solve(const Eigen::VectorXd& parameters,
                                           ocp::ActiveSetStart start) noexcept {
  ocp::QpSolveReport total;
  total.status = ocp::QpStatus::converged;
  total.message = "every block converged";
  total.solution_usable = true;
  if (parameters.size() != parameters_) {
    total.status = ocp::QpStatus::invalid_input;
    total.message = "parameter size differs from setup";
    total.solution_usable = false;
    return total;
  }
  for (Block& b : blocks_) {
    for (std::size_t j = 0; j < b.gradient_columns.size(); ++j)
      b.gradient_parameters(j) = parameters(b.gradient_columns[j]);
    for (std::size_t j = 0; j < b.offset_columns.size(); ++j)
      b.offset_parameters(j) = parameters(b.offset_columns[j]);
    b.gradient.noalias() = b.gradient_map * b.gradient_parameters;
    b.offset.noalias() = b.offset_map * b.offset_parameters;
    b.row_lower = b.lower - b.offset;
    b.row_upper = b.upper - b.offset;
    const ocp::QpSolveReport report = b.solver.solve(b.gradient, b.row_lower, b.row_upper, start);
    total.iterations += report.iterations;
    total.kkt_residual = std::max(total.kkt_residual, report.kkt_residual);
    total.objective += report.objective;
    if (report.status != ocp::QpStatus::converged && total.status == ocp::QpStatus::converged) {
      total.status = report.status;
      total.message = report.message;
    }
    total.solution_usable = total.solution_usable && report.solution_usable;
    const Eigen::VectorXd& x = b.solver.solution();
    for (std::size_t i = 0; i < b.variables.size(); ++i) solution_(b.variables[i]) = x(i);
    const Eigen::VectorXd& y = b.solver.multipliers();
    for (std::size_t i = 0; i < b.rows.size(); ++i) multipliers_(b.rows[i]) = y(i);
  }
  return total;
}

void SplitCondensedQp::set_bounds(const Eigen::VectorXd& lower,
                                  const Eigen::VectorXd& upper) noexcept {
  for (Block& b : blocks_) {
    for (std::size_t i = 0; i < b.rows.size(); ++i) {
      b.lower(static_cast<Eigen::Index>(i)) = lower(b.rows[i]);
      b.upper(static_cast<Eigen::Index>(i)) = upper(b.rows[i]);
    }
  }
}

void SplitCondensedQp::shift_working_sets(int row_shift) noexcept {
  for (std::size_t index = 0; index < blocks_.size(); ++index) {
    Block& b = blocks_[index];
    std::size_t count = 0;
    for (const ocp::ActiveBound& bound : b.solver.active_set()) {
      const int row = b.rows[bound.row] - row_shift;
      if (row < 0 || row >= static_cast<int>(block_of_row_.size())) continue;
      if (block_of_row_[row] != static_cast<int>(index)) continue;
      b.shifted[count++] = {local_row_[row], bound.side};
    }
    b.solver.set_working_set({b.shifted.data(), count});
  }
}

void SplitCondensedQp::clear_working_sets() noexcept {
  for (Block& b : blocks_) b.solver.clear_working_set();
}

int SplitCondensedQp::active_count() const noexcept {
  int count = 0;
  for (const Block& b : blocks_) count += static_cast<int>(b.solver.active_set().size());
  return count;
}

}  // namespace furrow::lmpc
