// Sparse primal-dual interior point on the stacked OCP QP; KKT systems factorised by CHOLMOD.

#include "furrow/ocp/sparse_ipm.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "qp_solve_inputs.hpp"

namespace furrow::ocp {
namespace {

constexpr double kFractionToBoundary = 0.995;
constexpr double kColdSlackFloor = 1.0;
constexpr double kWarmFloor = 1e-3;
constexpr double kMinRegularization = 1e-9;  // Keeps LDL' pivots of zero Hessian rows sane.
constexpr int kRefinementSteps = 3;

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Eigen's simplicial LDL' with a solve that reuses CHOLMOD's dense workspaces (cholmod_solve2),
/// where the stock solve() returns a newly allocated vector on every call.
class ReusingLdlt : public Eigen::CholmodSimplicialLDLT<SparseMatrix, Eigen::Lower> {
 public:
  ReusingLdlt() = default;
  ReusingLdlt(const ReusingLdlt&) = delete;
  ReusingLdlt& operator=(const ReusingLdlt&) = delete;
  ~ReusingLdlt() {
    for (cholmod_dense** d : {&x_, &y_, &e_}) {
      if (*d != nullptr) cholmod_free_dense(d, &cholmod());
    }
  }

  /// x = K^-1 b; false if CHOLMOD reports a failure.
  bool solve_into(Eigen::VectorXd& b, Eigen::VectorXd& x) {
    cholmod_dense rhs = Eigen::viewAsCholmod(b);
    if (cholmod_solve2(CHOLMOD_A, m_cholmodFactor, &rhs, nullptr, &x_, nullptr, &y_, &e_,
                       &cholmod()) == 0) {
      return false;
    }
    x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x_->x), b.size());
    return true;
  }

  long factor_nonzeros() const {
    if (m_cholmodFactor == nullptr || m_cholmodFactor->is_super) return 0;
    // ColCount holds the column counts of L from the symbolic analysis (nz is numeric-only).
    const int* column_counts = static_cast<const int*>(m_cholmodFactor->ColCount);
    long sum = 0;
    for (std::size_t j = 0; j < m_cholmodFactor->n; ++j) sum += column_counts[j];
    return sum;
  }

 private:
  cholmod_dense* x_ = nullptr;
  cholmod_dense* y_ = nullptr;
  cholmod_dense* e_ = nullptr;
};

/// A sparse matrix whose pattern is fixed at setup; values are rewritten in the order the
/// entries were first emitted, through their precomputed positions in valuePtr().
class FixedPatternMatrix {
 public:
  void begin_pattern() { triplets_.clear(); }
  void emit_pattern(int row, int col) { triplets_.emplace_back(row, col, 1.0); }
  void end_pattern(int rows, int cols) {
    matrix_.resize(rows, cols);
    matrix_.setFromTriplets(triplets_.begin(), triplets_.end());
    matrix_.makeCompressed();
    positions_.resize(triplets_.size());
    for (std::size_t t = 0; t < triplets_.size(); ++t) {
      positions_[t] = static_cast<int>(&matrix_.coeffRef(triplets_[t].row(), triplets_[t].col()) -
                                       matrix_.valuePtr());
    }
    triplets_.clear();
    triplets_.shrink_to_fit();
  }
  void begin_values() { next_ = 0; }
  void emit_value(double value) { matrix_.valuePtr()[positions_[next_++]] = value; }
  const SparseMatrix& matrix() const { return matrix_; }

 private:
  std::vector<Eigen::Triplet<double, int>> triplets_;
  std::vector<int> positions_;
  std::size_t next_ = 0;
  SparseMatrix matrix_;
};

}  // namespace

