#include "furrow/ocp/mhe_recursive_qp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace furrow::ocp {
namespace {

constexpr int kMaxBoxed = MheRecursiveQp::kMaxBoxedStates;
using BoxMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxBoxed, kMaxBoxed>;
using BoxVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBoxed, 1>;

enum class BoxState : int { free = 0, lower = 1, upper = 2 };

/// min 0.5 (x - c)'S (x - c) over lower <= x <= upper (S positive definite, m <= kMaxBoxed) by
/// enumerating the active sets: the KKT point of a strictly convex QP is unique, so the first
/// set whose point is feasible with multipliers of the right sign is the solution. `gradient` is
/// S (x - c). Returns false when no set qualifies (only through rounding at the tolerances).
class BoxQp {
 public:
  bool solve(const BoxMatrix& S, const BoxVector& c, const BoxVector& lower, const BoxVector& upper,
             double tolerance, BoxVector& x, BoxVector& gradient, BoxState* states) noexcept {
    const int m = static_cast<int>(c.size());
    int combinations = 1;
    for (int i = 0; i < m; ++i) combinations *= 3;
    const double scale = std::max(1.0, S.cwiseAbs().maxCoeff());
    for (int code = 1; code < combinations; ++code) {
      int rest = code;
      bool possible = true;
      int free_count = 0;
      for (int i = 0; i < m; ++i) {
        states[i] = static_cast<BoxState>(rest % 3);
        rest /= 3;
        if (states[i] == BoxState::lower && !std::isfinite(lower(i))) possible = false;
        if (states[i] == BoxState::upper && !std::isfinite(upper(i))) possible = false;
        if (states[i] == BoxState::free) free_map_[free_count++] = i;
      }
      if (!possible) continue;
      x = c;
      for (int i = 0; i < m; ++i) {
        if (states[i] == BoxState::lower) x(i) = lower(i);
        if (states[i] == BoxState::upper) x(i) = upper(i);
      }
      if (free_count > 0) {
        // S_FF y_F = -S_FA (x_A - c_A).
        free_matrix_.resize(free_count, free_count);
        free_rhs_.resize(free_count);
        for (int a = 0; a < free_count; ++a) {
          double rhs = 0.0;
          for (int j = 0; j < m; ++j) {
            if (states[j] != BoxState::free) rhs -= S(free_map_[a], j) * (x(j) - c(j));
          }
          free_rhs_(a) = rhs;
          for (int b = 0; b < free_count; ++b) free_matrix_(a, b) = S(free_map_[a], free_map_[b]);
        }
        llt_.compute(free_matrix_);
        if (llt_.info() != Eigen::Success) continue;
        free_rhs_ = llt_.solve(free_rhs_);
        for (int a = 0; a < free_count; ++a) x(free_map_[a]) = c(free_map_[a]) + free_rhs_(a);
      }
      gradient.noalias() = S * (x - c);
      const double gradient_tolerance =
          tolerance * scale * std::max(1.0, (x - c).cwiseAbs().maxCoeff());
      bool kkt = true;
      for (int i = 0; i < m && kkt; ++i) {
        switch (states[i]) {
          case BoxState::free:
            kkt = x(i) >= lower(i) - tolerance && x(i) <= upper(i) + tolerance;
            break;
          case BoxState::lower:
            kkt = gradient(i) >= -gradient_tolerance;
            break;
          case BoxState::upper:
            kkt = gradient(i) <= gradient_tolerance;
            break;
        }
      }
      if (kkt) return true;
    }
    return false;
  }

 private:
  int free_map_[kMaxBoxed] = {};
  BoxMatrix free_matrix_;
  BoxVector free_rhs_;
  Eigen::LLT<BoxMatrix> llt_;
};

/// L with L L' = P from P's lower triangle (P symmetric); false unless positive definite.
/// Right-looking: once column j's pivot is known the column is subtracted from every later
/// column, so the updates in a row of the loop are independent of each other (no chain of
/// dependent vector operations). Every update runs over whole columns (the entries above the
/// diagonal are zeroed once a column is final), which for compile-time sizes are fixed-length
/// vector operations: faster here than the blocked library routines.
template <class Input, class Matrix>
bool lower_cholesky(const Input& P, Matrix& L) noexcept {
  const Eigen::Index n = P.rows();
  L = P;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double diagonal = L(j, j);
    if (!(diagonal > 0.0) || !std::isfinite(diagonal)) return false;
    // The later columns take the unscaled column over the pivot (l_ij l_j = u_ij u_j / d), so
    // the next pivot waits for one division only; the square root runs beside it. Entries
    // above a column's diagonal are don't-cares until it is final.
    const double inverse_pivot = 1.0 / diagonal;
    const double scale = 1.0 / std::sqrt(diagonal);
    for (Eigen::Index i = j + 1; i < n; ++i) L.col(i) -= (L(i, j) * inverse_pivot) * L.col(j);
    L.col(j) *= scale;
    L.col(j).head(j).setZero();
  }
  return true;
}

