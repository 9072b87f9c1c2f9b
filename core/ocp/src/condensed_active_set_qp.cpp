// The dual active-set method on the precomputed dual Hessian G = C H^{-1} C'.
//
// With signed multipliers u (one per active row, the sign of its side) the iterate is
//   x = x0 - M_W u_W,   C x = C x0 - G_:W u_W,
// and the active rows hold with equality: G_WW u_W = C_W x0 - b_W. Adding the violated row p on
// side s moves u_p by t s and u_W by -t s G_WW^{-1} G_Wp, which keeps the active rows on their
// bounds and reduces p's violation by t (G_pp - G_pW G_WW^{-1} G_Wp).

#include "furrow/ocp/condensed_active_set_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace furrow::ocp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double sign_of(BoundSide side) noexcept {
  return side == BoundSide::upper ? 1.0 : -1.0;
}

// The active block is at most ~n square and touched once per step: plain loops over raw
// columns beat Eigen's dynamic-size expression setup at these sizes (q <= 15 in the LMPC).

/// x := L^{-1} x for the leading q x q block of column-major lower-triangular L.
void forward_substitute(const double* factor, Eigen::Index stride, const double* inverse_diagonal,
                        int q, double* x) noexcept {
  for (int j = 0; j < q; ++j) {
    const double v = x[j] * inverse_diagonal[j];
    x[j] = v;
    const double* column = factor + j * stride;
    for (int i = j + 1; i < q; ++i) x[i] -= v * column[i];
  }
}

/// x := L^{-T} x: a dot product with the part of column i below the diagonal.
void backward_substitute(const double* factor, Eigen::Index stride, const double* inverse_diagonal,
                         int q, double* x) noexcept {
  for (int i = q - 1; i >= 0; --i) {
    const double* column = factor + i * stride;
    double v = x[i];
    for (int j = i + 1; j < q; ++j) v -= column[j] * x[j];
    x[i] = v * inverse_diagonal[i];
  }
}

std::string shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
}

}  // namespace

void CondensedActiveSetQp::setup(const Eigen::MatrixXd& hessian, const Eigen::MatrixXd& constraints,
                                 const CondensedActiveSetOptions& options) {
  ready_ = false;
  if (options.max_iterations < 1) {
    throw std::invalid_argument("CondensedActiveSetOptions::max_iterations must be >= 1, got " +
                                std::to_string(options.max_iterations));
  }
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw std::invalid_argument("CondensedActiveSetOptions::tolerance must be finite and > 0");
  }
  if (!(options.dependence_tolerance > 0.0 && options.dependence_tolerance < 1.0)) {
    throw std::invalid_argument(
        "CondensedActiveSetOptions::dependence_tolerance must be in (0, 1)");
  }
  const Eigen::Index n = hessian.rows();
  if (n < 1 || hessian.cols() != n) {
    throw std::invalid_argument("hessian must be square with at least one row, got " +
                                shape(hessian));
  }
  if (constraints.cols() != n) {
    throw std::invalid_argument("constraints must have " + std::to_string(n) +
                                " columns (the hessian's size), got " + shape(constraints));
  }
  if (!hessian.allFinite()) throw std::invalid_argument("hessian holds NaN or infinity");
  if (!constraints.allFinite()) throw std::invalid_argument("constraints hold NaN or infinity");
  const double scale = std::max(1.0, hessian.cwiseAbs().maxCoeff());
  if ((hessian - hessian.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw std::invalid_argument("hessian is not symmetric (to 1e-12 relative)");
  }
  const Eigen::LLT<Eigen::MatrixXd> factor(hessian);
  if (factor.info() != Eigen::Success) {
    throw std::invalid_argument("hessian is not positive definite (Cholesky failed)");
  }

  const Eigen::Index m = constraints.rows();
  variables_ = static_cast<int>(n);
  constraints_count_ = static_cast<int>(m);
  constraints_transposed_ = constraints.transpose();
  Eigen::MatrixXd inverse = factor.solve(Eigen::MatrixXd::Identity(n, n));
  inverse = 0.5 * (inverse + inverse.transpose()).eval();
  primal_map_ = factor.solve(constraints.transpose());
  // One product each gives (x0, C x0) from g and (H x, C x) from x.
  unconstrained_map_.resize(n + m, n);
  unconstrained_map_.topRows(n) = -inverse;
  unconstrained_map_.bottomRows(m) = -(constraints * inverse);
  residual_map_.resize(n + m, n);
  residual_map_.topRows(n) = hessian;
  residual_map_.bottomRows(m) = constraints;
  const Eigen::MatrixXd dual = constraints * primal_map_;
  dual_hessian_ = 0.5 * (dual + dual.transpose());
  inverse_row_norm_.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double g = dual_hessian_(i, i);
    inverse_row_norm_(i) = g > 0.0 ? 1.0 / std::sqrt(g) : 0.0;
  }

  const Eigen::Index max_active = std::min(n, m);
  unconstrained_.setZero(n + m);
  products_.setZero(n + m);
  rows_.setZero(m);
  schur_factor_.setZero(max_active, max_active);
  inverse_diagonal_.setZero(max_active);
  schur_column_.setZero(max_active);
  forward_.setZero(max_active);
  direction_.setZero(max_active);
  work_.setZero(max_active);
  active_.assign(static_cast<std::size_t>(max_active), ActiveBound{});
  active_multipliers_.assign(static_cast<std::size_t>(max_active), 0.0);
  row_side_.assign(static_cast<std::size_t>(m), 0);
  active_count_ = 0;
  working_.assign(static_cast<std::size_t>(max_active), ActiveBound{});
  working_count_ = 0;
  solution_.setZero(n);
  multipliers_.setZero(m);
  constraint_values_.setZero(m);
  stationarity_.setZero(n);
  options_ = options;
  ready_ = true;
}

