// Mehrotra predictor-corrector interior point whose Newton systems are solved by a Riccati
// recursion. One template serves every size: Eigen::Dynamic in general, compile-time sizes for the
// NMPC QP so that its small products unroll.

#include "furrow/ocp/riccati_ipm.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "qp_solve_inputs.hpp"

namespace furrow::ocp {

class RiccatiIpmSolver::Kernel {
 public:
  virtual ~Kernel() = default;
  virtual QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept = 0;
  virtual bool fixed_size() const noexcept = 0;
};

namespace {

constexpr double kFractionToBoundary = 0.995;
constexpr double kColdSlackFloor = 1.0;  // Slacks start at least this far inside.
constexpr double kWarmFloor = 1e-3;      // Floor of warm-started slacks and multipliers.

/// Box constraints lower <= z <= upper of one stage block, as slacks s and multipliers lam.
/// Absent (infinite) bounds have mask 0, bound 0, s = 1 and lam = 0, so that the masked formulas
/// below stay finite and contribute nothing; the mask is rebuilt at every solve.
template <typename Vec>
struct Box {
  Vec lower, upper, has_lower, has_upper;
  Vec s_lower, s_upper, lam_lower, lam_upper;
  Vec ds_lower, ds_upper, dlam_lower, dlam_upper;
  Vec res_lower, res_upper;    // z - lower - s_lower, upper - z - s_upper.
  Vec corr_lower, corr_upper;  // Mehrotra's second-order term ds_aff .* dlam_aff.
  Vec hessian;                 // lam_lower / s_lower + lam_upper / s_upper.

  void resize(int n) {
    for (Vec* v : {&lower, &upper, &has_lower, &has_upper, &s_lower, &s_upper, &lam_lower,
                   &lam_upper, &ds_lower, &ds_upper, &dlam_lower, &dlam_upper, &res_lower,
                   &res_upper, &corr_lower, &corr_upper, &hessian}) {
      v->setZero(n);
    }
  }

  /// Masks and finite copies of the bounds; `enforced` false drops both (fixed x_0).
  void load(const Eigen::VectorXd& l, const Eigen::VectorXd& u, bool enforced) {
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      const bool hl = enforced && std::isfinite(l[i]);
      const bool hu = enforced && std::isfinite(u[i]);
      has_lower[i] = hl ? 1.0 : 0.0;
      has_upper[i] = hu ? 1.0 : 0.0;
      lower[i] = hl ? l[i] : 0.0;
      upper[i] = hu ? u[i] : 0.0;
    }
  }

  int count() const { return static_cast<int>(has_lower.sum() + has_upper.sum()); }

  /// Slacks from z (floored), multipliers either lam0 (warm) or 1 / s (cold, centred at mu = 1).
  void start(const Vec& z, const Eigen::VectorXd* lam_lower0, const Eigen::VectorXd* lam_upper0) {
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const double floor = lam_lower0 != nullptr ? kWarmFloor : kColdSlackFloor;
      s_lower[i] = has_lower[i] > 0.0 ? std::max(z[i] - lower[i], floor) : 1.0;
      s_upper[i] = has_upper[i] > 0.0 ? std::max(upper[i] - z[i], floor) : 1.0;
      if (lam_lower0 != nullptr) {
        lam_lower[i] = has_lower[i] * std::max((*lam_lower0)[i], kWarmFloor);
        lam_upper[i] = has_upper[i] * std::max((*lam_upper0)[i], kWarmFloor);
      } else {
        lam_lower[i] = has_lower[i] / s_lower[i];
        lam_upper[i] = has_upper[i] / s_upper[i];
      }
    }
  }

  /// Primal residuals; returns their max-norm and raises `comp` to max s .* lam.
  double residuals(const Vec& z, double& comp) {
    res_lower = has_lower.cwiseProduct(z - lower - s_lower);
    res_upper = has_upper.cwiseProduct(upper - z - s_upper);
    comp = std::max(comp, std::max(s_lower.cwiseProduct(lam_lower).maxCoeff(),
                                   s_upper.cwiseProduct(lam_upper).maxCoeff()));
    return std::max(res_lower.cwiseAbs().maxCoeff(), res_upper.cwiseAbs().maxCoeff());
  }

  double complementarity_sum() const { return s_lower.dot(lam_lower) + s_upper.dot(lam_upper); }

