#pragma once
// The Mehrotra predictor-corrector interior point of riccati_ipm as one template over the stage
// sizes: Eigen::Dynamic for any shape, compile-time (NX, NU) for the shapes Furrow's controllers
// and estimators use, whose small products then unroll. Each fixed shape is compiled in its own
// translation unit (riccati_ipm_kernel_<nx>x<nu>.cpp); setup() picks one.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "furrow/ocp/riccati_ipm.hpp"
#include "qp_solve_inputs.hpp"
#include "riccati_ipm_box.hpp"
#include "riccati_stage_structure.hpp"

namespace furrow::ocp {

class RiccatiIpmSolver::Kernel {
 public:
  virtual ~Kernel() = default;
  virtual QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept = 0;
  virtual bool fixed_size() const noexcept = 0;
};

namespace riccati_detail {

inline constexpr double kFractionToBoundary = 0.995;
// A warm start whose first step leaves more than this fraction of the residual is abandoned for
// the cold start. Near the guess's active set the first step leaves about mu (1e-7 for the
// NMPC); where the new QP makes bounds active, the guess's multipliers of those bounds sit at
// the floor, the step runs into them, and an interior point that close to its boundary crawls
// (steps of 1e-2 to 1e-5 for ten and more iterations where the cold start takes 6 to 9).
inline constexpr double kWarmStartReduction = 1e-2;
// The corrector's centring target sigma mu is kept at or above this fraction of the tolerance.
// Without the floor, once the predictor reaches the active set sigma = (mu_aff / mu)^3 drops to
// 1e-27 and one step takes mu from 1e-10 to 1e-19: the slacks of the active bounds fall below
// 1e-18, lam / s passes 1e18, the condensed step loses every digit of the multipliers (the
// stationarity rose from 1e-12 to 1e-9 and stayed there) and, with tau = 1 - mu rounding to 1,
// the next step lands on the boundary and the factorisation fails. A complementarity of 1 % of
// the tolerance is all the termination test needs.
inline constexpr double kCentringFloor = 1e-2;

/// inverse = h^-1 through the Cholesky factor of the symmetric h (its upper triangle is read);
/// false when h is not positive definite (or holds NaN). Written out for small compile-time
/// sizes, where Eigen's LLT and inverse go through generic blocked code.
template <int N>
bool spd_inverse(const Eigen::Matrix<double, N, N>& h, Eigen::Matrix<double, N, N>& inverse) {
  Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
  for (int j = 0; j < N; ++j) {
    double pivot = h(j, j);
    for (int p = 0; p < j; ++p) pivot -= l(j, p) * l(j, p);
    if (!(pivot > 0.0)) return false;
    l(j, j) = std::sqrt(pivot);
    const double inv_pivot = 1.0 / l(j, j);
    for (int i = j + 1; i < N; ++i) {
      double v = h(j, i);
      for (int p = 0; p < j; ++p) v -= l(i, p) * l(j, p);
      l(i, j) = v * inv_pivot;
    }
  }
  // w = l^-1 (lower triangular), inverse = w' w.
  Eigen::Matrix<double, N, N> w = Eigen::Matrix<double, N, N>::Zero();
  for (int j = 0; j < N; ++j) {
    w(j, j) = 1.0 / l(j, j);
    for (int i = j + 1; i < N; ++i) {
      double v = 0.0;
      for (int p = j; p < i; ++p) v -= l(i, p) * w(p, j);
      w(i, j) = v / l(i, i);
    }
  }
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i <= j; ++i) {
      double v = 0.0;
      for (int p = j; p < N; ++p) v += w(p, i) * w(p, j);
      inverse(i, j) = v;
      inverse(j, i) = v;
    }
  }
  return true;
}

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
  template <typename T>
  using Mapped = Eigen::Map<const T>;

  /// Small fixed-size products are fastest coefficient-wise (unrolled); Eigen would otherwise
  /// send 10 x 10 products through its blocked GEMM with packing.
  static constexpr bool kFixedSize = NX != Eigen::Dynamic && NU != Eigen::Dynamic;
  /// The dynamics' structure the fixed-size kernels exploit (riccati_stage_structure.hpp).
  using StageStructure = riccati_detail::StageStructure<kFixedSize ? NX : 1>;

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
    for (auto* v : {&A_, &Q_}) v->reserve(states);
    B_.reserve(inputs);
    S_.reserve(inputs);
    R_.reserve(inputs);
    for (auto* v : {&b_, &q_}) v->reserve(states);
    r_.reserve(inputs);
    Huu_inv_.assign(kFixedSize ? inputs : 0, MatUU::Zero(nu_, nu_));
    P_.assign(states, MatXX::Zero(nx_, nx_));
    K_.assign(inputs, MatUX::Zero(nu_, nx_));
    Hux_.assign(inputs, MatUX::Zero(nu_, nx_));
    llt_.assign(kFixedSize ? 0 : inputs, Eigen::LLT<MatUU>(nu_));
    for (auto* v : {&pi_, &dpi_, &rdyn_}) v->assign(inputs, VecX::Zero(nx_));
    for (auto* v : {&x_, &dx_, &rx_, &gx_, &p_}) v->assign(states, VecX::Zero(nx_));
    for (auto* v : {&u_, &du_, &ru_, &gu_, &kff_}) v->assign(inputs, VecU::Zero(nu_));
    structure_.assign(kFixedSize ? inputs : 0, StageStructure{});
    q_diagonal_.assign(kFixedSize ? states : 0, 0);
    BtPB_.setZero(nu_, nu_);
    BtPA_.setZero(nu_, nx_);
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
    tmpu_dynamics_.setZero(nu_);
    btx_.setZero(nu_);
    tmpx_objective_.setZero(nx_);
    tmpu_objective_.setZero(nu_);
  }

  bool fixed_size() const noexcept override { return kFixedSize; }

  QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept override {
    QpSolveReport report;
    fixed_x0_ = qp.initial_state_fixed;
    // check_qp_data's checks, made as the data are mapped: one pass over them instead of two.
    if (!accept_solve_inputs(qp, solution, dims_, report, [&] { return load(qp); })) {
      return report;
    }
    const QpTimeBudget budget(options_.max_time_us);
    bool warm = options_.warm_start;
    start(qp, solution, warm);

    double first_residual = 0.0;
    for (int iteration = 0;; ++iteration) {
      double internal = residuals();
      if (iteration == 0) first_residual = internal;
      if (warm && iteration == 1 && internal > options_.tolerance &&
          !(internal <= kWarmStartReduction * first_residual)) {
        // The guess's active set or multipliers are off, and an interior point that close to
        // its boundary crawls: start again from the cold point (this step is not refunded).
        warm = false;
        start(qp, solution, false);
        internal = residuals();
      }
      if (!std::isfinite(internal)) {
        return finish(qp, solution, report, iteration, QpStatus::non_finite,
                      "iterates became non-finite");
      }
      if (internal <= options_.tolerance) {
        export_solution(solution);
        report.kkt_residual = solution_kkt_residual();
        if (report.kkt_residual <= options_.tolerance) {
          return finish(qp, solution, report, iteration, QpStatus::converged, "converged");
        }
      }
      if (iteration == options_.max_iterations) {
        return finish(qp, solution, report, iteration, QpStatus::max_iterations,
                      "iteration limit reached before the KKT residual met the tolerance");
      }
      const bool usable = std::max(dynamics_, primal_) <= usable_residual(options_);
      if (usable && budget.spent(iteration)) {
        return finish(qp, solution, report, iteration, QpStatus::max_time_reached,
                      kTimeBudgetMessage);
      }
      if (!factorize()) {
        return finish(qp, solution, report, iteration, QpStatus::numerical_error,
                      "Riccati factorisation failed (Hessian not positive definite)");
      }
      newton_step();
    }
  }

 private:
  /// Maps the QP's blocks (no copy: the kernel reads `qp` in place for this solve) and checks
  /// them as check_qp_data does (same statuses and messages, same precedence).
  QpDataCheck load(const OcpQp& qp) {
    // x * 0 is NaN exactly when x is infinite or NaN: one sum tests every coefficient.
    double poison = 0.0;
    BoxFlaws flaws;
    for (auto* v : {&A_, &Q_}) v->clear();  // Capacity stays: nothing is allocated.
    for (auto* v : {&b_, &q_}) v->clear();
    B_.clear();
    S_.clear();
    R_.clear();
    r_.clear();
    for (int k = 0; k < n_; ++k) {
      A_.emplace_back(qp.A[k].data(), nx_, nx_);
      B_.emplace_back(qp.B[k].data(), nx_, nu_);
      b_.emplace_back(qp.b[k].data(), nx_);
      S_.emplace_back(qp.S[k].data(), nu_, nx_);
      R_.emplace_back(qp.R[k].data(), nu_, nu_);
      r_.emplace_back(qp.r[k].data(), nu_);
      poison += (A_[k].array() * 0.0).sum() + (B_[k].array() * 0.0).sum() +
                (b_[k].array() * 0.0).sum() + (S_[k].array() * 0.0).sum() +
                (R_[k].array() * 0.0).sum() + (r_[k].array() * 0.0).sum();
      ubox_[k].load(qp.u_lower[k], qp.u_upper[k], nu_ > 0, flaws);
      if constexpr (kFixedSize) structure_[k] = structure_of<NX, NU>(A_[k], B_[k], S_[k]);
    }
    for (int k = 0; k <= n_; ++k) {
      Q_.emplace_back(qp.Q[k].data(), nx_, nx_);
      q_.emplace_back(qp.q[k].data(), nx_);
      poison += (Q_[k].array() * 0.0).sum() + (q_[k].array() * 0.0).sum();
      xbox_[k].load(qp.x_lower[k], qp.x_upper[k], !(k == 0 && fixed_x0_), flaws);
      if constexpr (kFixedSize) q_diagonal_[k] = is_diagonal(Q_[k]);
    }
    poison += (qp.initial_state.array() * 0.0).sum();
    if (poison != 0.0) return {QpStatus::non_finite, kNonFiniteDataMessage};
    if (flaws.nan) return {QpStatus::non_finite, kNanBoundMessage};
    if (flaws.inconsistent) return {QpStatus::infeasible, kInconsistentBoundsMessage};
    bound_count_ = 0;
    for (const auto& box : xbox_) bound_count_ += box.count();
    for (const auto& box : ubox_) bound_count_ += box.count();
    return {};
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
      add_state_hessian(k, x_[k], rx);
      if (k < n_) {
        tmpu_.noalias() = mul(B_[k].transpose(), pi_[k]);
        if (!s_zero(k)) rx.noalias() += mul(S_[k].transpose(), u_[k]);
        add_transposed_dynamics(k, pi_[k], tmpu_, rx);
      }
      if (k > 0) rx -= pi_[k - 1];
      if (k > 0 || !fixed_x0_) stat = std::max(stat, rx.cwiseAbs().maxCoeff());
      prim = std::max(prim, xbox_[k].residuals(x_[k], comp));
      comp_sum += xbox_[k].complementarity_sum();
      if (k == n_) break;
      auto& ru = ru_[k];
      ru = r_[k] + ubox_[k].lam_upper - ubox_[k].lam_lower + tmpu_;
      if (!s_zero(k)) ru.noalias() += mul(S_[k], x_[k]);
      ru.noalias() += mul(R_[k], u_[k]);
      if (nu_ > 0) stat = std::max(stat, ru.cwiseAbs().maxCoeff());
      auto& c = rdyn_[k];
      c = b_[k] - x_[k + 1];
      add_dynamics(k, x_[k], u_[k], c);
      dyn = std::max(dyn, c.cwiseAbs().maxCoeff());
      prim = std::max(prim, ubox_[k].residuals(u_[k], comp));
      comp_sum += ubox_[k].complementarity_sum();
    }
    mu_ = bound_count_ > 0 ? comp_sum / bound_count_ : 0.0;
    stationarity_ = stat;
    dynamics_ = dyn;
    primal_ = prim;
    return std::max({stat, dyn, prim, comp});
  }

  /// kkt_residual() of the exported iterate, from the kernel's copies of the data: stationarity
  /// and dynamics are the rows residuals() has just formed (x_0 = initial_state exactly, and
  /// lam_initial balances x_0's row), the bound terms are measured against the bounds themselves
  /// rather than through the slacks. Call right after residuals() and export_solution().
  double solution_kkt_residual() const {
    // The row maxima above skip NaN; one sum over every row and iterate catches it.
    double poison = 0.0;
    KktResiduals parts;
    parts.stationarity = stationarity_;
    parts.dynamics = dynamics_;
    for (int k = 0; k <= n_; ++k) {
      poison += (rx_[k].array() * 0.0).sum() + (x_[k].array() * 0.0).sum();
      xbox_[k].add_kkt_terms(x_[k], parts);
      if (k == n_) break;
      poison += (ru_[k].array() * 0.0).sum() + (rdyn_[k].array() * 0.0).sum() +
                (u_[k].array() * 0.0).sum() + (pi_[k].array() * 0.0).sum();
      ubox_[k].add_kkt_terms(u_[k], parts);
    }
    return poison == 0.0 ? parts.max() : std::numeric_limits<double>::quiet_NaN();
  }

  /// qp_objective() of the current iterate, from the kernel's copies of the data.
  double objective() const {
    double cost = 0.0;
    for (int k = 0; k <= n_; ++k) {
      tmpx_objective_.noalias() = mul(Q_[k], x_[k]);
      cost += x_[k].dot(0.5 * tmpx_objective_ + q_[k]);
      if (k == n_) break;
      // One product per assignment: a scaled product added in place makes Eigen evaluate it
      // into a heap temporary when the sizes are dynamic.
      tmpu_objective_.noalias() = mul(R_[k], u_[k]);
      cost += 0.5 * u_[k].dot(tmpu_objective_);
      tmpu_objective_.noalias() = mul(S_[k], x_[k]);
      cost += u_[k].dot(tmpu_objective_ + r_[k]);
    }
    return cost;
  }

  /// Riccati factorisation of the Newton matrix with the bounds' Hessian diagonal.
  bool factorize() {
    for (auto& box : xbox_) box.form_hessian();
    for (auto& box : ubox_) box.form_hessian();
    P_[n_] = Q_[n_];
    P_[n_].diagonal() += xbox_[n_].hessian;
    for (int k = n_ - 1; k >= 0; --k) {
      const bool last = k == 0 && fixed_x0_;  // P_0 is not needed when dx_0 = 0.
      if constexpr (kFixedSize) {
        if (!factorize_stage_fixed(k, last)) return false;
      } else {
        if (!factorize_stage_dynamic(k, last)) return false;
      }
    }
    if (!fixed_x0_) {
      P0_ = P_[0];
      P0_.diagonal().array() += options_.regularization;
      llt_p0_.compute(P0_);
      if (llt_p0_.info() != Eigen::Success) return false;
    }
    return true;
  }

  /// One stage for compile-time sizes: the symmetric blocks B'PB and A'PA - Hux'K are formed as
  /// upper triangles and mirrored (which also keeps P exactly symmetric along the horizon), and
  /// Huu^-1 comes from a written-out Cholesky factorisation. Columns of A that are unit vectors
  /// or columns of B (StageStructure) take their products from P, PB and B'PA.
  bool factorize_stage_fixed(int k, bool last) {
    const MatXX& P = P_[k + 1];
    const auto& A = A_[k];
    const auto& B = B_[k];
    const StageStructure& st = structure_[k];
    structured_products(st, P, A, B, PB_, BtPB_, PA_, BtPA_);
    Huu_ = R_[k] + BtPB_;
    for (int j = 0; j < NU; ++j) Huu_(j, j) += ubox_[k].hessian[j] + options_.regularization;
    MatUX& Hux = Hux_[k];
    Hux = BtPA_;
    if (!st.s_zero) Hux += S_[k];
    if constexpr (NU > 0) {
      if (!spd_inverse<NU>(Huu_, Huu_inv_[k])) return false;
      K_[k].noalias() = Huu_inv_[k].lazyProduct(Hux);
    }
    if (last) return true;
    MatXX& Pk = P_[k];
    const auto& Q = Q_[k];
    const MatUX& K = K_[k];
    for (int j = 0; j < NX; ++j) {
      for (int i = 0; i <= j; ++i) {
        double v = Q(i, j) + transposed_product_entry(st, A, PA_, BtPA_, i, j);
        if constexpr (NU > 0) v -= Hux.col(i).dot(K.col(j));
        Pk(i, j) = v;
        Pk(j, i) = v;
      }
      Pk(j, j) += xbox_[k].hessian[j];
    }
    return true;
  }

  bool factorize_stage_dynamic(int k, bool last) {
    PA_.noalias() = P_[k + 1] * A_[k];
    PB_.noalias() = P_[k + 1] * B_[k];
    Huu_ = R_[k];
    Huu_.diagonal().array() += ubox_[k].hessian.array() + options_.regularization;
    Huu_.noalias() += B_[k].transpose() * PB_;
    Hux_[k] = S_[k];
    Hux_[k].noalias() += B_[k].transpose() * PA_;
    if (nu_ > 0) {  // Without inputs there is nothing to eliminate (and K is empty).
      llt_[k].compute(Huu_);
      if (llt_[k].info() != Eigen::Success) return false;
      K_[k] = Hux_[k];
      llt_[k].solveInPlace(K_[k]);
    }
    if (last) return true;
    auto& P = P_[k];
    P = Q_[k];
    P.diagonal() += xbox_[k].hessian;
    P.noalias() += A_[k].transpose() * PA_;
    P.noalias() -= Hux_[k].transpose() * K_[k];
    PA_ = P.transpose();  // Symmetrise against round-off growing along long horizons.
    P = 0.5 * (P + PA_);
    return true;
  }

  static std::uint8_t is_diagonal(const Mapped<MatXX>& q) {
    for (int j = 0; j < NX; ++j) {
      for (int i = 0; i < NX; ++i) {
        if (i != j && q(i, j) != 0.0) return 0;
      }
    }
    return 1;
  }

  bool s_zero(int k) const {
    if constexpr (kFixedSize) {
      return structure_[k].s_zero;
    } else {
      return false;
    }
  }

  /// y += Q_k v.
  void add_state_hessian(int k, const VecX& v, VecX& y) const {
    if constexpr (kFixedSize) {
      if (q_diagonal_[k]) {
        y += Q_[k].diagonal().cwiseProduct(v);
        return;
      }
    }
    y.noalias() += mul(Q_[k], v);
  }

  /// y += A_k x + B_k u. A column of A that is B's column m adds x_j to u_m instead.
  void add_dynamics(int k, const VecX& x, const VecU& u, VecX& y) {
    if constexpr (kFixedSize) {
      add_structured_dynamics(structure_[k], A_[k], B_[k], x, u, tmpu_dynamics_, y);
    } else {
      y.noalias() += A_[k] * x;
      y.noalias() += B_[k] * u;
    }
  }

  /// y += A_k' v, given bv = B_k' v.
  void add_transposed_dynamics(int k, const VecX& v, const VecU& bv, VecX& y) const {
    if constexpr (kFixedSize) {
      const StageStructure& st = structure_[k];
      for (int i = 0; i < NX; ++i) {
        if (st.is_unit(i)) {
          y(i) += v(i);
        } else if (st.is_from_input(i)) {
          y(i) += bv(st.input[i]);
        } else {
          y(i) += A_[k].col(i).dot(v);
        }
      }
    } else {
      y.noalias() += A_[k].transpose() * v;
    }
  }

  /// kff = Huu_k^-1 kff.
  void solve_input_block(int k, VecU& v) {
    if constexpr (kFixedSize) {
      tmpu_.noalias() = Huu_inv_[k].lazyProduct(v);
      v = tmpu_;
    } else if (nu_ > 0) {
      llt_[k].solveInPlace(v);
    }
  }

  /// Newton step for the right-hand side in gx_, gu_, rdyn_: backward pass then rollout.
  void back_solve() {
    p_[n_] = gx_[n_];
    for (int k = n_ - 1; k >= 0; --k) {
      tmpx_ = p_[k + 1];
      tmpx_.noalias() += mul(P_[k + 1], rdyn_[k]);
      btx_.noalias() = mul(B_[k].transpose(), tmpx_);
      kff_[k] = gu_[k] + btx_;
      solve_input_block(k, kff_[k]);
      if (k == 0 && fixed_x0_) break;
      p_[k] = gx_[k];
      add_transposed_dynamics(k, tmpx_, btx_, p_[k]);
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
      add_dynamics(k, dx_[k], du_[k], dx_[k + 1]);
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

  /// Fraction to the boundary tau = max(0.995, 1 - mu): near the solution the multipliers of
  /// inactive bounds head for zero, so their limit is a full step, and a fixed 0.995 would leave
  /// 0.5 % of every residual per iteration (linear convergence at rate 1/200).
  double max_step() const {
    const double tau = std::max(kFractionToBoundary, 1.0 - mu_);
    double alpha = 1.0 / tau;
    for (const auto& box : xbox_) box.limit_step(alpha);
    for (const auto& box : ubox_) box.limit_step(alpha);
    return std::min(1.0, tau * alpha);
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
      const double sigma_mu = std::max(sigma * mu_, kCentringFloor * options_.tolerance);
      direction(sigma_mu, true);  // Centring + second-order corrector.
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

  void export_solution(OcpQpSolution& s) const {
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
  }

  QpSolveReport& finish(const OcpQp& qp, OcpQpSolution& solution, QpSolveReport& report,
                        int iterations, QpStatus status, std::string_view message) {
    report.iterations = iterations;
    report.status = status;
    report.message = message;
    if (status == QpStatus::converged) {
      report.objective = objective();
      report.solution_usable = true;
      return report;
    }
    // At the iteration limit or the time budget, and when a factorisation fails after the first
    // step (the iterate is then the last finite one: the failed factorisation has not moved
    // it), the iterate is returned with its residual, usable when its dynamics and bounds are
    // nearly met.
    if (status == QpStatus::max_iterations || status == QpStatus::max_time_reached ||
        (status == QpStatus::numerical_error && iterations > 0)) {
      residuals();  // rx_[0] of the final iterate, for lam_initial.
      export_solution(solution);
      const KktResiduals parts = kkt_residuals(qp, solution);
      report.kkt_residual = parts.max();
      report.objective = objective();
      const double usable = usable_residual(options_);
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
  double stationarity_ = 0.0;  ///< Of the last residuals() call.
  double dynamics_ = 0.0;
  double primal_ = 0.0;  ///< Bound rows through the slacks, of the last residuals() call.

  // The QP of the current solve, read in place.
  std::vector<Mapped<MatXX>> A_, Q_;
  std::vector<Mapped<MatXU>> B_;
  std::vector<Mapped<MatUX>> S_;
  std::vector<Mapped<MatUU>> R_;
  std::vector<Mapped<VecX>> b_, q_;
  std::vector<Mapped<VecU>> r_;

  Stages<MatXX> P_;
  Stages<MatUX> K_, Hux_;
  Stages<MatUU> Huu_inv_;
  Stages<Eigen::LLT<MatUU>> llt_;
  Stages<VecX> x_, dx_, pi_, dpi_, rx_, gx_, rdyn_, p_;
  Stages<VecU> u_, du_, ru_, gu_, kff_;
  Stages<Box<VecX>> xbox_;
  Stages<Box<VecU>> ubox_;
  std::vector<StageStructure> structure_;  ///< Per stage, fixed-size kernels only.
  std::vector<std::uint8_t> q_diagonal_;   ///< Per stage: Q_k is diagonal (fixed-size only).
  MatXX PA_, P0_;
  MatXU PB_;
  MatUX BtPA_;
  MatUU Huu_, BtPB_;
  Eigen::LLT<MatXX> llt_p0_;
  VecX tmpx_;
  VecU tmpu_;
  VecU tmpu_dynamics_;
  VecU btx_;  ///< B_k' tmpx_ in back_solve().
  mutable VecX tmpx_objective_;
  mutable VecU tmpu_objective_;
};

template <int NX, int NU>
std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel(const OcpQpDimensions& dimensions,
                                                      const QpSolverOptions& options) {
  return std::make_unique<RiccatiKernel<NX, NU>>(dimensions, options);
}

// Instantiated once each, in riccati_ipm_kernel_<nx>x<nu>.cpp (so that they compile in parallel):
// the NMHE QP with the link's yaw (7 states + mu, kappa, eta; 3 inputs), the NMPC QP (7 states
// + 3 actuator positions + 3 previous commands, 3 inputs), the NMHE QP with a per-interval drawbar
// angle (7 states + mu, kappa, eta; 3 inputs + beta) and with a window-constant one (beta as an
// 11th state), the LMPC QP (8 linear states + 4 previous virtual inputs, 4 inputs), and the rest.
extern template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<10, 3>(
    const OcpQpDimensions&, const QpSolverOptions&);
extern template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<13, 3>(
    const OcpQpDimensions&, const QpSolverOptions&);
extern template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<10, 4>(
    const OcpQpDimensions&, const QpSolverOptions&);
extern template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<11, 3>(
    const OcpQpDimensions&, const QpSolverOptions&);
extern template std::unique_ptr<RiccatiIpmSolver::Kernel> make_kernel<12, 4>(
    const OcpQpDimensions&, const QpSolverOptions&);
extern template std::unique_ptr<RiccatiIpmSolver::Kernel>
make_kernel<Eigen::Dynamic, Eigen::Dynamic>(const OcpQpDimensions&, const QpSolverOptions&);

}  // namespace riccati_detail
}  // namespace furrow::ocp
