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
// with P sum P's columns over the nonzeros alone (found as they are read: the same pattern at
// every stage, so the branches predict).

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace furrow::ocp::riccati_detail {

template <int NX>
struct StageStructure {
  static_assert(NX != Eigen::Dynamic && NX <= 32, "one bit per state, fixed sizes only");
  std::uint32_t unit = 0;        ///< Bit j: A(:, j) = e_j.
  std::uint32_t from_input = 0;  ///< Bit j: A(:, j) = B(:, input[j]).
  std::array<std::int8_t, NX> input{};
  bool s_zero = false;  ///< S = 0: no cross term between state and input.

  bool is_unit(int j) const { return (unit >> j & 1u) != 0; }
  bool is_from_input(int j) const { return (from_input >> j & 1u) != 0; }
};

template <int NX, int NU, typename MatA, typename MatB, typename MatS>
StageStructure<NX> structure_of(const MatA& a, const MatB& b, const MatS& s) {
  StageStructure<NX> st;
  for (int j = 0; j < NX; ++j) {
    bool unit = true;
    for (int i = 0; i < NX; ++i) unit = unit && a(i, j) == (i == j ? 1.0 : 0.0);
    if (unit) {
      st.unit |= 1u << j;
      continue;
    }
    for (int m = 0; m < NU; ++m) {
      if (a.col(j) == b.col(m)) {
        st.from_input |= 1u << j;
        st.input[j] = static_cast<std::int8_t>(m);
        break;
      }
    }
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

/// y = P v as the sum of P's columns over v's nonzeros (P symmetric or not); exact zeros are
/// skipped, so the sums are those of the dense product less its zero terms.
template <typename MatP, typename VecV, typename VecY>
void sparse_column_product(const MatP& p, const VecV& v, VecY&& y) {
  y.setZero();
  for (int i = 0; i < v.size(); ++i) {
    if (v(i) != 0.0) y += p.col(i) * v(i);
  }
}

/// PB = P B, B'PB (its upper triangle mirrored), PA = P A and B'PA for a symmetric P, with
/// A's structured columns taken from P, PB and B'PB.
template <int NX, typename MatP, typename MatA, typename MatB, typename MatPB, typename MatBtPB,
          typename MatPA, typename MatBtPA>
void structured_products(const StageStructure<NX>& st, const MatP& p, const MatA& a, const MatB& b,
                         MatPB& pb, MatBtPB& btpb, MatPA& pa, MatBtPA& btpa) {
  for (int m = 0; m < b.cols(); ++m) sparse_column_product(p, b.col(m), pb.col(m));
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
      sparse_column_product(p, a.col(j), pa.col(j));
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