bool CondensedActiveSetQp::set_working_set(std::span<const ActiveBound> bounds) noexcept {
  working_count_ = 0;
  if (!ready_ || bounds.size() > working_.size()) return false;
  std::fill(row_side_.begin(), row_side_.end(), std::int8_t{0});
  bool valid = true;
  for (const ActiveBound& bound : bounds) {
    if (bound.row < 0 || bound.row >= constraints() || row_side_[bound.row] != 0) {
      valid = false;
      break;
    }
    row_side_[bound.row] = 1;
  }
  std::fill(row_side_.begin(), row_side_.end(), std::int8_t{0});
  if (!valid) return false;
  std::copy(bounds.begin(), bounds.end(), working_.begin());
  working_count_ = static_cast<int>(bounds.size());
  return true;
}

double CondensedActiveSetQp::bound_of(int row, BoundSide side) const noexcept {
  return side == BoundSide::upper ? upper_[row] : lower_[row];
}

void CondensedActiveSetQp::project_candidate(int row) noexcept {
  const int q = active_count_;
  const double* g = dual_hessian_.col(row).data();
  double* forward = forward_.data();
  for (int j = 0; j < q; ++j) schur_column_(j) = forward[j] = g[active_[j].row];
  const double* factor = schur_factor_.data();
  const Eigen::Index stride = schur_factor_.rows();
  forward_substitute(factor, stride, inverse_diagonal_.data(), q, forward);
  double norm2 = 0.0;
  for (int j = 0; j < q; ++j) norm2 += forward[j] * forward[j];
  candidate_schur_ = g[row] - norm2;
  double* direction = direction_.data();
  for (int j = 0; j < q; ++j) direction[j] = forward[j];
  backward_substitute(factor, stride, inverse_diagonal_.data(), q, direction);
}

void CondensedActiveSetQp::solve_active_schur(const double* rhs, double* out) const noexcept {
  const int q = active_count_;
  for (int j = 0; j < q; ++j) out[j] = rhs[j];
  forward_substitute(schur_factor_.data(), schur_factor_.rows(), inverse_diagonal_.data(), q, out);
  backward_substitute(schur_factor_.data(), schur_factor_.rows(), inverse_diagonal_.data(), q, out);
}

bool CondensedActiveSetQp::append_active(int row, BoundSide side,
                                         double signed_multiplier) noexcept {
  const int q = active_count_;
  if (q >= static_cast<int>(active_.size())) return false;
  for (int j = 0; j < q; ++j) schur_factor_(q, j) = forward_(j);
  schur_factor_(q, q) = std::sqrt(candidate_schur_);
  inverse_diagonal_(q) = 1.0 / schur_factor_(q, q);
  active_[q] = {row, side};
  active_multipliers_[q] = signed_multiplier;
  row_side_[row] = static_cast<std::int8_t>(side);
  ++active_count_;
  return true;
}

