#pragma once
// ActiveSetRiccati's recursion as one template over the stage sizes, as riccati_ipm's kernel:
// Eigen::Dynamic for any shape, compile-time (NX, NU) for the NMPC's and the engine tests'
// shapes.
//
// Stage k eliminates its active bounds through its inputs: an active bound fixes input i to an
// affine function of the stage's state, u_k(i) = alpha_i + Gamma_i x_k (alpha = the bound and
// Gamma = 0 for a bound on u_k(i); alpha = (bound - b_k(j)) / c and Gamma = -A_k(j, :) / c for a
// bound on x_{k+1}(j) = A_k(j, :) x_k + c u_k(i) + b_k(j)). The free inputs minimise the stage's
// Q-function with the fixed ones held: with Huu, Hux, hu the Q-function's blocks and H^ = Huu
// with the fixed rows and columns replaced by the identity (positive definite exactly when the
// free block is), u_k = L_k x_k + l_k with
//   L = Lfix - H^-1 [Hux + Huu Lfix]_free,   l = alpha - H^-1 [hu + Huu alpha]_free,
// and the fixed inputs' Q-function gradient nu = (Huu L + Hux) x + (Huu l + hu) is the force the
// bound exerts (its multiplier up to sign and c). The value function then has
//   P = Hxx + Hux' L + L' Hux + L' Huu L,   p = hx + Hux' l + L' (Huu l + hu),
// which reduces to the familiar P = Hxx - Hux' Huu^-1 Hux without active bounds.
//
// Stage k's factors depend on the QP, V_{k+1} and stage k's own active set only, so a correction
// (the same QP, another active set) factorises again only the stages from the last one whose
// active set changed down to stage 0: the stages above keep their factors exactly.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "furrow/ocp/active_set_riccati.hpp"
#include "riccati_ipm_kernel.hpp"  // riccati_detail::spd_inverse
#include "riccati_stage_structure.hpp"

namespace furrow::ocp {

class ActiveSetRiccati::Kernel {
 public:
  virtual ~Kernel() = default;
  /// `keep_structure`: the QP of the last successful prepare() is unchanged (a correction): the
  /// dynamics' structure still holds and the stages whose active set did not change above the
  /// last one that did keep their factors.
  virtual ActiveSetPrepareResult prepare(const OcpQp& qp, const OcpQpSolution& guess,
                                         bool keep_structure) noexcept = 0;
  virtual ActiveSetFeedbackResult feedback(const OcpQp& qp, OcpQpSolution& solution) noexcept = 0;
  bool prepared = false;
  bool rolled_out = false;  ///< feedback() ran since the last prepare() of a new QP.
};

namespace active_set_detail {

/// The bound that fixes an input of a stage (or a state of the next node).
enum class Source : std::uint8_t { none, input_lower, input_upper, state_lower, state_upper };

struct Fix {
  Source source = Source::none;
  int state = -1;            ///< j of x_{k+1}(j) for a state bound.
  double coefficient = 1.0;  ///< c = B_k(j, i) for a state bound.
};

/// The column of B's row j that holds its only nonzero, or -1.
template <typename MatB>
int driving_input(const MatB& b, int j) {
  int input = -1;
  for (int i = 0; i < b.cols(); ++i) {
    if (b(j, i) == 0.0) continue;
    if (input >= 0) return -1;
    input = i;
  }
  return input;
}

template <int NX, int NU>
class Kernel final : public ActiveSetRiccati::Kernel {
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
  static constexpr bool kFixedSize = NX != Eigen::Dynamic && NU != Eigen::Dynamic;
  using Structure = riccati_detail::StageStructure<kFixedSize ? NX : 1>;

  template <typename L, typename R>
  static auto mul(const Eigen::MatrixBase<L>& l, const Eigen::MatrixBase<R>& r) {
    if constexpr (kFixedSize) {
      return l.lazyProduct(r);
    } else {
      return l * r;
    }
  }

