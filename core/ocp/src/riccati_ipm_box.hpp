#pragma once
// The box constraints lower <= z <= upper of one stage block of riccati_ipm: slacks, multipliers
// and their share of every interior point step (see docs/qp-solvers.md for the formulas).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace furrow::ocp::riccati_detail {

// Cold start: slacks at least kColdSlackFloor inside, multipliers kColdMu / s (every pair on the
// central path at mu = kColdMu). 0.1 and 0.1 took 12 % fewer iterations on the QP tests' problems
// but a third more (21 against 16 on average) in a closed NMPC loop far from its reference, where
// the active set changes most: the robust 1 and 1 stay.
inline constexpr double kColdSlackFloor = 1.0;
inline constexpr double kColdMu = 1.0;
// Floor of warm-started slacks and multipliers: the starting complementarity of the inactive
// bounds (lam at the floor times their slack), which the first step's fraction to the boundary
// 1 - mu leaves of every residual (docs/qp-solvers.md).
inline constexpr double kWarmFloor = 1e-8;
// Slacks and multipliers of finite bounds never fall below this after a step: a step that lands
// on the boundary in round-off (tau rounds to 1) would otherwise make 1 / s or lam / s infinite.
inline constexpr double kPositivityFloor = 1e-30;

/// What Box::load found wrong with a block's bounds, accumulated over blocks.
struct BoxFlaws {
  bool nan = false;           ///< A bound is NaN.
  bool inconsistent = false;  ///< lower > upper, lower = +inf or upper = -inf (enforced only).
};

/// Max that keeps NaN once seen.
inline void raise_to(double& worst, double value) {
  if (std::isnan(worst)) return;
  if (!(value <= worst)) worst = value;
}

/// Absent (infinite) bounds have mask 0, bound 0, s = 1 and lam = 0, so that the masked formulas
/// stay finite and contribute nothing; the masks are rebuilt at every solve. A block without any
/// finite bound (every state of the NMPC QP) is skipped altogether: its steps, residuals and
/// Hessian are zero by construction.
template <typename Vec>
struct Box {
  Vec lower, upper, has_lower, has_upper;
  Vec s_lower, s_upper, lam_lower, lam_upper;
  Vec inv_s_lower, inv_s_upper;  // 1 / s of the current iterate: one division per iteration.
  Vec ds_lower, ds_upper, dlam_lower, dlam_upper;
  Vec res_lower, res_upper;    // z - lower - s_lower, upper - z - s_upper.
  Vec corr_lower, corr_upper;  // Mehrotra's second-order term ds_aff .* dlam_aff.
  Vec hessian;                 // lam_lower / s_lower + lam_upper / s_upper.
  bool active = false;         // Some bound of this block is finite.

  void resize(int n) {
    for (Vec* v : {&lower, &upper, &has_lower, &has_upper, &s_lower, &s_upper, &lam_lower,
                   &lam_upper, &inv_s_lower, &inv_s_upper, &ds_lower, &ds_upper, &dlam_lower,
                   &dlam_upper, &res_lower, &res_upper, &corr_lower, &corr_upper, &hessian}) {
      v->setZero(n);
    }
  }