  /// Condensed Hessian diagonal of the bounds.
  void form_hessian() {
    hessian = lam_lower.cwiseQuotient(s_lower) + lam_upper.cwiseQuotient(s_upper);
  }

  /// Adds the bounds' share of the Newton right-hand side to `gradient` (see docs/qp-solvers.md).
  template <typename G>
  void add_gradient(G& gradient, double sigma_mu, bool corrector) const {
    gradient += lam_lower - lam_upper;
    if (corrector) {
      gradient.array() += (has_lower.array() * (corr_lower.array() - sigma_mu) +
                           lam_lower.array() * res_lower.array()) /
                              s_lower.array() -
                          (has_upper.array() * (corr_upper.array() - sigma_mu) +
                           lam_upper.array() * res_upper.array()) /
                              s_upper.array();
    } else {
      gradient.array() +=
          (has_lower.array() * -sigma_mu + lam_lower.array() * res_lower.array()) /
              s_lower.array() -
          (has_upper.array() * -sigma_mu + lam_upper.array() * res_upper.array()) / s_upper.array();
    }
  }

  /// Slack and multiplier steps from the primal step dz.
  template <typename D>
  void recover(const D& dz, double sigma_mu, bool corrector) {
    ds_lower = has_lower.cwiseProduct(dz + res_lower);
    ds_upper = has_upper.cwiseProduct(res_upper - dz);
    if (corrector) {
      dlam_lower.array() =
          -(has_lower.array() * (corr_lower.array() - sigma_mu) +
            s_lower.array() * lam_lower.array() + lam_lower.array() * ds_lower.array()) /
          s_lower.array();
      dlam_upper.array() =
          -(has_upper.array() * (corr_upper.array() - sigma_mu) +
            s_upper.array() * lam_upper.array() + lam_upper.array() * ds_upper.array()) /
          s_upper.array();
    } else {
      dlam_lower.array() = -(has_lower.array() * -sigma_mu + s_lower.array() * lam_lower.array() +
                             lam_lower.array() * ds_lower.array()) /
                           s_lower.array();
      dlam_upper.array() = -(has_upper.array() * -sigma_mu + s_upper.array() * lam_upper.array() +
                             lam_upper.array() * ds_upper.array()) /
                           s_upper.array();
    }
  }

  /// Largest alpha <= alpha with s + alpha ds >= 0 and lam + alpha dlam >= 0.
  void limit_step(double& alpha) const {
    for (Eigen::Index i = 0; i < s_lower.size(); ++i) {
      if (ds_lower[i] < 0.0) alpha = std::min(alpha, -s_lower[i] / ds_lower[i]);
      if (ds_upper[i] < 0.0) alpha = std::min(alpha, -s_upper[i] / ds_upper[i]);
      if (dlam_lower[i] < 0.0) alpha = std::min(alpha, -lam_lower[i] / dlam_lower[i]);
      if (dlam_upper[i] < 0.0) alpha = std::min(alpha, -lam_upper[i] / dlam_upper[i]);
    }
  }

  double complementarity_after(double alpha) const {
    return (s_lower + alpha * ds_lower).dot(lam_lower + alpha * dlam_lower) +
           (s_upper + alpha * ds_upper).dot(lam_upper + alpha * dlam_upper);
  }

  void store_corrector() {
    corr_lower = ds_lower.cwiseProduct(dlam_lower);
    corr_upper = ds_upper.cwiseProduct(dlam_upper);
  }

  void step(double alpha) {
    s_lower += alpha * ds_lower;
    s_upper += alpha * ds_upper;
    lam_lower += alpha * dlam_lower;
    lam_upper += alpha * dlam_upper;
  }
};

template <int NX, int NU>
class RiccatiKernel final : public RiccatiIpmSolver::Kernel {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  template <typename T>
  using Stages = std::vector<T, Eigen::aligned_allocator<T>>;

  /// Small fixed-size products are fastest coefficient-wise (unrolled); Eigen would otherwise
  /// send 10 x 10 products through its blocked GEMM with packing.
  static constexpr bool kFixedSize = NX != Eigen::Dynamic && NU != Eigen::Dynamic;

  template <typename L, typename R>
  static auto mul(const Eigen::MatrixBase<L>& l, const Eigen::MatrixBase<R>& r) {
    if constexpr (kFixedSize) {
      return l.lazyProduct(r);
    } else {
      return l * r;
    }
  }