 public:
  Kernel(const OcpQpDimensions& d, double tolerance)
      : dims_(d), tolerance_(tolerance), n_(d.horizon), nx_(d.nx), nu_(d.nu) {
    const auto states = static_cast<std::size_t>(n_ + 1);
    const auto inputs = static_cast<std::size_t>(n_);
    P_.assign(states, MatXX::Zero(nx_, nx_));
    p_.assign(states, VecX::Zero(nx_));
    L_.assign(inputs, MatUX::Zero(nu_, nx_));
    Z_.assign(inputs, MatUX::Zero(nu_, nx_));
    l_.assign(inputs, VecU::Zero(nu_));
    z_.assign(inputs, VecU::Zero(nu_));
    fix_.assign(inputs * static_cast<std::size_t>(nu_), Fix{});
    previous_fix_ = fix_;
    stage_constant_.assign(states, 0.0);
    state_fixed_.assign(states * static_cast<std::size_t>(nx_), Source::none);
    structure_.assign(kFixedSize ? inputs : 0, Structure{});
    fixed_.assign(static_cast<std::size_t>(nu_), 0);
    BtPB_.setZero(nu_, nu_);
    BtPA_.setZero(nu_, nx_);
    btg_.setZero(nu_);
    combined_.setZero(nu_);
    PA_.setZero(nx_, nx_);
    Hxx_.setZero(nx_, nx_);
    PB_.setZero(nx_, nu_);
    Hux_.setZero(nu_, nx_);
    Lfix_.setZero(nu_, nx_);
    T_.setZero(nu_, nx_);
    HuuL_.setZero(nu_, nx_);
    Huu_.setZero(nu_, nu_);
    Hhat_.setZero(nu_, nu_);
    Hhat_inv_.setZero(nu_, nu_);
    llt_ = Eigen::LLT<MatUU>(nu_);
    g_.setZero(nx_);
    hx_.setZero(nx_);
    x_.setZero(nx_);
    hu_.setZero(nu_);
    alpha_.setZero(nu_);
    t_.setZero(nu_);
    force_.setZero(nu_);
    tmpu_.setZero(nu_);
  }

  ActiveSetPrepareResult prepare(const OcpQp& qp, const OcpQpSolution& guess,
                                 bool keep_structure) noexcept override {
    prepared = false;
    rolled_out = rolled_out && keep_structure;
    // Only a successful factorisation of this QP leaves factors to keep.
    const bool keep_factors = keep_structure && factors_valid_;
    factors_valid_ = false;
    ActiveSetPrepareResult result;
    if (!has_dimensions(qp, dims_) || !has_dimensions(guess, dims_)) {
      result.message = "QP or guess sizes differ from the dimensions given at setup";
      return result;
    }
    if (!qp.initial_state_fixed) {
      result.message = "a free initial state has no affine feedback law";
      return result;
    }
    if (keep_factors) previous_fix_ = fix_;  // Same size: a copy without allocation.
    result.active_bounds = choose_active_set(qp, guess);
    if (result.active_bounds < 0) {
      result.active_bounds = 0;
      result.status = ActiveSetStatus::not_representable;
      result.message = "an active state bound is driven by no single input";
      return result;
    }
    if constexpr (kFixedSize) {
      if (!keep_structure) {
        for (int k = 0; k < n_; ++k) {
          structure_[k] = riccati_detail::structure_of<NX, NU>(
              Mapped<MatXX>(qp.A[k].data(), nx_, nx_), Mapped<MatXU>(qp.B[k].data(), nx_, nu_),
              Mapped<MatUX>(qp.S[k].data(), nu_, nx_));
        }
      }
    }
    const int first = keep_factors ? last_changed_stage() : n_ - 1;
    if (first == n_ - 1) {
      P_[n_] = qp.Q[n_];
      p_[n_] = qp.q[n_];
      stage_constant_[static_cast<std::size_t>(n_)] = 0.0;
    }
    constant_ = stage_constant_[static_cast<std::size_t>(first + 1)];
    for (int k = first; k >= 0; --k) {
      if (!factorise_stage(qp, k)) {
        result.status = ActiveSetStatus::not_positive_definite;
        result.message = "a reduced input Hessian is not positive definite";
        return result;
      }
      stage_constant_[static_cast<std::size_t>(k)] = constant_;
    }
    // The kept stages were finite when they were factorised.
    double poison = (P_[0].array() * 0.0).sum() + (p_[0].array() * 0.0).sum() + constant_ * 0.0;
    for (int k = 0; k <= first; ++k) {
      poison += (L_[k].array() * 0.0).sum() + (l_[k].array() * 0.0).sum();
    }
    if (poison != 0.0) {
      result.status = ActiveSetStatus::non_finite;
      result.message = "the recursion produced a non-finite value";
      return result;
    }
    result.status = ActiveSetStatus::factorised;
    result.factorised_stages = first + 1;
    prepared = true;
    factors_valid_ = true;
    return result;
  }