/// X <- L^-1 X for a lower-triangular L (zeros above the diagonal) given the reciprocals of its
/// diagonal: forward substitution in whole-column updates, row k of every column at a time
/// (independent updates; each column sees the column-by-column order). `first_row(j)`: the
/// first row of column j that may be nonzero (0 for a general X, j for the identity).
template <class Matrix, class Rhs, class FirstRow>
void forward_substitute(const Matrix& L, const double* reciprocal, Rhs& X,
                        FirstRow first_row) noexcept {
  const Eigen::Index n = L.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      if (k < first_row(j)) continue;
      const double x = X(k, j) * reciprocal[k];
      X.col(j) -= x * L.col(k);  // Rows < k: L is 0 there; row k is set next.
      X(k, j) = x;
    }
  }
}

/// X <- L^-1 X and v <- L^-1 v in one sweep (v as one more column of X).
template <class Matrix, class Rhs, class Vector>
void forward_substitute_both(const Matrix& L, const double* reciprocal, Rhs& X,
                             Vector& v) noexcept {
  const Eigen::Index n = L.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      const double x = X(k, j) * reciprocal[k];
      X.col(j) -= x * L.col(k);
      X(k, j) = x;
    }
    const double x = v(k) * reciprocal[k];
    v -= x * L.col(k);
    v(k) = x;
  }
}

/// L^-1 of a lower-triangular L (zeros above the diagonal) with a positive diagonal: forward
/// substitution on the identity's columns (column j is zero above row j).
template <class Matrix>
void lower_inverse(const Matrix& L, Matrix& inverse) noexcept {
  const Eigen::Index n = L.rows();
  double reciprocal[MheRecursiveQp::kMaxStates];
  for (Eigen::Index k = 0; k < n; ++k) reciprocal[k] = 1.0 / L(k, k);
  inverse.setIdentity();
  forward_substitute(L, reciprocal, inverse, [](Eigen::Index j) { return j; });
}

/// x <- L^-T x (back substitution with the transpose), L as in forward_substitute.
template <class Matrix, class Vector>
void back_substitute_transposed(const Matrix& L, const double* reciprocal, Vector& x) noexcept {
  for (Eigen::Index k = L.rows() - 1; k >= 0; --k) {
    const double b = x(k);
    x(k) = 0.0;  // The dot below then sums over the solved rows > k only.
    x(k) = (b - L.col(k).dot(x)) * reciprocal[k];
  }
}

/// Lower triangle of X'X (the upper one is not written): the columns' dot products.
template <class Matrix, class Result>
void lower_gram(const Matrix& X, Result& gram) noexcept {
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    for (Eigen::Index i = j; i < X.cols(); ++i) gram(i, j) = X.col(i).dot(X.col(j));
  }
}

/// The upper triangle of a symmetric matrix from its lower one.
template <class Matrix>
void mirror_lower(Matrix& m) noexcept {
  for (Eigen::Index j = 1; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < j; ++i) m(i, j) = m(j, i);
  }
}

template <int NZ, int NW>
class Kernel final : public MheRecursiveQp {
  using MatZ = Eigen::Matrix<double, NZ, NZ>;
  using MatZW = Eigen::Matrix<double, NZ, NW>;
  using MatWZ = Eigen::Matrix<double, NW, NZ>;
  using MatW = Eigen::Matrix<double, NW, NW>;
  using VecZ = Eigen::Matrix<double, NZ, 1>;
  using VecW = Eigen::Matrix<double, NW, 1>;
  template <class T>
  using Stages = std::vector<T, Eigen::aligned_allocator<T>>;

