#pragma once
// The exact structure of a stage's dynamics that the fixed-size Riccati recursions exploit
// (riccati_ipm's interior point and ActiveSetRiccati), found afresh for every QP. A column j of
// A that is the unit vector e_j is a state the dynamics carry over and no other state depends
// on (the positions of a translation-invariant vehicle model: 4 of the NMPC QP's columns); a
// column that equals a column of B is a state that enters the dynamics as that input does (the
// previous input of the input-rate augmentation, u = u_prev + du: the NMPC QP's last 3).
// Products with such columns are copies of products already formed. The other columns of A and
// the columns of B are sparse (the NMPC QP's 6 general columns of A hold 35 nonzeros of 78, B 22
// of 39: a state or input reaches only the states the model couples it to), so their products
// with P sum P's columns over the nonzeros alone.

#include <Eigen/Core>
#include <array>
#include <bit>
#include <cstdint>

namespace furrow::ocp::riccati_detail {

template <int NX>
struct StageStructure {
  static_assert(NX != Eigen::Dynamic && NX <= 32, "one bit per state, fixed sizes only");
  std::uint32_t unit = 0;        ///< Bit j: A(:, j) = e_j.
  std::uint32_t from_input = 0;  ///< Bit j: A(:, j) = B(:, input[j]).
  std::array<std::int8_t, NX> input{};
  /// Bit i of column j: A(i, j) != 0, for the columns that are neither unit nor from an input.
  std::array<std::uint32_t, NX> a_rows{};
  /// Bit i of column m: B(i, m) != 0 (NU <= NX).
  std::array<std::uint32_t, NX> b_rows{};
  bool s_zero = false;  ///< S = 0: no cross term between state and input.

  bool is_unit(int j) const { return (unit >> j & 1u) != 0; }
  bool is_from_input(int j) const { return (from_input >> j & 1u) != 0; }
};

/// Bit i set where v(i) != 0.
template <typename Vec>
std::uint32_t nonzero_rows(const Vec& v) {
  std::uint32_t rows = 0;
  for (int i = 0; i < v.size(); ++i) rows |= (v(i) != 0.0 ? 1u : 0u) << i;
  return rows;
}

template <int NX, int NU, typename MatA, typename MatB, typename MatS>
StageStructure<NX> structure_of(const MatA& a, const MatB& b, const MatS& s) {
  static_assert(NU <= NX, "b_rows holds NX columns");
  StageStructure<NX> st;
  for (int m = 0; m < NU; ++m) st.b_rows[m] = nonzero_rows(b.col(m));
  for (int j = 0; j < NX; ++j) {
    // The nonzero pattern first: it rules out most candidates without comparing values.
    const std::uint32_t rows = nonzero_rows(a.col(j));
    if (rows == 1u << j && a(j, j) == 1.0) {
      st.unit |= 1u << j;
      continue;
    }
    for (int m = 0; m < NU; ++m) {
      if (rows == st.b_rows[m] && a.col(j) == b.col(m)) {
        st.from_input |= 1u << j;
        st.input[j] = static_cast<std::int8_t>(m);
        break;
      }
    }
    if (!st.is_from_input(j)) st.a_rows[j] = rows;
  }
  st.s_zero = (s.array() == 0.0).all();
  return st;
}

/// y = P v for a symmetric P as dot products with P's contiguous columns: Eigen's coefficient-wise
/// product would walk P's rows with a stride and not vectorise.
template <typename MatP, typename VecV, typename VecY>
void symmetric_product(const MatP& p, const VecV& v, VecY&& y) {
  for (int i = 0; i < p.cols(); ++i) y(i) = p.col(i).dot(v);
}

/// y = P v for a v whose nonzeros are the bits of `rows`: a sum of P's columns (P symmetric or
/// not), exact zeros skipped. Without a nonzero y is zero.
template <typename MatP, typename VecV, typename VecY>
void sparse_column_product(const MatP& p, const VecV& v, std::uint32_t rows, VecY&& y) {
  if (rows == 0) {
    y.setZero();
    return;
  }
  int i = std::countr_zero(rows);
  y = p.col(i) * v(i);
  for (rows &= rows - 1; rows != 0; rows &= rows - 1) {
    i = std::countr_zero(rows);
    y += p.col(i) * v(i);
  }
}

/// PB = P B, B'PB (its upper triangle mirrored), PA = P A and B'PA for a symmetric P, with
/// A's structured columns taken from P, PB and B'PB.
template <int NX, typename MatP, typename MatA, typename MatB, typename MatPB, typename MatBtPB,
          typename MatPA, typename MatBtPA>
void structured_products(const StageStructure<NX>& st, const MatP& p, const MatA& a, const MatB& b,
                         MatPB& pb, MatBtPB& btpb, MatPA& pa, MatBtPA& btpa) {
  for (int m = 0; m < b.cols(); ++m) sparse_column_product(p, b.col(m), st.b_rows[m], pb.col(m));
  for (int j = 0; j < b.cols(); ++j) {
    for (int i = 0; i <= j; ++i) {
      btpb(i, j) = b.col(i).dot(pb.col(j));
      btpb(j, i) = btpb(i, j);
    }
  }
  for (int j = 0; j < NX; ++j) {
    if (st.is_unit(j)) {
      pa.col(j) = p.col(j);
      btpa.col(j) = pb.row(j).transpose();  // B' P e_j, P symmetric.
    } else if (st.is_from_input(j)) {
      pa.col(j) = pb.col(st.input[j]);
      btpa.col(j) = btpb.col(st.input[j]);
    } else {
      sparse_column_product(p, a.col(j), st.a_rows[j], pa.col(j));
      btpa.col(j).noalias() = b.transpose().lazyProduct(pa.col(j));
    }
  }
}

/// (A'PA)(i, j) = A(:, i)' (PA)(:, j): A(:, i) = e_i gives (PA)(i, j), A(:, i) = B(:, m) gives
/// (B'PA)(m, j); the same for j with P symmetric.
template <int NX, typename MatA, typename MatPA, typename MatBtPA>
double transposed_product_entry(const StageStructure<NX>& st, const MatA& a, const MatPA& pa,
                                const MatBtPA& btpa, int i, int j) {
  if (st.is_unit(i)) return pa(i, j);
  if (st.is_unit(j)) return pa(j, i);
  if (st.is_from_input(i)) return btpa(st.input[i], j);
  if (st.is_from_input(j)) return btpa(st.input[j], i);
  return a.col(i).dot(pa.col(j));
}

/// y += A x + B u; a column of A that is B's column m adds x_j to u_m instead (`combined` is
/// scratch of u's size).
template <int NX, typename MatA, typename MatB, typename VecX, typename VecU, typename VecC,
          typename VecY>
void add_structured_dynamics(const StageStructure<NX>& st, const MatA& a, const MatB& b,
                             const VecX& x, const VecU& u, VecC& combined, VecY& y) {
  combined = u;
  for (int j = 0; j < NX; ++j) {
    if (st.is_unit(j)) {
      y(j) += x(j);
    } else if (st.is_from_input(j)) {
      combined(st.input[j]) += x(j);
    } else {
      y += a.col(j) * x(j);
    }
  }
  y.noalias() += b.lazyProduct(combined);
}

}  // namespace furrow::ocp::riccati_detail