  ActiveSetFeedbackResult feedback(const OcpQp& qp, OcpQpSolution& s) noexcept override {
    ActiveSetFeedbackResult result;
    if (!prepared || !has_dimensions(qp, dims_) || !has_dimensions(s, dims_)) {
      result.message = "feedback without a factorisation of this QP";
      return result;
    }
    rolled_out = true;
    s.x[0] = qp.initial_state;
    x_ = qp.initial_state;
    g_.noalias() = mul(P_[0], x_);
    result.objective = 0.5 * x_.dot(g_) + p_[0].dot(x_) + constant_;
    double poison = result.objective * 0.0;
    for (int k = 0; k < n_; ++k) {
      roll_out_stage(qp, k, s, result);
      poison += (s.x[k + 1].array() * 0.0).sum() + (s.pi[k].array() * 0.0).sum();
    }
    // lam_initial balances x_0's stationarity row: Q_0 x_0 + S_0' u_0 + q_0 + A_0' pi_0.
    s.lam_initial = qp.q[0];
    s.lam_initial.noalias() += qp.Q[0] * s.x[0];
    s.lam_initial.noalias() += qp.S[0].transpose() * s.u[0];
    s.lam_initial.noalias() += qp.A[0].transpose() * s.pi[0];
    s.lam_x_lower[0].setZero();
    s.lam_x_upper[0].setZero();
    if (poison != 0.0) {
      result.check = ActiveSetCheck::non_finite;
      result.message = "the initial state or the rolled-out solution is not finite";
    } else if (result.bound_violation > tolerance_) {
      result.check = ActiveSetCheck::bound_violated;
      result.message = "a bound outside the prepared active set is violated";
    } else if (result.multiplier_violation > tolerance_) {
      result.check = ActiveSetCheck::wrong_multiplier_sign;
      result.message = "an active bound's multiplier has the wrong sign";
    } else {
      result.check = ActiveSetCheck::accepted;
    }
    return result;
  }

 private:
  /// The last stage whose fixed inputs differ from previous_fix_, or -1 when none does.
  int last_changed_stage() const {
    for (int k = n_ - 1; k >= 0; --k) {
      for (int i = 0; i < nu_; ++i) {
        const auto at = static_cast<std::size_t>(k * nu_ + i);
        const Fix& now = fix_[at];
        const Fix& before = previous_fix_[at];
        if (now.source != before.source || now.state != before.state ||
            now.coefficient != before.coefficient) {
          return k;
        }
      }
    }
    return -1;
  }

  Fix& fix(int k, int i) { return fix_[static_cast<std::size_t>(k * nu_ + i)]; }
  Source& state_fixed(int k, int j) { return state_fixed_[static_cast<std::size_t>(k * nx_ + j)]; }