 public:
  explicit Kernel(const OcpQpDimensions& dims)
      : dims_(dims),
        nz_(dims.nx),
        nw_(dims.nu),
        whitened_gradient_(dims.horizon, VecZ::Zero(dims.nx)),
        ehat_(dims.horizon, VecW::Zero(dims.nu)),
        mean_(dims.horizon, VecZ::Zero(dims.nx)),
        cost_factor_(dims.horizon, MatZ::Zero(dims.nx, dims.nx)),
        cost_reciprocal_(dims.horizon, VecZ::Zero(dims.nx)),
        whitened_(dims.horizon, MatZ::Zero(dims.nx, dims.nx)),
        prediction_factor_inverse_(dims.horizon, MatZ::Zero(dims.nx, dims.nx)),
        input_map_(dims.horizon, MatWZ::Zero(dims.nu, dims.nx)),
        input_covariance_(dims.horizon, MatW::Zero(dims.nu, dims.nu)),
        info_(MatZ::Zero(nz_, nz_)),
        info_vector_(VecZ::Zero(nz_)),
        factor_(MatZ::Zero(nz_, nz_)),
        factor_inverse_(MatZ::Zero(nz_, nz_)),
        covariance_(MatZ::Zero(nz_, nz_)),
        prediction_(MatZ::Zero(nz_, nz_)),
        prediction_inverse_(MatZ::Zero(nz_, nz_)),
        last_prediction_partial_(MatZ::Zero(nz_, nz_)),
        last_mean_partial_(VecZ::Zero(nz_)),
        input_factor_(MatW::Zero(nw_, nw_)),
        input_factor_inverse_(MatW::Zero(nw_, nw_)),
        newest_prediction_(MatZ::Zero(nz_, nz_)),
        b_input_covariance_(MatZW::Zero(nz_, nw_)),
        unconstrained_(VecZ::Zero(nz_)),
        step_(VecZ::Zero(nz_)),
        innovation_(VecZ::Zero(nz_)),
        whitened_innovation_(VecZ::Zero(nz_)),
        multiplier_(VecZ::Zero(nz_)) {}

  const OcpQpDimensions& dimensions() const noexcept override { return dims_; }
  bool fixed_size() const noexcept override { return NZ != Eigen::Dynamic; }

  MheRecursiveResult prepare(const OcpQp& qp) noexcept override {
    prepared_ = false;
    interval_factored_ = false;
    node_factored_ = false;
    newest_solved_ = false;
    const int N = dims_.horizon;
    for (int k = 0; k < N; ++k) {
      if (!qp.S[k].isZero(0.0)) return {MheRecursiveStatus::not_applicable, "S_k is not zero"};
    }
    info_ = map_z(qp.Q[0]);
    info_vector_ = qp.q[0];
    for (int k = 0; k < N; ++k) {
      // V_k = 0.5 d'P d + p'd with P = L L': minimiser -P^-1 p, and with W = L^-1 A' the
      // prediction A P^-1 A' = W'W and the smoother's P^-1 A' = L^-T W (kept as L^-1, W).
      // Triangular solves with L instead of its inverse; P^-1 = L^-T L^-1, W'W symmetric.
      MatZ& factor = cost_factor_[k];
      if (!lower_cholesky(info_, factor)) {
        return {MheRecursiveStatus::not_applicable, "cost-to-arrive not positive definite"};
      }
      double* reciprocal = cost_reciprocal_[k].data();
      for (int i = 0; i < nz_; ++i) reciprocal[i] = 1.0 / factor(i, i);
      // With g = L^-1 p: minimiser -L^-T g and A times it -W'g, so g is kept (the smoother
      // applies L^-T once) and solved for together with W.
      const auto A = map_z(qp.A[k]);
      MatZ& whitened = whitened_[k];
      VecZ& whitened_gradient = whitened_gradient_[k];
      whitened = A.transpose();
      whitened_gradient = info_vector_;
      forward_substitute_both(factor, reciprocal, whitened, whitened_gradient);
      lower_gram(whitened, prediction_);
      mirror_lower(prediction_);
      mean_[k] = qp.b[k];
      mean_[k].noalias() -= whitened.transpose() * whitened_gradient;
      if (k == N - 1) {
        last_prediction_partial_ = prediction_;
        last_mean_partial_ = mean_[k];
        break;
      }
      if (!finish_interval(k, qp)) {
        return {MheRecursiveStatus::not_applicable, "prediction covariance not positive definite"};
      }
      finish_interval_mean(k, qp);
      info_ = prediction_inverse_;
      info_ += map_z(qp.Q[k + 1]);
      info_vector_.noalias() = -prediction_inverse_ * mean_[k];
      info_vector_ += qp.q[k + 1];
    }
    prepared_ = true;
    return {MheRecursiveStatus::solved, {}};
  }