class SparseIpmSolver::Impl {
 public:
  Impl(const OcpQpDimensions& d, const QpSolverOptions& o, bool fixed_x0)
      : dims_(d), options_(o), fixed_x0_(fixed_x0), n_(d.horizon), nx_(d.nx), nu_(d.nu) {
    x_offset_.assign(static_cast<std::size_t>(n_ + 1), -1);
    u_offset_.assign(static_cast<std::size_t>(n_), -1);
    int next = 0;
    for (int k = 0; k <= n_; ++k) {
      if (!(k == 0 && fixed_x0_)) {
        x_offset_[k] = next;
        next += nx_;
      }
      if (k < n_) {
        u_offset_[k] = next;
        next += nu_;
      }
    }
    primal_ = next;
    dual_ = n_ * nx_;
    rho_ = std::max(o.regularization, kMinRegularization);
    delta_ = rho_;

    assemble(true);
    for (Eigen::VectorXd* v :
         {&w_,          &dw_,         &g0_,         &rw_,         &lower_,     &upper_,
          &has_lower_,  &has_upper_,  &s_lower_,    &s_upper_,    &lam_lower_, &lam_upper_,
          &ds_lower_,   &ds_upper_,   &dlam_lower_, &dlam_upper_, &res_lower_, &res_upper_,
          &corr_lower_, &corr_upper_, &hessian_,    &hw_}) {
      v->setZero(primal_);
    }
    for (Eigen::VectorXd* v : {&pi_, &dpi_, &e_, &rd_, &cw_}) v->setZero(dual_);
    for (Eigen::VectorXd* v : {&rhs_, &step_, &correction_, &residual_}) {
      v->setZero(primal_ + dual_);
    }
    ldlt_.analyzePattern(kkt_.matrix());
    if (ldlt_.info() != Eigen::Success)
      throw std::runtime_error("CHOLMOD symbolic analysis failed");
  }

  SparseIpmSolver::KktStatistics statistics() const {
    return {static_cast<long>(primal_ + dual_), static_cast<long>(kkt_.matrix().nonZeros()),
            ldlt_.factor_nonzeros()};
  }

  QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept {
    QpSolveReport report;
    qp_ = &qp;
    load(qp);
    const QpTimeBudget budget(options_.max_time_us);
    start(qp, solution);
    for (int iteration = 0;; ++iteration) {
      const double internal = residuals();
      if (!std::isfinite(internal)) {
        return finish(solution, report, iteration, QpStatus::non_finite,
                      "iterates became non-finite");
      }
      if (internal <= options_.tolerance) {
        export_solution(solution);
        report.kkt_residual = kkt_residual(qp, solution);
        if (report.kkt_residual <= options_.tolerance) {
          return finish(solution, report, iteration, QpStatus::converged, "converged");
        }
      }
      if (iteration == options_.max_iterations) {
        return finish(solution, report, iteration, QpStatus::max_iterations,
                      "iteration limit reached before the KKT residual met the tolerance");
      }
      if (primal_residual_ <= usable_residual(options_) && budget.spent(iteration)) {
        return finish(solution, report, iteration, QpStatus::max_time_reached, kTimeBudgetMessage);
      }
      hessian_ = lam_lower_.cwiseQuotient(s_lower_) + lam_upper_.cwiseQuotient(s_upper_);
      assemble(false);
      ldlt_.factorize(kkt_.matrix());
      if (ldlt_.info() != Eigen::Success) {
        return finish(solution, report, iteration, QpStatus::numerical_error,
                      "CHOLMOD LDL' factorisation of the KKT matrix failed");
      }
      if (!newton_step()) {
        return finish(solution, report, iteration, QpStatus::numerical_error,
                      "CHOLMOD solve with the KKT factor failed");
      }
    }
  }