  /// Marks the guess's active bounds; returns their number, or -1 when one cannot be eliminated.
  int choose_active_set(const OcpQp& qp, const OcpQpSolution& guess) {
    int count = 0;
    for (auto& source : state_fixed_) source = Source::none;
    for (int k = 0; k < n_; ++k) {
      for (int i = 0; i < nu_; ++i) {
        Fix& f = fix(k, i);
        f = Fix{};
        // Active where the multiplier exceeds the guess's distance from the bound.
        const double u = guess.u[k][i];
        const double lower = qp.u_lower[k][i];
        const double upper = qp.u_upper[k][i];
        if (std::isfinite(lower) && guess.lam_u_lower[k][i] > u - lower) {
          f.source = Source::input_lower;
        } else if (std::isfinite(upper) && guess.lam_u_upper[k][i] > upper - u) {
          f.source = Source::input_upper;
        }
        count += f.source != Source::none ? 1 : 0;
      }
      for (int j = 0; j < nx_; ++j) {
        const double x = guess.x[k + 1][j];
        const double lower = qp.x_lower[k + 1][j];
        const double upper = qp.x_upper[k + 1][j];
        Source source = Source::none;
        if (std::isfinite(lower) && guess.lam_x_lower[k + 1][j] > x - lower) {
          source = Source::state_lower;
        } else if (std::isfinite(upper) && guess.lam_x_upper[k + 1][j] > upper - x) {
          source = Source::state_upper;
        }
        if (source == Source::none) continue;
        const int input = driving_input(qp.B[k], j);
        if (input < 0) return -1;
        Fix& f = fix(k, input);
        if (f.source != Source::none) {
          // The input's own bound holds it already. The guess violating this state bound says
          // the state bound is the tighter one; otherwise the check watches it.
          const double distance = source == Source::state_lower ? x - lower : upper - x;
          if (!(distance < 0.0) || f.state >= 0) continue;
          --count;
        }
        f = Fix{source, j, qp.B[k](j, input)};
        state_fixed(k + 1, j) = source;
        ++count;
      }
    }
    return count;
  }

  /// H^-1 of the reduced input Hessian into Hhat_inv_; false when it is not positive definite.
  bool invert_reduced_hessian() {
    if constexpr (kFixedSize) {
      if constexpr (NU > 0) return riccati_detail::spd_inverse<NU>(Hhat_, Hhat_inv_);
      return true;
    } else {
      if (nu_ == 0) return true;
      llt_.compute(Hhat_);
      if (llt_.info() != Eigen::Success) return false;
      Hhat_inv_.setIdentity();
      llt_.solveInPlace(Hhat_inv_);
      return true;
    }
  }

  /// alpha_, Lfix_ and H^ of stage k's fixed inputs.
  void fixed_inputs(const OcpQp& qp, int k) {
    Lfix_.setZero();
    alpha_.setZero();
    Hhat_ = Huu_;
    fixed_count_ = 0;
    for (int i = 0; i < nu_; ++i) {
      const Fix& f = fix(k, i);
      if (f.source == Source::none) continue;
      fixed_[static_cast<std::size_t>(fixed_count_++)] = i;
      Hhat_.row(i).setZero();
      Hhat_.col(i).setZero();
      Hhat_(i, i) = 1.0;
      switch (f.source) {
        case Source::input_lower:
          alpha_(i) = qp.u_lower[k][i];
          break;
        case Source::input_upper:
          alpha_(i) = qp.u_upper[k][i];
          break;
        default: {
          const double bound = f.source == Source::state_lower ? qp.x_lower[k + 1][f.state]
                                                               : qp.x_upper[k + 1][f.state];
          alpha_(i) = (bound - qp.b[k][f.state]) / f.coefficient;
          Lfix_.row(i) = -qp.A[k].row(f.state) / f.coefficient;
        }
      }
    }
  }

  /// The stage's Q-function blocks Huu, Hux, hu, hx (and Hxx for the general kernel):
  /// Huu = R + B'PB, Hux = S + B'PA, Hxx = Q + A'PA, h = (r, q) + (B, A)'(P b + p).
  void q_function(const OcpQp& qp, int k) {
    const MatXX& P = P_[k + 1];
    const Mapped<MatXX> A(qp.A[k].data(), nx_, nx_);
    const Mapped<MatXU> B(qp.B[k].data(), nx_, nu_);
    const Mapped<MatUX> S(qp.S[k].data(), nu_, nx_);
    const Mapped<VecX> b(qp.b[k].data(), nx_);
    Huu_ = qp.R[k];
    if constexpr (kFixedSize) {
      riccati_detail::symmetric_product(P, b, g_);
    } else {
      g_.noalias() = P * b;
    }
    constant_ += 0.5 * b.dot(g_) + p_[k + 1].dot(b);
    g_ += p_[k + 1];
    hu_ = qp.r[k];
    btg_.noalias() = mul(B.transpose(), g_);
    hu_ += btg_;
    hx_ = qp.q[k];
    if constexpr (kFixedSize) {
      const Structure& st = structure_[k];
      riccati_detail::structured_products(st, P, A, B, PB_, BtPB_, PA_, BtPA_);
      Huu_ += BtPB_;
      Hux_ = BtPA_;
      if (!st.s_zero) Hux_ += S;
      for (int i = 0; i < NX; ++i) {
        if (st.is_unit(i)) {
          hx_(i) += g_(i);
        } else if (st.is_from_input(i)) {
          hx_(i) += btg_(st.input[i]);
        } else {
          hx_(i) += A.col(i).dot(g_);
        }
      }
    } else {
      PA_.noalias() = P * A;
      PB_.noalias() = P * B;
      Huu_.noalias() += B.transpose() * PB_;
      Hux_ = S;
      Hux_.noalias() += B.transpose() * PA_;
      Hxx_ = qp.Q[k];
      Hxx_.noalias() += A.transpose() * PA_;
      hx_.noalias() += A.transpose() * g_;
    }
  }