 public:
  RiccatiKernel(const OcpQpDimensions& d, const QpSolverOptions& o)
      : dims_(d), options_(o), n_(d.horizon), nx_(d.nx), nu_(d.nu) {
    const auto states = static_cast<std::size_t>(n_ + 1);
    const auto inputs = static_cast<std::size_t>(n_);
    A_.assign(inputs, MatXX::Zero(nx_, nx_));
    B_.assign(inputs, MatXU::Zero(nx_, nu_));
    S_.assign(inputs, MatUX::Zero(nu_, nx_));
    R_.assign(inputs, MatUU::Zero(nu_, nu_));
    Huu_inv_.assign(kFixedSize ? inputs : 0, MatUU::Zero(nu_, nu_));
    Q_.assign(states, MatXX::Zero(nx_, nx_));
    P_.assign(states, MatXX::Zero(nx_, nx_));
    K_.assign(inputs, MatUX::Zero(nu_, nx_));
    Hux_.assign(inputs, MatUX::Zero(nu_, nx_));
    llt_.assign(inputs, Eigen::LLT<MatUU>(nu_));
    for (auto* v : {&b_, &pi_, &dpi_, &rdyn_}) v->assign(inputs, VecX::Zero(nx_));
    for (auto* v : {&q_, &x_, &dx_, &rx_, &gx_, &p_}) v->assign(states, VecX::Zero(nx_));
    for (auto* v : {&r_, &u_, &du_, &ru_, &gu_, &kff_}) v->assign(inputs, VecU::Zero(nu_));
    xbox_.resize(states);
    ubox_.resize(inputs);
    for (auto& box : xbox_) box.resize(nx_);
    for (auto& box : ubox_) box.resize(nu_);
    PA_.setZero(nx_, nx_);
    PB_.setZero(nx_, nu_);
    Huu_.setZero(nu_, nu_);
    P0_.setZero(nx_, nx_);
    llt_p0_ = Eigen::LLT<MatXX>(nx_);
    tmpx_.setZero(nx_);
    tmpu_.setZero(nu_);
  }

  bool fixed_size() const noexcept override { return NX != Eigen::Dynamic; }

  QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept override {
    QpSolveReport report;
    if (!accept_solve_inputs(qp, solution, dims_, report)) return report;
    fixed_x0_ = qp.initial_state_fixed;
    load(qp);
    start(qp, solution, options_.warm_start);

    for (int iteration = 0;; ++iteration) {
      const double internal = residuals();
      if (!std::isfinite(internal)) {
        return finish(qp, solution, report, iteration, QpStatus::non_finite,
                      "iterates became non-finite");
      }
      if (internal <= options_.tolerance) {
        export_solution(qp, solution);
        report.kkt_residual = kkt_residual(qp, solution);
        if (report.kkt_residual <= options_.tolerance) {
          return finish(qp, solution, report, iteration, QpStatus::converged, "converged");
        }
      }
      if (iteration == options_.max_iterations) {
        return finish(qp, solution, report, iteration, QpStatus::max_iterations,
                      "iteration limit reached before the KKT residual met the tolerance");
      }
      if (!factorize()) {
        return finish(qp, solution, report, iteration, QpStatus::numerical_error,
                      "Riccati factorisation failed (Hessian not positive definite)");
      }
      newton_step();
    }
  }

 private:
  void load(const OcpQp& qp) {
    for (int k = 0; k < n_; ++k) {
      A_[k] = qp.A[k];
      B_[k] = qp.B[k];
      b_[k] = qp.b[k];
      S_[k] = qp.S[k];
      R_[k] = qp.R[k];
      r_[k] = qp.r[k];
      ubox_[k].load(qp.u_lower[k], qp.u_upper[k], true);
    }
    for (int k = 0; k <= n_; ++k) {
      Q_[k] = qp.Q[k];
      q_[k] = qp.q[k];
      xbox_[k].load(qp.x_lower[k], qp.x_upper[k], !(k == 0 && fixed_x0_));
    }
    bound_count_ = 0;
    for (const auto& box : xbox_) bound_count_ += box.count();
    for (const auto& box : ubox_) bound_count_ += box.count();
  }