  MheRecursiveResult factor_newest_interval(const OcpQp& qp) noexcept override {
    node_factored_ = false;
    newest_solved_ = false;
    interval_factored_ = false;
    if (!prepared_) return {MheRecursiveStatus::not_applicable, "factor without prepare"};
    prediction_ = last_prediction_partial_;
    if (!finish_interval(dims_.horizon - 1, qp)) {
      return {MheRecursiveStatus::not_applicable, "prediction covariance not positive definite"};
    }
    newest_prediction_ = prediction_;
    interval_factored_ = true;
    return {MheRecursiveStatus::solved, {}};
  }

  MheRecursiveResult factor_newest_node(const OcpQp& qp) noexcept override {
    node_factored_ = false;
    newest_solved_ = false;
    if (!interval_factored_) {
      return {MheRecursiveStatus::not_applicable, "node N before interval N-1"};
    }
    info_ = prediction_inverse_;
    info_ += map_z(qp.Q[dims_.horizon]);
    if (!lower_cholesky(info_, factor_)) {
      return {MheRecursiveStatus::not_applicable, "node N cost not positive definite"};
    }
    lower_inverse(factor_, factor_inverse_);
    covariance_.noalias() = factor_inverse_.transpose().lazyProduct(factor_inverse_);
    node_factored_ = true;
    return {MheRecursiveStatus::solved, {}};
  }

  MheRecursiveResult predict_newest(const OcpQp& qp, Eigen::Ref<Eigen::VectorXd> mean,
                                    Eigen::Ref<Eigen::MatrixXd> covariance) noexcept override {
    if (!prepared_) return {MheRecursiveStatus::not_applicable, "predict without prepare"};
    if (!interval_factored_) {
      const MheRecursiveResult factored = factor_newest_interval(qp);
      if (!factored.solved()) return factored;
    }
    newest_mean(qp);
    mean = mean_[dims_.horizon - 1];
    covariance = newest_prediction_;
    return {MheRecursiveStatus::solved, {}};
  }

  bool newest_covariance(Eigen::Ref<Eigen::MatrixXd> covariance) const noexcept override {
    if (!node_factored_) return false;
    covariance = covariance_;
    return true;
  }

  MheRecursiveResult solve_newest(const OcpQp& qp, OcpQpSolution& solution,
                                  double feasibility_tolerance) noexcept override {
    newest_solved_ = false;
    if (!node_factored_) return {MheRecursiveStatus::not_applicable, "solve before factor"};
    const int N = dims_.horizon;
    newest_mean(qp);
    info_vector_.noalias() = -prediction_inverse_ * mean_[N - 1];
    info_vector_ += qp.q[N];
    innovation_.noalias() = factor_inverse_ * info_vector_;
    unconstrained_.noalias() = -factor_inverse_.transpose() * innovation_;
    step_ = unconstrained_;
    multiplier_.setZero();  // Gradient of V_N at the step: nonzero only where a bound is active.
    const MheRecursiveResult boxed = apply_node_bounds(qp, feasibility_tolerance);
    if (!boxed.solved()) return boxed;
    solution.x[N] = step_;
    smooth_interval(N - 1, solution);
    newest_solved_ = true;
    return {MheRecursiveStatus::solved, {}};
  }

  MheRecursiveResult complete(const OcpQp& qp, OcpQpSolution& solution,
                              double feasibility_tolerance) noexcept override {
    if (!newest_solved_) return {MheRecursiveStatus::not_applicable, "complete before solve"};
    newest_solved_ = false;
    const int N = dims_.horizon;
    // solve_newest() took interval N-1's step.
    for (int k = N - 2; k >= 0; --k) smooth_interval(k, solution);
    for (int k = 0; k <= N; ++k) {
      if (!within(solution.x[k], qp.x_lower[k], qp.x_upper[k], feasibility_tolerance)) {
        return {MheRecursiveStatus::bound_elsewhere, "a state bound before node N is active"};
      }
    }
    for (int k = 0; k < N; ++k) {
      if (!within(solution.u[k], qp.u_lower[k], qp.u_upper[k], feasibility_tolerance)) {
        return {MheRecursiveStatus::bound_elsewhere, "an input bound is active"};
      }
    }
    set_multipliers(qp, solution);
    return {MheRecursiveStatus::solved, {}};
  }