void CondensedActiveSetQp::remove_active(int k) noexcept {
  const int q = active_count_;
  // Deleting row and column k of G_WW = L L' leaves the leading block and the rows below k
  // unchanged except the trailing block, which absorbs column k: L33 L33' + l32 l32'.
  for (int i = k + 1; i < q; ++i) work_(i) = schur_factor_(i, k);
  for (int i = k + 1; i < q; ++i) {
    const double diagonal = schur_factor_(i, i);
    // Entries of a Cholesky factor of G are bounded by sqrt(max G_ii): no overflow to guard.
    const double r = std::sqrt(diagonal * diagonal + work_(i) * work_(i));
    const double c = r / diagonal;
    const double s = work_(i) / diagonal;
    schur_factor_(i, i) = r;
    for (int l = i + 1; l < q; ++l) {
      schur_factor_(l, i) = (schur_factor_(l, i) + s * work_(l)) / c;
      work_(l) = c * work_(l) - s * schur_factor_(l, i);
    }
  }
  // Close the gap; every source entry lies at or after its destination in this order.
  for (int b = 0; b + 1 < q; ++b) {
    const int source_b = b < k ? b : b + 1;
    for (int a = b; a + 1 < q; ++a) {
      const int source_a = a < k ? a : a + 1;
      schur_factor_(a, b) = schur_factor_(source_a, source_b);
    }
  }
  for (int a = k; a + 1 < q; ++a) inverse_diagonal_(a) = 1.0 / schur_factor_(a, a);
  row_side_[active_[k].row] = 0;
  for (int j = k; j + 1 < q; ++j) {
    active_[j] = active_[j + 1];
    active_multipliers_[j] = active_multipliers_[j + 1];
  }
  --active_count_;
}

QpSolveReport CondensedActiveSetQp::solve(const Eigen::VectorXd& gradient,
                                          const Eigen::VectorXd& lower,
                                          const Eigen::VectorXd& upper,
                                          ActiveSetStart start) noexcept {
  QpSolveReport report;
  if (!ready_ || gradient.size() != variables() || lower.size() != constraints() ||
      upper.size() != constraints()) {
    report.status = QpStatus::invalid_input;
    report.message = "gradient or bound sizes differ from setup, or no setup";
    return report;
  }
  if (!gradient.allFinite()) {
    report.status = QpStatus::non_finite;
    report.message = "gradient holds NaN or infinity";
    return report;
  }
  const int m = constraints();
  for (int i = 0; i < m; ++i) {
    if (std::isnan(lower(i)) || std::isnan(upper(i))) {
      report.status = QpStatus::non_finite;
      report.message = "a row bound is NaN";
      return report;
    }
    if (lower(i) > upper(i) || lower(i) == kInf || upper(i) == -kInf) {
      report.status = QpStatus::infeasible;
      report.message = "a row's lower bound exceeds its upper bound, or is +infinity";
      return report;
    }
  }
  lower_ = lower.data();
  upper_ = upper.data();
  const double tolerance = options_.tolerance;
  const int max_active = static_cast<int>(active_.size());

  unconstrained_.noalias() = unconstrained_map_ * gradient;
  const double* unconstrained_rows = unconstrained_.data() + variables_;
  std::fill(row_side_.begin(), row_side_.end(), std::int8_t{0});
  active_count_ = 0;
  int iterations = 0;

  auto stop = [&](QpStatus status, std::string_view message) noexcept {
    report.status = status;
    report.message = message;
    report.iterations = iterations;
    return finish(gradient, lower, upper, report);
  };

  if (start == ActiveSetStart::working_set) {
    for (int w = 0; w < working_count_; ++w) {
      const ActiveBound bound = working_[w];
      if (!std::isfinite(bound_of(bound.row, bound.side))) continue;
      project_candidate(bound.row);
      if (active_count_ >= max_active ||
          !(candidate_schur_ > options_.dependence_tolerance * dual_hessian_(bound.row, bound.row)))
        continue;
      append_active(bound.row, bound.side, 0.0);
    }
    // The working set's equality-constrained optimum; a multiplier of the wrong sign means that
    // row pulls the iterate inward: release the worst and solve again.
    while (active_count_ > 0) {
      for (int j = 0; j < active_count_; ++j) {
        const ActiveBound& bound = active_[j];
        work_(j) = unconstrained_rows[bound.row] - bound_of(bound.row, bound.side);
      }
      solve_active_schur(work_.data(), active_multipliers_.data());
      int worst = -1;
      double most_negative = 0.0;
      for (int j = 0; j < active_count_; ++j) {
        const double lambda = sign_of(active_[j].side) * active_multipliers_[j];
        if (lambda < most_negative) {
          most_negative = lambda;
          worst = j;
        }
      }
      if (worst < 0) break;
      if (iterations >= options_.max_iterations) {
        return stop(QpStatus::max_iterations, "iteration limit while releasing the working set");
      }
      remove_active(worst);
      ++iterations;
    }
  }

  for (;;) {
    double* rows = rows_.data();
    for (int i = 0; i < m; ++i) rows[i] = unconstrained_rows[i];
    for (int j = 0; j < active_count_; ++j) {
      const double u = active_multipliers_[j];
      const double* column = dual_hessian_.col(active_[j].row).data();
      for (int i = 0; i < m; ++i) rows[i] -= u * column[i];
    }
    int candidate = -1;
    BoundSide side = BoundSide::upper;
    double best_score = 0.0;
    for (int i = 0; i < m; ++i) {
      if (row_side_[i] != 0) continue;
      const double above = rows_(i) - upper_[i];
      const double below = lower_[i] - rows_(i);
      const double violation = std::max(above, below);
      if (!(violation > tolerance)) continue;
      if (inverse_row_norm_(i) == 0.0) {
        return stop(QpStatus::infeasible, "a zero constraint row excludes 0 from its bounds");
      }
      const double score = violation * inverse_row_norm_(i);
      if (score > best_score) {
        best_score = score;
        candidate = i;
        side = above >= below ? BoundSide::upper : BoundSide::lower;
      }
    }
    if (candidate < 0) break;

    const double s = sign_of(side);
    const double bound = bound_of(candidate, side);
    const double diagonal = dual_hessian_(candidate, candidate);
    double pending = 0.0;  // The candidate's signed multiplier while it is not yet active.
    for (;;) {
      if (iterations >= options_.max_iterations) {
        return stop(QpStatus::max_iterations, "iteration limit with a constraint still violated");
      }
      project_candidate(candidate);
      const int q = active_count_;
      int release = -1;
      double partial_step = kInf;
      for (int j = 0; j < q; ++j) {
        const double decrease = s * sign_of(active_[j].side) * direction_(j);
        if (decrease > 0.0) {
          const double ratio = sign_of(active_[j].side) * active_multipliers_[j] / decrease;
          if (ratio < partial_step) {
            partial_step = ratio;
            release = j;
          }
        }
      }
      const bool independent =
          q < max_active && candidate_schur_ > options_.dependence_tolerance * diagonal;
      if (!independent && release < 0) {
        return stop(QpStatus::infeasible,
                    "a violated row is a combination of active rows: the constraints are "
                    "inconsistent");
      }
      double value = unconstrained_rows[candidate] - diagonal * pending;
      for (int j = 0; j < q; ++j) value -= schur_column_(j) * active_multipliers_[j];
      const double violation = std::max(0.0, s * (value - bound));
      const double full_step = independent ? violation / candidate_schur_ : kInf;
      const double step = std::min(full_step, partial_step);
      for (int j = 0; j < q; ++j) active_multipliers_[j] -= step * s * direction_(j);
      pending += step * s;
      ++iterations;
      if (full_step <= partial_step) {
        append_active(candidate, side, pending);
        break;
      }
      active_multipliers_[release] = 0.0;
      remove_active(release);
    }
  }
  return stop(QpStatus::converged, "no constraint violated");
}