  void start(const OcpQp& qp, const OcpQpSolution& guess, bool warm) {
    for (int k = 0; k <= n_; ++k) {
      if (warm) {
        x_[k] = guess.x[k];
      } else {
        x_[k].setZero();
      }
      if (k == 0 && fixed_x0_) x_[0] = qp.initial_state;
      xbox_[k].start(x_[k], warm ? &guess.lam_x_lower[k] : nullptr,
                     warm ? &guess.lam_x_upper[k] : nullptr);
      if (k == n_) break;
      if (warm) {
        u_[k] = guess.u[k];
        pi_[k] = guess.pi[k];
      } else {
        u_[k].setZero();
        pi_[k].setZero();
      }
      ubox_[k].start(u_[k], warm ? &guess.lam_u_lower[k] : nullptr,
                     warm ? &guess.lam_u_upper[k] : nullptr);
    }
  }

  /// All residuals of the current iterate; returns the max-norm of stationarity, dynamics,
  /// bound residuals and max s .* lam, and sets mu_.
  double residuals() {
    double stat = 0.0, dyn = 0.0, prim = 0.0, comp = 0.0, comp_sum = 0.0;
    for (int k = 0; k <= n_; ++k) {
      auto& rx = rx_[k];
      rx = q_[k] + xbox_[k].lam_upper - xbox_[k].lam_lower;
      rx.noalias() += mul(Q_[k], x_[k]);
      if (k < n_) {
        rx.noalias() += mul(S_[k].transpose(), u_[k]);
        rx.noalias() += mul(A_[k].transpose(), pi_[k]);
      }
      if (k > 0) rx -= pi_[k - 1];
      if (k > 0 || !fixed_x0_) stat = std::max(stat, rx.cwiseAbs().maxCoeff());
      prim = std::max(prim, xbox_[k].residuals(x_[k], comp));
      comp_sum += xbox_[k].complementarity_sum();
      if (k == n_) break;
      auto& ru = ru_[k];
      ru = r_[k] + ubox_[k].lam_upper - ubox_[k].lam_lower;
      ru.noalias() += mul(S_[k], x_[k]);
      ru.noalias() += mul(R_[k], u_[k]);
      ru.noalias() += mul(B_[k].transpose(), pi_[k]);
      if (nu_ > 0) stat = std::max(stat, ru.cwiseAbs().maxCoeff());
      auto& c = rdyn_[k];
      c = b_[k] - x_[k + 1];
      c.noalias() += mul(A_[k], x_[k]);
      c.noalias() += mul(B_[k], u_[k]);
      dyn = std::max(dyn, c.cwiseAbs().maxCoeff());
      if (nu_ > 0) prim = std::max(prim, ubox_[k].residuals(u_[k], comp));
      comp_sum += ubox_[k].complementarity_sum();
    }
    mu_ = bound_count_ > 0 ? comp_sum / bound_count_ : 0.0;
    return std::max({stat, dyn, prim, comp});
  }

  /// Riccati factorisation of the Newton matrix with the bounds' Hessian diagonal.
  bool factorize() {
    const double reg = options_.regularization;
    for (auto& box : xbox_) box.form_hessian();
    for (auto& box : ubox_) box.form_hessian();
    P_[n_] = Q_[n_];
    P_[n_].diagonal() += xbox_[n_].hessian;
    for (int k = n_ - 1; k >= 0; --k) {
      PA_.noalias() = mul(P_[k + 1], A_[k]);
      PB_.noalias() = mul(P_[k + 1], B_[k]);
      Huu_ = R_[k];
      Huu_.diagonal().array() += ubox_[k].hessian.array() + reg;
      Huu_.noalias() += mul(B_[k].transpose(), PB_);
      Hux_[k] = S_[k];
      Hux_[k].noalias() += mul(B_[k].transpose(), PA_);
      if (nu_ > 0) {  // Without inputs there is nothing to eliminate (and K is empty).
        llt_[k].compute(Huu_);
        if (llt_[k].info() != Eigen::Success) return false;
      }
      // K = Huu^-1 Hux; du = -(K dx + kff). For the small fixed nu the closed-form inverse
      // (after LLT confirmed positive definiteness) replaces the blocked triangular solves.
      if constexpr (kFixedSize) {
        Huu_inv_[k] = Huu_.inverse();
        K_[k].noalias() = mul(Huu_inv_[k], Hux_[k]);
      } else if (nu_ > 0) {
        K_[k] = Hux_[k];
        llt_[k].solveInPlace(K_[k]);
      }
      if (k == 0 && fixed_x0_) break;
      auto& P = P_[k];
      P = Q_[k];
      P.diagonal() += xbox_[k].hessian;
      P.noalias() += mul(A_[k].transpose(), PA_);
      P.noalias() -= mul(Hux_[k].transpose(), K_[k]);
      PA_ = P.transpose();  // Symmetrise against round-off growing along long horizons.
      P = 0.5 * (P + PA_);
    }
    if (!fixed_x0_) {
      P0_ = P_[0];
      P0_.diagonal().array() += reg;
      llt_p0_.compute(P0_);
      if (llt_p0_.info() != Eigen::Success) return false;
    }
    return true;
  }