  /// P_k = Hxx + Hux' L + Gamma' Z_fixed: the free inputs' rows of Z = Huu L + Hux vanish (they
  /// are the free inputs' stationarity) and the fixed ones' rows of L are Gamma. Upper triangle,
  /// mirrored; the fixed-size kernel forms A'PA's entries from the structure.
  void value_hessian(const OcpQp& qp, int k) {
    MatXX& Pk = P_[k];
    const MatUX& L = L_[k];
    const MatUX& Z = Z_[k];
    for (int j = 0; j < nx_; ++j) {
      for (int i = 0; i <= j; ++i) {
        double v;
        if constexpr (kFixedSize) {
          v = qp.Q[k](i, j) +
              riccati_detail::transposed_product_entry(
                  structure_[k], Mapped<MatXX>(qp.A[k].data(), nx_, nx_), PA_, BtPA_, i, j);
        } else {
          v = Hxx_(i, j);
        }
        v += Hux_.col(i).dot(L.col(j));
        for (int f = 0; f < fixed_count_; ++f) {
          const int m = fixed_[static_cast<std::size_t>(f)];
          v += Lfix_(m, i) * Z(m, j);
        }
        Pk(i, j) = v;
        Pk(j, i) = v;
      }
    }
  }

  bool factorise_stage(const OcpQp& qp, int k) {
    q_function(qp, k);
    fixed_inputs(qp, k);
    if (!invert_reduced_hessian()) return false;
    T_ = Hux_;
    T_.noalias() += mul(Huu_, Lfix_);
    t_ = hu_;
    t_.noalias() += mul(Huu_, alpha_);
    for (int i = 0; i < nu_; ++i) {
      if (fix(k, i).source == Source::none) continue;
      T_.row(i).setZero();
      t_(i) = 0.0;
    }
    MatUX& L = L_[k];
    VecU& l = l_[k];
    L = Lfix_;
    L.noalias() -= mul(Hhat_inv_, T_);
    l = alpha_;
    l.noalias() -= mul(Hhat_inv_, t_);
    HuuL_.noalias() = mul(Huu_, L);
    Z_[k] = HuuL_ + Hux_;
    z_[k] = hu_;
    z_[k].noalias() += mul(Huu_, l);
    tmpu_.noalias() = mul(Huu_, l);
    constant_ += 0.5 * l.dot(tmpu_) + hu_.dot(l);
    value_hessian(qp, k);
    p_[k] = hx_;
    p_[k].noalias() += mul(Hux_.transpose(), l);
    p_[k].noalias() += mul(L.transpose(), z_[k]);
    return true;
  }