 private:
  /// Writes the KKT matrix (lower triangle), the Hessian H (both triangles) and C in one fixed
  /// order: in pattern mode records positions, otherwise the values of the current iterate.
  void assemble(bool pattern) {
    const OcpQp* qp = pattern ? nullptr : qp_;
    if (pattern) {
      kkt_.begin_pattern();
      hess_.begin_pattern();
      dyn_.begin_pattern();
    } else {
      kkt_.begin_values();
      hess_.begin_values();
      dyn_.begin_values();
    }
    auto kkt = [&](int row, int col, double value) {
      pattern ? kkt_.emit_pattern(row, col) : kkt_.emit_value(value);
    };
    auto hess = [&](int row, int col, double value) {
      pattern ? hess_.emit_pattern(row, col) : hess_.emit_value(value);
    };
    auto dyn = [&](int row, int col, double value) {
      pattern ? dyn_.emit_pattern(row, col) : dyn_.emit_value(value);
    };
    for (int k = 0; k <= n_; ++k) {
      const int xo = x_offset_[k];
      const int uo = k < n_ ? u_offset_[k] : -1;
      if (xo >= 0) {
        for (int j = 0; j < nx_; ++j) {
          for (int i = 0; i < nx_; ++i) {
            const double h = pattern ? 0.0 : qp->Q[k](i, j);
            hess(xo + i, xo + j, h);
            if (i > j) kkt(xo + i, xo + j, h);
            if (i == j) kkt(xo + i, xo + j, h + hessian_[xo + i] + rho_);
          }
        }
      }
      if (uo >= 0) {
        for (int j = 0; j < nu_; ++j) {
          if (xo >= 0) {
            for (int i = 0; i < nx_; ++i) {
              const double h = pattern ? 0.0 : qp->S[k](j, i);
              hess(xo + i, uo + j, h);  // S' block above the diagonal.
            }
          }
          for (int i = 0; i < nu_; ++i) {
            const double h = pattern ? 0.0 : qp->R[k](i, j);
            hess(uo + i, uo + j, h);
            if (i > j) kkt(uo + i, uo + j, h);
            if (i == j) kkt(uo + i, uo + j, h + hessian_[uo + i] + rho_);
          }
        }
        if (xo >= 0) {
          for (int j = 0; j < nx_; ++j) {
            for (int i = 0; i < nu_; ++i) {
              const double h = pattern ? 0.0 : qp->S[k](i, j);
              hess(uo + i, xo + j, h);
              kkt(uo + i, xo + j, h);
            }
          }
        }
      }
    }
    for (int k = 0; k < n_; ++k) {
      const int row = k * nx_;
      const int xo = x_offset_[k];
      const int uo = u_offset_[k];
      const int next = x_offset_[k + 1];
      if (xo >= 0) {
        for (int j = 0; j < nx_; ++j) {
          for (int i = 0; i < nx_; ++i) {
            const double a = pattern ? 0.0 : qp->A[k](i, j);
            dyn(row + i, xo + j, a);
            kkt(primal_ + row + i, xo + j, a);
          }
        }
      }
      for (int j = 0; j < nu_; ++j) {
        for (int i = 0; i < nx_; ++i) {
          const double bij = pattern ? 0.0 : qp->B[k](i, j);
          dyn(row + i, uo + j, bij);
          kkt(primal_ + row + i, uo + j, bij);
        }
      }
      for (int i = 0; i < nx_; ++i) {
        dyn(row + i, next + i, -1.0);
        kkt(primal_ + row + i, next + i, -1.0);
      }
    }
    for (int i = 0; i < dual_; ++i) kkt(primal_ + i, primal_ + i, -delta_);
    if (pattern) {
      kkt_.end_pattern(primal_ + dual_, primal_ + dual_);
      hess_.end_pattern(primal_, primal_);
      dyn_.end_pattern(dual_, primal_);
    }
  }

  /// Gradient and dynamics constants, with a fixed x_0 folded in, and bound masks.
  void load(const OcpQp& qp) {
    const Eigen::VectorXd& x0 = qp.initial_state;
    assemble(false);  // H and C values (the KKT diagonal is rewritten before each factorisation).
    for (int k = 0; k <= n_; ++k) {
      const int xo = x_offset_[k];
      if (xo >= 0) {
        g0_.segment(xo, nx_) = qp.q[k];
        load_bounds(xo, qp.x_lower[k], qp.x_upper[k]);
      }
      if (k == n_) break;
      const int uo = u_offset_[k];
      if (nu_ > 0) {
        g0_.segment(uo, nu_) = qp.r[k];
        if (xo < 0) {
          for (int i = 0; i < nu_; ++i) g0_[uo + i] += qp.S[k].row(i).dot(x0);
        }
        load_bounds(uo, qp.u_lower[k], qp.u_upper[k]);
      }
      e_.segment(k * nx_, nx_) = qp.b[k];
      if (xo < 0) {
        for (int i = 0; i < nx_; ++i) e_[i] += qp.A[0].row(i).dot(x0);
      }
    }
    bound_count_ = static_cast<int>(has_lower_.sum() + has_upper_.sum());
  }