  MheRecursiveResult solve(const OcpQp& qp, OcpQpSolution& solution,
                           double feasibility_tolerance) noexcept override {
    const MheRecursiveResult interval = factor_newest_interval(qp);
    if (!interval.solved()) return interval;
    const MheRecursiveResult node = factor_newest_node(qp);
    if (!node.solved()) return node;
    const MheRecursiveResult newest = solve_newest(qp, solution, feasibility_tolerance);
    if (!newest.solved()) return newest;
    return complete(qp, solution, feasibility_tolerance);
  }

 private:
  Eigen::Map<const MatZ> map_z(const Eigen::MatrixXd& m) const noexcept {
    return Eigen::Map<const MatZ>(m.data(), nz_, nz_);
  }

  static bool within(const Eigen::VectorXd& v, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper, double tolerance) noexcept {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (!(v(i) >= lower(i) - tolerance && v(i) <= upper(i) + tolerance)) return false;
    }
    return true;
  }

  /// The smoother's step for interval k from solution.x[k + 1]: y = M^-1 (d_{k+1} - m_k),
  /// d_k = dhat + P^-1 A' y = L^-T (W y - g), e_k = ehat + R^-1 B' y.
  void smooth_interval(int k, OcpQpSolution& solution) noexcept {
    innovation_ = solution.x[k + 1];
    innovation_ -= mean_[k];
    whitened_innovation_.noalias() = prediction_factor_inverse_[k] * innovation_;
    innovation_.noalias() = prediction_factor_inverse_[k].transpose() * whitened_innovation_;
    whitened_innovation_.noalias() = whitened_[k] * innovation_;
    whitened_innovation_ -= whitened_gradient_[k];
    back_substitute_transposed(cost_factor_[k], cost_reciprocal_[k].data(), whitened_innovation_);
    solution.x[k] = whitened_innovation_;
    solution.u[k] = ehat_[k];
    solution.u[k].noalias() += input_map_[k] * innovation_;
  }

  /// Node N's box multipliers, then pi from stationarity in x_N .. x_1.
  void set_multipliers(const OcpQp& qp, OcpQpSolution& solution) const noexcept {
    const int N = dims_.horizon;
    for (auto& v : solution.lam_x_lower) v.setZero();
    for (auto& v : solution.lam_x_upper) v.setZero();
    for (auto& v : solution.lam_u_lower) v.setZero();
    for (auto& v : solution.lam_u_upper) v.setZero();
    solution.lam_initial.setZero();
    for (int i = 0; i < nz_; ++i) {
      if (multiplier_(i) > 0.0) solution.lam_x_lower[N](i) = multiplier_(i);
      if (multiplier_(i) < 0.0) solution.lam_x_upper[N](i) = -multiplier_(i);
    }
    solution.pi[N - 1] = qp.q[N];
    solution.pi[N - 1].noalias() += map_z(qp.Q[N]) * solution.x[N];
    solution.pi[N - 1] -= multiplier_;
    for (int k = N - 1; k >= 1; --k) {
      solution.pi[k - 1] = qp.q[k];
      solution.pi[k - 1].noalias() += map_z(qp.Q[k]) * solution.x[k];
      solution.pi[k - 1].noalias() += map_z(qp.A[k]).transpose() * solution.pi[k];
    }
  }

  /// Interval N-1's vectors from its factorisation and the current r_{N-1}.
  void newest_mean(const OcpQp& qp) noexcept {
    const int N = dims_.horizon;
    mean_[N - 1] = last_mean_partial_;
    finish_interval_mean(N - 1, qp);
  }

  /// With prediction_ = A P^-1 A': adds the input's part of interval k's covariance,
  /// factorises M_k and inverts it into prediction_inverse_ (the matrices only: R_k, not r_k).
  bool finish_interval(int k, const OcpQp& qp) noexcept {
    if (nw_ > 0) {
      if (!invert_input_cost(Eigen::Map<const MatW>(qp.R[k].data(), nw_, nw_),
                             input_covariance_[k])) {
        return false;
      }
      const auto B = Eigen::Map<const MatZW>(qp.B[k].data(), nz_, nw_);
      b_input_covariance_.noalias() = B.lazyProduct(input_covariance_[k]);
      prediction_.noalias() += b_input_covariance_.lazyProduct(B.transpose());
      input_map_[k] = b_input_covariance_.transpose();
    }
    if (!lower_cholesky(prediction_, factor_)) return false;
    lower_inverse(factor_, prediction_factor_inverse_[k]);
    lower_gram(prediction_factor_inverse_[k], prediction_inverse_);
    mirror_lower(prediction_inverse_);
    return prediction_inverse_.allFinite();
  }

  /// R^-1 of a positive definite R: by its diagonal where R is diagonal (the MHE's input
  /// weights always are), else by its Cholesky factor. False unless positive definite.
  bool invert_input_cost(const Eigen::Map<const MatW>& R, MatW& inverse) noexcept {
    bool diagonal = true;
    for (int j = 0; j < nw_ && diagonal; ++j) {
      for (int i = 0; i < nw_; ++i) diagonal = diagonal && (i == j || R(i, j) == 0.0);
    }
    if (!diagonal) {
      if (!lower_cholesky(R, input_factor_)) return false;
      lower_inverse(input_factor_, input_factor_inverse_);
      inverse.noalias() = input_factor_inverse_.transpose().lazyProduct(input_factor_inverse_);
      return true;
    }
    inverse.setZero();
    for (int i = 0; i < nw_; ++i) {
      if (!(R(i, i) > 0.0) || !std::isfinite(R(i, i))) return false;
      inverse(i, i) = 1.0 / R(i, i);
    }
    return true;
  }

  /// With mean_[k] = A dhat + b: the input's part of interval k's mean, ehat_k = -R_k^-1 r_k.
  void finish_interval_mean(int k, const OcpQp& qp) noexcept {
    if (nw_ == 0) return;
    ehat_[k].noalias() = -input_covariance_[k] * qp.r[k];
    mean_[k].noalias() += Eigen::Map<const MatZW>(qp.B[k].data(), nz_, nw_) * ehat_[k];
  }

  /// step_ = argmin V_N over node N's box (unconstrained_ when it lies inside); multiplier_ is
  /// V_N's gradient there. factor_inverse_ is L^-1 of V_N's Hessian.
  MheRecursiveResult apply_node_bounds(const OcpQp& qp, double tolerance) noexcept {
    const int N = dims_.horizon;
    const Eigen::VectorXd& lower = qp.x_lower[N];
    const Eigen::VectorXd& upper = qp.x_upper[N];
    int boxed = 0;
    bool inside = true;
    for (int i = 0; i < nz_; ++i) {
      if (!std::isfinite(lower(i)) && !std::isfinite(upper(i))) continue;
      inside = inside && unconstrained_(i) >= lower(i) && unconstrained_(i) <= upper(i);
      if (boxed < kMaxBoxed) boxed_index_[boxed] = i;
      ++boxed;
    }
    if (inside) return {MheRecursiveStatus::solved, {}};
    if (boxed > kMaxBoxed) {
      return {MheRecursiveStatus::not_applicable, "too many bounded components at node N"};
    }
    // In the bounded components b, V_N reduces to 0.5 (x - c)'S (x - c) with S = (Sigma_bb)^-1
    // (covariance_: factor_newest_node()).
    box_covariance_.resize(boxed, boxed);
    box_center_.resize(boxed);
    box_lower_.resize(boxed);
    box_upper_.resize(boxed);
    for (int a = 0; a < boxed; ++a) {
      const int i = boxed_index_[a];
      box_center_(a) = unconstrained_(i);
      box_lower_(a) = lower(i);
      box_upper_(a) = upper(i);
      for (int b = 0; b < boxed; ++b) box_covariance_(a, b) = covariance_(i, boxed_index_[b]);
    }
    box_llt_.compute(box_covariance_);
    if (box_llt_.info() != Eigen::Success) {
      return {MheRecursiveStatus::not_applicable, "node N covariance not positive definite"};
    }
    box_information_ = box_llt_.solve(BoxMatrix::Identity(boxed, boxed));
    box_x_.resize(boxed);
    box_gradient_.resize(boxed);
    if (!box_qp_.solve(box_information_, box_center_, box_lower_, box_upper_, tolerance, box_x_,
                       box_gradient_, box_states_)) {
      return {MheRecursiveStatus::not_applicable, "node N box QP without a KKT point"};
    }
    // The free components follow the bounded ones: step = x* + Sigma_:b S (x_b - c).
    for (int a = 0; a < boxed; ++a) {
      const int i = boxed_index_[a];
      step_.noalias() += covariance_.col(i) * box_gradient_(a);
      multiplier_(i) = box_gradient_(a);
    }
    for (int a = 0; a < boxed; ++a) {
      const int i = boxed_index_[a];
      if (box_states_[a] == BoxState::lower) step_(i) = lower(i);
      if (box_states_[a] == BoxState::upper) step_(i) = upper(i);
      if (box_states_[a] == BoxState::free) multiplier_(i) = 0.0;
    }
    return {MheRecursiveStatus::solved, {}};
  }

  OcpQpDimensions dims_;
  int nz_;
  int nw_;
  bool prepared_ = false;
  bool interval_factored_ = false;  ///< Interval N-1's matrices (factor_newest_interval()).
  bool node_factored_ = false;      ///< Node N's factor and covariance_ (factor_newest_node()).
  bool newest_solved_ = false;      ///< step_ and multiplier_ (solve_newest()).

  // Per interval k: minimisers of V_k and of the input cost, the predicted mean m_k, and what
  // the smoother needs: P_k^-1 A_k' = L_k^-T W_k, the inverse Cholesky factor of M_k,
  // R_k^-1 B_k'.
  Stages<VecZ> whitened_gradient_;  ///< L_k^-1 p_k.
  Stages<VecW> ehat_;
  Stages<VecZ> mean_;
  Stages<MatZ> cost_factor_;      ///< L_k with L_k L_k' = P_k.
  Stages<VecZ> cost_reciprocal_;  ///< 1 / diag(L_k).
  Stages<MatZ> whitened_;
  Stages<MatZ> prediction_factor_inverse_;
  Stages<MatWZ> input_map_;
  Stages<MatW> input_covariance_;  ///< R_k^-1.

  MatZ info_;
  VecZ info_vector_;
  MatZ factor_;
  MatZ factor_inverse_;
  MatZ covariance_;
  MatZ prediction_;
  MatZ prediction_inverse_;
  MatZ last_prediction_partial_;
  VecZ last_mean_partial_;
  MatW input_factor_;
  MatW input_factor_inverse_;
  MatZ newest_prediction_;  ///< M_{N-1}.
  MatZW b_input_covariance_;
  VecZ unconstrained_;
  VecZ step_;
  VecZ innovation_;
  VecZ whitened_innovation_;
  VecZ multiplier_;

  int boxed_index_[kMaxBoxed] = {};
  BoxState box_states_[kMaxBoxed] = {};
  BoxMatrix box_covariance_;
  BoxMatrix box_information_;
  BoxVector box_center_;
  BoxVector box_lower_;
  BoxVector box_upper_;
  BoxVector box_x_;
  BoxVector box_gradient_;
  Eigen::LLT<BoxMatrix> box_llt_;
  BoxQp box_qp_;
};

}  // namespace

std::unique_ptr<MheRecursiveQp> make_mhe_recursive_qp(const OcpQpDimensions& dimensions) {
  if (dimensions.horizon < 1 || dimensions.nx < 1 || dimensions.nu < 0 ||
      dimensions.nx > MheRecursiveQp::kMaxStates || dimensions.nu > MheRecursiveQp::kMaxStates) {
    throw std::invalid_argument(
        "make_mhe_recursive_qp: needs horizon >= 1, 1 <= nx <= 64 and 0 <= nu <= 64");
  }
  // The NMHE's shapes: drawbar angle per interval (10 states, 4 inputs), window-constant (11, 3)
  // or taken from the hitch link's yaw (10, 3).
  if (dimensions.nx == 10 && dimensions.nu == 4) return std::make_unique<Kernel<10, 4>>(dimensions);
  if (dimensions.nx == 11 && dimensions.nu == 3) return std::make_unique<Kernel<11, 3>>(dimensions);
  if (dimensions.nx == 10 && dimensions.nu == 3) return std::make_unique<Kernel<10, 3>>(dimensions);
  return std::make_unique<Kernel<Eigen::Dynamic, Eigen::Dynamic>>(dimensions);
}

}  // namespace furrow::ocp