  /// Newton step for the right-hand side in gx_, gu_, rdyn_: backward pass then rollout.
  void back_solve() {
    p_[n_] = gx_[n_];
    for (int k = n_ - 1; k >= 0; --k) {
      tmpx_ = p_[k + 1];
      tmpx_.noalias() += mul(P_[k + 1], rdyn_[k]);
      kff_[k] = gu_[k];
      kff_[k].noalias() += mul(B_[k].transpose(), tmpx_);
      if constexpr (kFixedSize) {
        tmpu_.noalias() = mul(Huu_inv_[k], kff_[k]);
        kff_[k] = tmpu_;
      } else if (nu_ > 0) {
        llt_[k].solveInPlace(kff_[k]);
      }
      if (k == 0 && fixed_x0_) break;
      p_[k] = gx_[k];
      p_[k].noalias() += mul(A_[k].transpose(), tmpx_);
      p_[k].noalias() -= mul(Hux_[k].transpose(), kff_[k]);
    }
    if (fixed_x0_) {
      dx_[0].setZero();
    } else {
      dx_[0] = -p_[0];
      llt_p0_.solveInPlace(dx_[0]);
    }
    for (int k = 0; k < n_; ++k) {
      du_[k] = -kff_[k];
      du_[k].noalias() -= mul(K_[k], dx_[k]);
      dx_[k + 1] = rdyn_[k];
      dx_[k + 1].noalias() += mul(A_[k], dx_[k]);
      dx_[k + 1].noalias() += mul(B_[k], du_[k]);
      dpi_[k] = p_[k + 1];
      dpi_[k].noalias() += mul(P_[k + 1], dx_[k + 1]);
    }
  }

  void direction(double sigma_mu, bool corrector) {
    for (int k = 0; k <= n_; ++k) {
      gx_[k] = rx_[k];
      xbox_[k].add_gradient(gx_[k], sigma_mu, corrector);
      if (k == n_) break;
      gu_[k] = ru_[k];
      ubox_[k].add_gradient(gu_[k], sigma_mu, corrector);
    }
    back_solve();
    for (int k = 0; k <= n_; ++k) {
      xbox_[k].recover(dx_[k], sigma_mu, corrector);
      if (k < n_) ubox_[k].recover(du_[k], sigma_mu, corrector);
    }
  }

  double max_step() const {
    double alpha = 1.0 / kFractionToBoundary;
    for (const auto& box : xbox_) box.limit_step(alpha);
    for (const auto& box : ubox_) box.limit_step(alpha);
    return std::min(1.0, kFractionToBoundary * alpha);
  }

  void newton_step() {
    double alpha = 1.0;
    if (bound_count_ == 0) {
      direction(0.0, false);  // Equality-constrained QP: one exact Newton step.
    } else {
      direction(0.0, false);  // Predictor (affine scaling).
      const double alpha_affine = max_step();
      double comp_affine = 0.0;
      for (const auto& box : xbox_) comp_affine += box.complementarity_after(alpha_affine);
      for (const auto& box : ubox_) comp_affine += box.complementarity_after(alpha_affine);
      const double mu_affine = comp_affine / bound_count_;
      const double ratio = mu_ > 0.0 ? std::clamp(mu_affine / mu_, 0.0, 1.0) : 0.0;
      const double sigma = ratio * ratio * ratio;
      for (auto& box : xbox_) box.store_corrector();
      for (auto& box : ubox_) box.store_corrector();
      direction(sigma * mu_, true);  // Centring + second-order corrector.
      alpha = max_step();
    }
    for (int k = 0; k <= n_; ++k) {
      x_[k] += alpha * dx_[k];
      xbox_[k].step(alpha);
      if (k == n_) break;
      u_[k] += alpha * du_[k];
      pi_[k] += alpha * dpi_[k];
      ubox_[k].step(alpha);
    }
  }