  void load_bounds(int offset, const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
    for (Eigen::Index i = 0; i < l.size(); ++i) {
      const bool hl = std::isfinite(l[i]);
      const bool hu = std::isfinite(u[i]);
      has_lower_[offset + i] = hl ? 1.0 : 0.0;
      has_upper_[offset + i] = hu ? 1.0 : 0.0;
      lower_[offset + i] = hl ? l[i] : 0.0;
      upper_[offset + i] = hu ? u[i] : 0.0;
    }
  }

  void start(const OcpQp& qp, const OcpQpSolution& guess) {
    const bool warm = options_.warm_start;
    w_.setZero();
    pi_.setZero();
    if (warm) {
      for (int k = 0; k <= n_; ++k) {
        if (x_offset_[k] >= 0) {
          w_.segment(x_offset_[k], nx_) = guess.x[k];
          lam_lower_.segment(x_offset_[k], nx_) = guess.lam_x_lower[k];
          lam_upper_.segment(x_offset_[k], nx_) = guess.lam_x_upper[k];
        }
        if (k == n_) break;
        if (nu_ > 0) {
          w_.segment(u_offset_[k], nu_) = guess.u[k];
          lam_lower_.segment(u_offset_[k], nu_) = guess.lam_u_lower[k];
          lam_upper_.segment(u_offset_[k], nu_) = guess.lam_u_upper[k];
        }
        pi_.segment(k * nx_, nx_) = guess.pi[k];
      }
    }
    const double floor = warm ? kWarmFloor : kColdSlackFloor;
    for (int i = 0; i < primal_; ++i) {
      s_lower_[i] = has_lower_[i] > 0.0 ? std::max(w_[i] - lower_[i], floor) : 1.0;
      s_upper_[i] = has_upper_[i] > 0.0 ? std::max(upper_[i] - w_[i], floor) : 1.0;
      if (warm) {
        lam_lower_[i] = has_lower_[i] * std::max(lam_lower_[i], kWarmFloor);
        lam_upper_[i] = has_upper_[i] * std::max(lam_upper_[i], kWarmFloor);
      } else {
        lam_lower_[i] = has_lower_[i] / s_lower_[i];
        lam_upper_[i] = has_upper_[i] / s_upper_[i];
      }
    }
    (void)qp;
  }

  double residuals() {
    hw_.noalias() = hess_.matrix() * w_;
    rw_ = hw_ + g0_ + lam_upper_ - lam_lower_;
    rw_.noalias() += dyn_.matrix().transpose() * pi_;
    cw_.noalias() = dyn_.matrix() * w_;
    rd_ = cw_ + e_;
    res_lower_ = has_lower_.cwiseProduct(w_ - lower_ - s_lower_);
    res_upper_ = has_upper_.cwiseProduct(upper_ - w_ - s_upper_);
    const double comp_sum = s_lower_.dot(lam_lower_) + s_upper_.dot(lam_upper_);
    mu_ = bound_count_ > 0 ? comp_sum / bound_count_ : 0.0;
    const double comp = std::max(s_lower_.cwiseProduct(lam_lower_).maxCoeff(),
                                 s_upper_.cwiseProduct(lam_upper_).maxCoeff());
    primal_residual_ = std::max({rd_.cwiseAbs().maxCoeff(), res_lower_.cwiseAbs().maxCoeff(),
                                 res_upper_.cwiseAbs().maxCoeff()});
    return std::max({rw_.cwiseAbs().maxCoeff(), primal_residual_, comp});
  }

  /// Solves the KKT system for the right-hand side in rhs_ into step_, refined against the
  /// unregularised matrix [H + D, C'; C, 0].
  bool kkt_solve() {
    if (!ldlt_.solve_into(rhs_, step_)) return false;
    for (int pass = 0; pass < kRefinementSteps; ++pass) {
      auto step_w = step_.head(primal_);
      auto step_pi = step_.tail(dual_);
      hw_.noalias() = hess_.matrix() * step_w;
      residual_.head(primal_) = rhs_.head(primal_) - hw_ - hessian_.cwiseProduct(step_w);
      residual_.head(primal_).noalias() -= dyn_.matrix().transpose() * step_pi;
      cw_.noalias() = dyn_.matrix() * step_w;
      residual_.tail(dual_) = rhs_.tail(dual_) - cw_;
      if (!ldlt_.solve_into(residual_, correction_)) return false;
      step_ += correction_;
    }
    return true;
  }