  /// u_k, x_{k+1}, the bound multipliers of stage k's fixed inputs and pi_k; the check's terms.
  void roll_out_stage(const OcpQp& qp, int k, OcpQpSolution& s, ActiveSetFeedbackResult& result) {
    const Mapped<VecX> x(s.x[k].data(), nx_);
    Eigen::Map<VecU> u(s.u[k].data(), nu_);
    Eigen::Map<VecX> next(s.x[k + 1].data(), nx_);
    u = l_[k];
    u.noalias() += mul(L_[k], x);
    next = Mapped<VecX>(qp.b[k].data(), nx_);
    const Mapped<MatXX> A(qp.A[k].data(), nx_, nx_);
    const Mapped<MatXU> B(qp.B[k].data(), nx_, nu_);
    if constexpr (kFixedSize) {
      riccati_detail::add_structured_dynamics(structure_[k], A, B, x, u, combined_, next);
    } else {
      next.noalias() += A * x;
      next.noalias() += B * u;
    }
    s.lam_u_lower[k].setZero();
    s.lam_u_upper[k].setZero();
    s.lam_x_lower[k + 1].setZero();
    s.lam_x_upper[k + 1].setZero();
    double& violation = result.bound_violation;
    double& wrong_sign = result.multiplier_violation;
    for (int i = 0; i < nu_; ++i) {
      const Fix& f = fix(k, i);
      if (f.source != Source::input_lower) violation = std::max(violation, qp.u_lower[k][i] - u(i));
      if (f.source != Source::input_upper) violation = std::max(violation, u(i) - qp.u_upper[k][i]);
      if (f.source == Source::none) continue;
      // The fixed input's Q-function gradient nu; stationarity asks nu + c mu = 0 of the
      // equality's multiplier mu, and a bound's multiplier is mu (upper) or -mu (lower).
      const double force = Z_[k].row(i).dot(x) + z_[k](i);
      double lam = 0.0;
      switch (f.source) {
        case Source::input_lower:
          lam = s.lam_u_lower[k][i] = force;
          break;
        case Source::input_upper:
          lam = s.lam_u_upper[k][i] = -force;
          break;
        case Source::state_lower:
          lam = s.lam_x_lower[k + 1][f.state] = force / f.coefficient;
          break;
        default:
          lam = s.lam_x_upper[k + 1][f.state] = -force / f.coefficient;
      }
      wrong_sign = std::max(wrong_sign, -lam);
    }
    for (int j = 0; j < nx_; ++j) {
      const Source source = state_fixed(k + 1, j);
      if (source != Source::state_lower) {
        violation = std::max(violation, qp.x_lower[k + 1][j] - next(j));
      }
      if (source != Source::state_upper) {
        violation = std::max(violation, next(j) - qp.x_upper[k + 1][j]);
      }
    }
    // pi_k = grad V_{k+1}(x_{k+1}) plus the force of x_{k+1}'s active bound.
    Eigen::Map<VecX> pi(s.pi[k].data(), nx_);
    pi = p_[k + 1] + s.lam_x_upper[k + 1] - s.lam_x_lower[k + 1];
    if constexpr (kFixedSize) {
      riccati_detail::symmetric_product(P_[k + 1], next, x_);
      pi += x_;
    } else {
      pi.noalias() += P_[k + 1] * next;
    }
  }

  OcpQpDimensions dims_;
  double tolerance_;
  int n_, nx_, nu_;
  double constant_ = 0.0;       ///< Value function at x_0 = 0.
  bool factors_valid_ = false;  ///< The last prepare() succeeded: its factors may be kept.

  Stages<MatXX> P_;
  Stages<VecX> p_;
  Stages<MatUX> L_, Z_;
  Stages<VecU> l_, z_;
  std::vector<Fix> fix_;                ///< n x nu, per stage and input.
  std::vector<Fix> previous_fix_;       ///< fix_ of the factorisation a correction starts from.
  std::vector<double> stage_constant_;  ///< V_k(0), per node (n + 1).
  std::vector<int> fixed_;              ///< The fixed inputs of the stage being factorised.
  int fixed_count_ = 0;
  std::vector<Source> state_fixed_;   ///< (n + 1) x nx: the active bound of x_k(j), if any.
  std::vector<Structure> structure_;  ///< Per stage, fixed-size kernels only.
  MatXX PA_, Hxx_;
  MatXU PB_;
  MatUX Hux_, BtPA_, Lfix_, T_, HuuL_;
  MatUU Huu_, BtPB_, Hhat_, Hhat_inv_;
  Eigen::LLT<MatUU> llt_;
  VecX g_, hx_, x_;
  VecU hu_, btg_, alpha_, t_, force_, tmpu_, combined_;
};

template <int NX, int NU>
std::unique_ptr<ActiveSetRiccati::Kernel> make_kernel(const OcpQpDimensions& dimensions,
                                                      double tolerance) {
  return std::make_unique<Kernel<NX, NU>>(dimensions, tolerance);
}

}  // namespace active_set_detail
}  // namespace furrow::ocp