QpSolveReport CondensedActiveSetQp::finish(const Eigen::VectorXd& gradient,
                                           const Eigen::VectorXd& lower,
                                           const Eigen::VectorXd& upper,
                                           QpSolveReport report) noexcept {
  const int q = active_count_;
  solution_ = unconstrained_.head(variables_);
  multipliers_.setZero();
  for (int j = 0; j < q; ++j) {
    const int row = active_[j].row;
    solution_.noalias() -= active_multipliers_[j] * primal_map_.col(row);
    multipliers_(row) = active_multipliers_[j];
  }
  products_.noalias() = residual_map_ * solution_;
  constraint_values_ = products_.tail(constraints_count_);
  stationarity_ = products_.head(variables_);
  report.objective = 0.5 * solution_.dot(stationarity_) + gradient.dot(solution_);
  stationarity_ += gradient;
  double complementarity = 0.0;
  double dual_sign = 0.0;
  for (int j = 0; j < q; ++j) {
    const ActiveBound& bound = active_[j];
    const double u = active_multipliers_[j];
    stationarity_.noalias() += u * constraints_transposed_.col(bound.row);
    const double gap = constraint_values_(bound.row) - bound_of(bound.row, bound.side);
    complementarity = std::max(complementarity, std::abs(u * gap));
    dual_sign = std::max(dual_sign, -sign_of(bound.side) * u);
  }
  double violation = 0.0;
  for (int i = 0; i < constraints(); ++i) {
    violation =
        std::max({violation, lower(i) - constraint_values_(i), constraint_values_(i) - upper(i)});
  }
  report.kkt_residual =
      std::max({stationarity_.cwiseAbs().maxCoeff(), violation, complementarity, dual_sign});
  if (!std::isfinite(report.kkt_residual) || !solution_.allFinite()) {
    report.status = QpStatus::non_finite;
    report.message = "the iterate is not finite";
  } else if (report.status == QpStatus::converged && report.kkt_residual > options_.tolerance) {
    report.status = QpStatus::numerical_error;
    report.message = "no constraint violated, but the KKT residual exceeds the tolerance";
  }
  report.solution_usable = report.status == QpStatus::converged;
  if (report.status == QpStatus::converged || report.status == QpStatus::max_iterations) {
    std::copy(active_.begin(), active_.begin() + q, working_.begin());
    working_count_ = q;
  } else {
    working_count_ = 0;
  }
  return report;
}

}  // namespace furrow::ocp