  bool direction(double sigma_mu, bool corrector) {
    auto rhs_w = rhs_.head(primal_);
    if (corrector) {
      rhs_w = -(rw_ + lam_lower_ - lam_upper_ +
                (has_lower_.array() * (corr_lower_.array() - sigma_mu) +
                 lam_lower_.array() * res_lower_.array())
                    .matrix()
                    .cwiseQuotient(s_lower_) -
                (has_upper_.array() * (corr_upper_.array() - sigma_mu) +
                 lam_upper_.array() * res_upper_.array())
                    .matrix()
                    .cwiseQuotient(s_upper_));
    } else {
      rhs_w = -(rw_ + lam_lower_ - lam_upper_ +
                (has_lower_.array() * -sigma_mu + lam_lower_.array() * res_lower_.array())
                    .matrix()
                    .cwiseQuotient(s_lower_) -
                (has_upper_.array() * -sigma_mu + lam_upper_.array() * res_upper_.array())
                    .matrix()
                    .cwiseQuotient(s_upper_));
    }
    rhs_.tail(dual_) = -rd_;
    if (!kkt_solve()) return false;
    dw_ = step_.head(primal_);
    dpi_ = step_.tail(dual_);
    ds_lower_ = has_lower_.cwiseProduct(dw_ + res_lower_);
    ds_upper_ = has_upper_.cwiseProduct(res_upper_ - dw_);
    const double c = corrector ? 1.0 : 0.0;
    dlam_lower_.array() =
        -(has_lower_.array() * (c * corr_lower_.array() - sigma_mu) +
          s_lower_.array() * lam_lower_.array() + lam_lower_.array() * ds_lower_.array()) /
        s_lower_.array();
    dlam_upper_.array() =
        -(has_upper_.array() * (c * corr_upper_.array() - sigma_mu) +
          s_upper_.array() * lam_upper_.array() + lam_upper_.array() * ds_upper_.array()) /
        s_upper_.array();
    return true;
  }

  double max_step() const {
    double alpha = 1.0 / kFractionToBoundary;
    for (int i = 0; i < primal_; ++i) {
      if (ds_lower_[i] < 0.0) alpha = std::min(alpha, -s_lower_[i] / ds_lower_[i]);
      if (ds_upper_[i] < 0.0) alpha = std::min(alpha, -s_upper_[i] / ds_upper_[i]);
      if (dlam_lower_[i] < 0.0) alpha = std::min(alpha, -lam_lower_[i] / dlam_lower_[i]);
      if (dlam_upper_[i] < 0.0) alpha = std::min(alpha, -lam_upper_[i] / dlam_upper_[i]);
    }
    return std::min(1.0, kFractionToBoundary * alpha);
  }

  bool newton_step() {
    double alpha = 1.0;
    if (bound_count_ == 0) {
      if (!direction(0.0, false)) return false;
    } else {
      if (!direction(0.0, false)) return false;
      const double a = max_step();
      const double comp_affine = (s_lower_ + a * ds_lower_).dot(lam_lower_ + a * dlam_lower_) +
                                 (s_upper_ + a * ds_upper_).dot(lam_upper_ + a * dlam_upper_);
      const double ratio = mu_ > 0.0 ? std::clamp(comp_affine / bound_count_ / mu_, 0.0, 1.0) : 0.0;
      corr_lower_ = ds_lower_.cwiseProduct(dlam_lower_);
      corr_upper_ = ds_upper_.cwiseProduct(dlam_upper_);
      if (!direction(ratio * ratio * ratio * mu_, true)) return false;
      alpha = max_step();
    }
    w_ += alpha * dw_;
    pi_ += alpha * dpi_;
    s_lower_ += alpha * ds_lower_;
    s_upper_ += alpha * ds_upper_;
    lam_lower_ += alpha * dlam_lower_;
    lam_upper_ += alpha * dlam_upper_;
    return true;
  }