  /// Masks and finite copies of the bounds; `enforced` false drops both (fixed x_0). Records
  /// NaN and inconsistent bounds in `flaws`.
  void load(const Eigen::VectorXd& l, const Eigen::VectorXd& u, bool enforced, BoxFlaws& flaws) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    active = false;
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      flaws.nan = flaws.nan || std::isnan(l[i]) || std::isnan(u[i]);
      flaws.inconsistent =
          flaws.inconsistent || (enforced && (l[i] > u[i] || l[i] == kInf || u[i] == -kInf));
      const bool hl = enforced && std::isfinite(l[i]);
      const bool hu = enforced && std::isfinite(u[i]);
      has_lower[i] = hl ? 1.0 : 0.0;
      has_upper[i] = hu ? 1.0 : 0.0;
      lower[i] = hl ? l[i] : 0.0;
      upper[i] = hu ? u[i] : 0.0;
      active = active || hl || hu;
    }
    if (!active) {  // The state every skipped member keeps for the whole solve.
      for (Vec* v : {&s_lower, &s_upper, &inv_s_lower, &inv_s_upper}) v->setOnes();
      for (Vec* v : {&lam_lower, &lam_upper, &ds_lower, &ds_upper, &dlam_lower, &dlam_upper,
                     &res_lower, &res_upper, &corr_lower, &corr_upper, &hessian}) {
        v->setZero();
      }
    }
  }

  int count() const { return active ? static_cast<int>(has_lower.sum() + has_upper.sum()) : 0; }

  /// Slacks from z (floored), multipliers either lam0 (warm) or kColdMu / s (cold, centred).
  void start(const Vec& z, const Eigen::VectorXd* lam_lower0, const Eigen::VectorXd* lam_upper0) {
    if (!active) return;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const double floor = lam_lower0 != nullptr ? kWarmFloor : kColdSlackFloor;
      s_lower[i] = has_lower[i] > 0.0 ? std::max(z[i] - lower[i], floor) : 1.0;
      s_upper[i] = has_upper[i] > 0.0 ? std::max(upper[i] - z[i], floor) : 1.0;
      if (lam_lower0 != nullptr) {
        lam_lower[i] = has_lower[i] * std::max((*lam_lower0)[i], kWarmFloor);
        lam_upper[i] = has_upper[i] * std::max((*lam_upper0)[i], kWarmFloor);
      } else {
        lam_lower[i] = kColdMu * has_lower[i] / s_lower[i];
        lam_upper[i] = kColdMu * has_upper[i] / s_upper[i];
      }
    }
  }

  /// Primal residuals; returns their max-norm and raises `comp` to max s .* lam.
  double residuals(const Vec& z, double& comp) {
    if (!active) return 0.0;
    res_lower = has_lower.cwiseProduct(z - lower - s_lower);
    res_upper = has_upper.cwiseProduct(upper - z - s_upper);
    comp = std::max(comp, std::max(s_lower.cwiseProduct(lam_lower).maxCoeff(),
                                   s_upper.cwiseProduct(lam_upper).maxCoeff()));
    return std::max(res_lower.cwiseAbs().maxCoeff(), res_upper.cwiseAbs().maxCoeff());
  }

  /// This block's share of kkt_residuals() at z: bound violation, |lam (z - bound)| and the
  /// sign of lam. An inactive block has no finite bound and zero multipliers: nothing to add.
  template <typename Parts>
  void add_kkt_terms(const Vec& z, Parts& parts) const {
    if (!active) return;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (has_lower[i] > 0.0) {
        raise_to(parts.bounds, lower[i] - z[i]);
        raise_to(parts.complementarity, std::abs(lam_lower[i] * (z[i] - lower[i])));
      } else {
        raise_to(parts.complementarity, std::abs(lam_lower[i]));
      }
      if (has_upper[i] > 0.0) {
        raise_to(parts.bounds, z[i] - upper[i]);
        raise_to(parts.complementarity, std::abs(lam_upper[i] * (upper[i] - z[i])));
      } else {
        raise_to(parts.complementarity, std::abs(lam_upper[i]));
      }
      raise_to(parts.dual_sign, -lam_lower[i]);
      raise_to(parts.dual_sign, -lam_upper[i]);
    }
  }

  double complementarity_sum() const {
    return active ? s_lower.dot(lam_lower) + s_upper.dot(lam_upper) : 0.0;
  }

  /// Condensed Hessian diagonal of the bounds, and 1 / s for this iteration's two directions.
  void form_hessian() {
    if (!active) return;
    inv_s_lower = s_lower.cwiseInverse();
    inv_s_upper = s_upper.cwiseInverse();
    hessian = lam_lower.cwiseProduct(inv_s_lower) + lam_upper.cwiseProduct(inv_s_upper);
  }

  /// Adds the bounds' share of the Newton right-hand side to `gradient` (see docs/qp-solvers.md):
  /// (r_c + lam r_p) / s with r_c = corr - sigma mu (corr = 0 in the predictor).
  template <typename G>
  void add_gradient(G& gradient, double sigma_mu, bool corrector) const {
    if (!active) return;
    if (corrector) {
      gradient.array() += lam_lower.array() - lam_upper.array() +
                          (has_lower.array() * (corr_lower.array() - sigma_mu) +
                           lam_lower.array() * res_lower.array()) *
                              inv_s_lower.array() -
                          (has_upper.array() * (corr_upper.array() - sigma_mu) +
                           lam_upper.array() * res_upper.array()) *
                              inv_s_upper.array();
    } else {
      gradient.array() += lam_lower.array() - lam_upper.array() +
                          (has_lower.array() * -sigma_mu + lam_lower.array() * res_lower.array()) *
                              inv_s_lower.array() -
                          (has_upper.array() * -sigma_mu + lam_upper.array() * res_upper.array()) *
                              inv_s_upper.array();
    }
  }

  /// Slack and multiplier steps from the primal step dz: dlam = -(r_c + s lam + lam ds) / s.
  template <typename D>
  void recover(const D& dz, double sigma_mu, bool corrector) {
    if (!active) return;
    ds_lower = has_lower.cwiseProduct(dz + res_lower);
    ds_upper = has_upper.cwiseProduct(res_upper - dz);
    if (corrector) {
      dlam_lower.array() =
          -lam_lower.array() - (has_lower.array() * (corr_lower.array() - sigma_mu) +
                                lam_lower.array() * ds_lower.array()) *
                                   inv_s_lower.array();
      dlam_upper.array() =
          -lam_upper.array() - (has_upper.array() * (corr_upper.array() - sigma_mu) +
                                lam_upper.array() * ds_upper.array()) *
                                   inv_s_upper.array();
    } else {
      dlam_lower.array() = -lam_lower.array() -
                           (has_lower.array() * -sigma_mu + lam_lower.array() * ds_lower.array()) *
                               inv_s_lower.array();
      dlam_upper.array() = -lam_upper.array() -
                           (has_upper.array() * -sigma_mu + lam_upper.array() * ds_upper.array()) *
                               inv_s_upper.array();
    }
  }

  /// Largest alpha <= alpha with s + alpha ds >= 0 and lam + alpha dlam >= 0.
  void limit_step(double& alpha) const {
    if (!active) return;
    for (Eigen::Index i = 0; i < s_lower.size(); ++i) {
      if (ds_lower[i] < 0.0) alpha = std::min(alpha, -s_lower[i] / ds_lower[i]);
      if (ds_upper[i] < 0.0) alpha = std::min(alpha, -s_upper[i] / ds_upper[i]);
      if (dlam_lower[i] < 0.0) alpha = std::min(alpha, -lam_lower[i] / dlam_lower[i]);
      if (dlam_upper[i] < 0.0) alpha = std::min(alpha, -lam_upper[i] / dlam_upper[i]);
    }
  }

  double complementarity_after(double alpha) const {
    if (!active) return 0.0;
    return (s_lower + alpha * ds_lower).dot(lam_lower + alpha * dlam_lower) +
           (s_upper + alpha * ds_upper).dot(lam_upper + alpha * dlam_upper);
  }

  void store_corrector() {
    if (!active) return;
    corr_lower = ds_lower.cwiseProduct(dlam_lower);
    corr_upper = ds_upper.cwiseProduct(dlam_upper);
  }

  void step(double alpha) {
    if (!active) return;
    s_lower += alpha * ds_lower;
    s_upper += alpha * ds_upper;
    lam_lower += alpha * dlam_lower;
    lam_upper += alpha * dlam_upper;
    // Masked: an infinite bound keeps s = 1 (its step is 0) and lam = 0.
    s_lower = s_lower.cwiseMax(kPositivityFloor * has_lower);
    s_upper = s_upper.cwiseMax(kPositivityFloor * has_upper);
    lam_lower = lam_lower.cwiseMax(kPositivityFloor * has_lower);
    lam_upper = lam_upper.cwiseMax(kPositivityFloor * has_upper);
  }
};

}  // namespace furrow::ocp::riccati_detail