  void export_solution(const OcpQp& qp, OcpQpSolution& s) const {
    for (int k = 0; k <= n_; ++k) {
      s.x[k] = x_[k];
      s.lam_x_lower[k] = xbox_[k].lam_lower;
      s.lam_x_upper[k] = xbox_[k].lam_upper;
      if (k == n_) break;
      s.u[k] = u_[k];
      s.pi[k] = pi_[k];
      s.lam_u_lower[k] = ubox_[k].lam_lower;
      s.lam_u_upper[k] = ubox_[k].lam_upper;
    }
    if (fixed_x0_) {
      // x_0's stationarity row without the multiplier: what lam_initial has to balance.
      s.lam_initial = rx_[0];
      s.lam_initial += xbox_[0].lam_lower - xbox_[0].lam_upper;
    } else {
      s.lam_initial.setZero();
    }
    (void)qp;
  }

  QpSolveReport& finish(const OcpQp& qp, OcpQpSolution& solution, QpSolveReport& report,
                        int iterations, QpStatus status, std::string_view message) {
    report.iterations = iterations;
    report.status = status;
    report.message = message;
    if (status == QpStatus::converged) {
      report.objective = qp_objective(qp, solution);
      report.solution_usable = true;
      return report;
    }
    if (status == QpStatus::max_iterations) {
      residuals();  // rx_[0] of the final iterate, for lam_initial.
      export_solution(qp, solution);
      const KktResiduals parts = kkt_residuals(qp, solution);
      report.kkt_residual = parts.max();
      report.objective = qp_objective(qp, solution);
      const double usable = std::max(1e-6, 100.0 * options_.tolerance);
      report.solution_usable =
          std::isfinite(report.kkt_residual) && parts.dynamics <= usable && parts.bounds <= usable;
      return report;
    }
    report.kkt_residual = kInfinity;
    report.solution_usable = false;
    return report;
  }

  OcpQpDimensions dims_;
  QpSolverOptions options_;
  int n_, nx_, nu_;
  bool fixed_x0_ = true;
  int bound_count_ = 0;
  double mu_ = 0.0;

  Stages<MatXX> A_, Q_, P_;
  Stages<MatXU> B_;
  Stages<MatUX> S_, K_, Hux_;
  Stages<MatUU> R_, Huu_inv_;
  Stages<Eigen::LLT<MatUU>> llt_;
  Stages<VecX> b_, q_, x_, dx_, pi_, dpi_, rx_, gx_, rdyn_, p_;
  Stages<VecU> r_, u_, du_, ru_, gu_, kff_;
  Stages<Box<VecX>> xbox_;
  Stages<Box<VecU>> ubox_;
  MatXX PA_, P0_;
  MatXU PB_;
  MatUU Huu_;
  Eigen::LLT<MatXX> llt_p0_;
  VecX tmpx_;
  VecU tmpu_;
};

std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel(const OcpQpDimensions& d,
                                                      const QpSolverOptions& o) {
  if (d.nx == 10 && d.nu == 3) return std::make_unique<RiccatiKernel<10, 3>>(d, o);
  return std::make_unique<RiccatiKernel<Eigen::Dynamic, Eigen::Dynamic>>(d, o);
}

}  // namespace

RiccatiIpmSolver::RiccatiIpmSolver() = default;
RiccatiIpmSolver::~RiccatiIpmSolver() = default;

void RiccatiIpmSolver::setup(const OcpQpDimensions& dimensions, const QpSolverOptions& options) {
  require_valid_setup(dimensions, options);
  kernel_ = make_kernel(dimensions, options);
}

QpSolveReport RiccatiIpmSolver::solve(const OcpQp& qp, OcpQpSolution& solution) noexcept {
  if (!kernel_) {
    QpSolveReport report;
    report.status = QpStatus::invalid_input;
    report.message = "solve() called before setup()";
    report.kkt_residual = kInfinity;
    return report;
  }
  return kernel_->solve(qp, solution);
}

bool RiccatiIpmSolver::uses_fixed_size_kernel() const noexcept {
  return kernel_ && kernel_->fixed_size();
}

}  // namespace furrow::ocp