  void export_solution(OcpQpSolution& s) const {
    const OcpQp& qp = *qp_;
    for (int k = 0; k <= n_; ++k) {
      const int xo = x_offset_[k];
      if (xo >= 0) {
        s.x[k] = w_.segment(xo, nx_);
        s.lam_x_lower[k] = lam_lower_.segment(xo, nx_);
        s.lam_x_upper[k] = lam_upper_.segment(xo, nx_);
      } else {
        s.x[k] = qp.initial_state;
        s.lam_x_lower[k].setZero();
        s.lam_x_upper[k].setZero();
      }
      if (k == n_) break;
      if (nu_ > 0) {
        s.u[k] = w_.segment(u_offset_[k], nu_);
        s.lam_u_lower[k] = lam_lower_.segment(u_offset_[k], nu_);
        s.lam_u_upper[k] = lam_upper_.segment(u_offset_[k], nu_);
      }
      s.pi[k] = pi_.segment(k * nx_, nx_);
    }
    if (fixed_x0_) {
      // x_0's stationarity row: lam_initial = Q_0 x_0 + S_0' u_0 + q_0 + A_0' pi_0.
      for (int i = 0; i < nx_; ++i) {
        s.lam_initial[i] = qp.Q[0].row(i).dot(s.x[0]) + qp.S[0].col(i).dot(s.u[0]) + qp.q[0][i] +
                           qp.A[0].col(i).dot(s.pi[0]);
      }
    } else {
      s.lam_initial.setZero();
    }
  }

  QpSolveReport& finish(OcpQpSolution& solution, QpSolveReport& report, int iterations,
                        QpStatus status, std::string_view message) {
    report.iterations = iterations;
    report.status = status;
    report.message = message;
    if (status == QpStatus::converged) {
      report.objective = qp_objective(*qp_, solution);
      report.solution_usable = true;
      return report;
    }
    if (status == QpStatus::max_iterations || status == QpStatus::max_time_reached) {
      export_solution(solution);
      const KktResiduals parts = kkt_residuals(*qp_, solution);
      report.kkt_residual = parts.max();
      report.objective = qp_objective(*qp_, solution);
      const double usable = usable_residual(options_);
      report.solution_usable =
          std::isfinite(report.kkt_residual) && parts.dynamics <= usable && parts.bounds <= usable;
      return report;
    }
    report.kkt_residual = kInfinity;
    return report;
  }

  OcpQpDimensions dims_;
  QpSolverOptions options_;
  bool fixed_x0_;
  int n_, nx_, nu_;
  int primal_ = 0, dual_ = 0;
  double rho_ = 0.0, delta_ = 0.0;
  int bound_count_ = 0;
  double mu_ = 0.0;
  double primal_residual_ = 0.0;  ///< Dynamics and bound rows, of the last residuals() call.
  const OcpQp* qp_ = nullptr;
  std::vector<int> x_offset_, u_offset_;

  FixedPatternMatrix kkt_, hess_, dyn_;
  ReusingLdlt ldlt_;

  Eigen::VectorXd w_, dw_, g0_, rw_, hw_, pi_, dpi_, e_, rd_, cw_;
  Eigen::VectorXd lower_, upper_, has_lower_, has_upper_, s_lower_, s_upper_, lam_lower_,
      lam_upper_, ds_lower_, ds_upper_, dlam_lower_, dlam_upper_, res_lower_, res_upper_,
      corr_lower_, corr_upper_, hessian_;
  Eigen::VectorXd rhs_, step_, correction_, residual_;
};

SparseIpmSolver::SparseIpmSolver() = default;
SparseIpmSolver::~SparseIpmSolver() = default;

void SparseIpmSolver::setup(const OcpQpDimensions& dimensions, const QpSolverOptions& options) {
  require_valid_setup(dimensions, options);
  impl_[0] = std::make_unique<Impl>(dimensions, options, true);
  impl_[1] = std::make_unique<Impl>(dimensions, options, false);
  dims_ = dimensions;
}

QpSolveReport SparseIpmSolver::solve(const OcpQp& qp, OcpQpSolution& solution) noexcept {
  QpSolveReport report;
  report.kkt_residual = kInfinity;
  if (!impl_[0]) {
    report.status = QpStatus::invalid_input;
    report.message = "solve() called before setup()";
    return report;
  }
  if (!accept_solve_inputs(qp, solution, dims_, report)) return report;
  return impl_[qp.initial_state_fixed ? 0 : 1]->solve(qp, solution);
}

SparseIpmSolver::KktStatistics SparseIpmSolver::kkt_statistics() const noexcept {
  if (!impl_[0]) return {};
  return impl_[0]->statistics();
}

}  // namespace furrow::ocp
