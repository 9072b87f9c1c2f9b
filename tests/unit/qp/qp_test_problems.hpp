#pragma once
// OCP QPs the QP solver tests and benchmarks share: seeded random well-posed problems and one
// shaped like the NMPC's QP (the paper's model linearised, cost on input changes).

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <unsupported/Eigen/AutoDiff>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp::testing {

struct RandomQpOptions {
  bool input_bounds = true;  ///< |u_i| <= 0.4: tight enough that some are active.
  bool state_bounds = true;  ///< Every other state bounded in [-0.8, 1.0].
  bool initial_state_fixed = true;
};

/// A rows x cols matrix of entries uniform in [-1, 1], drawn column by column from `rng`.
inline Eigen::MatrixXd uniform_matrix(std::mt19937& rng, int rows, int cols) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = uni(rng);
  return m;
}

/// A strictly convex OCP QP with mildly unstable dynamics, seeded. Each stage Hessian is
/// L L' + 0.05 I for a random L, so [Q S'; S R] is positive definite.
inline OcpQp random_qp(const OcpQpDimensions& d, unsigned seed, const RandomQpOptions& o = {}) {
  std::mt19937 rng(seed);
  auto random_matrix = [&](int rows, int cols) { return uniform_matrix(rng, rows, cols); };
  OcpQp qp(d);
  const int nv = d.nx + d.nu;
  for (int k = 0; k <= d.horizon; ++k) {
    const Eigen::MatrixXd l = random_matrix(nv, nv) * 0.5;
    const Eigen::MatrixXd h = l * l.transpose() + 0.05 * Eigen::MatrixXd::Identity(nv, nv);
    qp.Q[k] = h.topLeftCorner(d.nx, d.nx);
    qp.q[k] = random_matrix(d.nx, 1) * 0.5;
    if (o.state_bounds) {
      for (int i = 0; i < d.nx; i += 2) {
        qp.x_lower[k][i] = -0.8;
        qp.x_upper[k][i] = 1.0;
      }
    }
    if (k == d.horizon) break;
    qp.S[k] = h.bottomLeftCorner(d.nu, d.nx);
    qp.R[k] = h.bottomRightCorner(d.nu, d.nu);
    qp.r[k] = random_matrix(d.nu, 1) * 0.5;
    qp.A[k] = Eigen::MatrixXd::Identity(d.nx, d.nx) + 0.15 * random_matrix(d.nx, d.nx);
    qp.B[k] = random_matrix(d.nx, d.nu);
    qp.b[k] = random_matrix(d.nx, 1) * 0.1;
    if (o.input_bounds) {
      qp.u_lower[k].setConstant(-0.4);
      qp.u_upper[k].setConstant(0.4);
    }
  }
  qp.initial_state_fixed = o.initial_state_fixed;
  qp.initial_state = random_matrix(d.nx, 1) * 0.5;
  return qp;
}

struct InputRateQpOptions {
  bool bounds = true;        ///< |u_prev| <= 0.3 on nodes 1..N, tight enough to be active.
  bool cross_terms = false;  ///< A random S and a full Q instead of S = 0 and a diagonal Q.
};

/// The shape of the RTI's NMPC QP (InputRateDynamics), random: z = (x, u_prev) with nx = 7 + 3,
/// du the input, A = [[Ax, Bx], [0, I]] and B = [[Bx], [I]], so that A's last three columns
/// are B's; Ax carries states 0, 1, 3, 4 over unchanged (unit columns, as the positions of the
/// vehicle model). N = 15, x_0 fixed.
inline OcpQp input_rate_qp(unsigned seed, const InputRateQpOptions& o = {}) {
  constexpr int ns = 7, nu = 3, nx = ns + nu, horizon = 15;
  std::mt19937 rng(seed);
  OcpQp qp(OcpQpDimensions{horizon, nx, nu});
  for (int k = 0; k <= horizon; ++k) {
    const Eigen::MatrixXd l = uniform_matrix(rng, nx + nu, nx + nu) * 0.5;
    const Eigen::MatrixXd h =
        l * l.transpose() + 0.05 * Eigen::MatrixXd::Identity(nx + nu, nx + nu);
    if (o.cross_terms) {
      qp.Q[k] = h.topLeftCorner(nx, nx);
    } else {
      qp.Q[k] = h.diagonal().head(nx).asDiagonal();
      qp.Q[k](2, 2) = 0.0;  // Unweighted states, as the paper's yaw angles.
      qp.Q[k](5, 5) = 0.0;
    }
    qp.q[k] = uniform_matrix(rng, nx, 1) * 0.5;
    if (k > 0 && o.bounds) {
      qp.x_lower[k].tail(nu).setConstant(-0.3);
      qp.x_upper[k].tail(nu).setConstant(0.3);
    }
    if (k == horizon) break;
    qp.S[k] =
        o.cross_terms ? Eigen::MatrixXd(h.bottomLeftCorner(nu, nx)) : Eigen::MatrixXd::Zero(nu, nx);
    qp.R[k] = o.cross_terms ? Eigen::MatrixXd(h.bottomRightCorner(nu, nu))
                            : Eigen::MatrixXd(Eigen::MatrixXd::Identity(nu, nu));
    qp.r[k] = uniform_matrix(rng, nu, 1) * 0.5;
    Eigen::MatrixXd ax = Eigen::MatrixXd::Identity(ns, ns) + 0.15 * uniform_matrix(rng, ns, ns);
    for (const int j : {0, 1, 3, 4}) ax.col(j) = Eigen::VectorXd::Unit(ns, j);
    const Eigen::MatrixXd bx = uniform_matrix(rng, ns, nu);
    qp.A[k].setZero();
    qp.A[k].topLeftCorner(ns, ns) = ax;
    qp.A[k].topRightCorner(ns, nu) = bx;
    qp.A[k].bottomRightCorner(nu, nu).setIdentity();
    qp.B[k].topRows(ns) = bx;
    qp.B[k].bottomRows(nu).setIdentity();
    qp.b[k] = uniform_matrix(rng, nx, 1) * 0.1;
  }
  qp.initial_state_fixed = true;
  qp.initial_state = uniform_matrix(rng, nx, 1) * 0.5;
  qp.initial_state.tail(nu) *= 0.5;  // Within the bounds, as the applied input is.
  return qp;
}

/// One RK4 step of eq. (1) over `dt_s`, in any scalar (AutoDiff for the Jacobians).
template <class Scalar>
model::State<Scalar> rk4_step(const model::State<Scalar>& x, const model::Input<Scalar>& u,
                              const model::Parameters<Scalar>& p, const model::VehicleConstants& c,
                              double dt_s) {
  const auto k1 = model::derivative<Scalar>(x, u, p, c);
  const model::State<Scalar> x2 = x + (0.5 * dt_s) * k1;
  const auto k2 = model::derivative<Scalar>(x2, u, p, c);
  const model::State<Scalar> x3 = x + (0.5 * dt_s) * k2;
  const auto k3 = model::derivative<Scalar>(x3, u, p, c);
  const model::State<Scalar> x4 = x + dt_s * k3;
  const auto k4 = model::derivative<Scalar>(x4, u, p, c);
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// The NMPC's Gauss-Newton QP in deviations from a straight run at 0.8 m/s (hydrostat at 50 %):
/// nx = 10 (7 model states + 3 previous inputs, because the cost is on input changes), nu = 3,
/// N = 15 at 0.2 s (the paper's 3 s horizon), Q = diag(2,2,0,4,4,0,0), 7 I on the input change,
/// terminal 10 Q, bounds +-35 deg, +-25 deg, [0, 100] % shifted by the linearisation input.
/// The vehicle starts 3 m behind, 0.8 m beside and 0.15 rad off the reference, so the steering
/// angles are driven into their bounds.
inline OcpQp nmpc_shaped_qp(int horizon = 15) {
  constexpr int nx = 10, nu = 3, ns = model::kStateSize;
  constexpr double dt_s = 0.2;
  const model::VehicleConstants constants{};
  const model::ParameterVector p = model::full_traction(0.0);
  model::StateVector x_lin = model::StateVector::Zero();
  x_lin(model::state::v) = 0.8;
  x_lin(model::state::xi) = -(constants.hitch_offset_m + constants.trailer_length_m);
  model::InputVector u_lin(0.0, 0.0, 0.8 / constants.hydrostat_gain_mps_per_pct);

  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, ns + nu, 1>>;
  model::State<Ad> xa;
  model::Input<Ad> ua;
  for (int i = 0; i < ns; ++i) xa(i) = Ad(x_lin(i), ns + nu, i);
  for (int i = 0; i < nu; ++i) ua(i) = Ad(u_lin(i), ns + nu, ns + i);
  const model::Parameters<Ad> pa = p.cast<Ad>();
  const model::State<Ad> next = rk4_step<Ad>(xa, ua, pa, constants, dt_s);
  Eigen::Matrix<double, ns, ns + nu> jac;
  for (int i = 0; i < ns; ++i) jac.row(i) = next(i).derivatives().transpose();

  OcpQp qp(OcpQpDimensions{horizon, nx, nu});
  Eigen::VectorXd q_states(ns);
  q_states << 2, 2, 0, 4, 4, 0, 0;
  const double r_rate = 7.0;
  const double deg = M_PI / 180.0;
  for (int k = 0; k <= horizon; ++k) {
    const double terminal = (k == horizon) ? 10.0 : 1.0;
    qp.Q[k].setZero();
    qp.Q[k].topLeftCorner(ns, ns) = (terminal * q_states).asDiagonal();
    if (k == horizon) break;
    qp.Q[k].bottomRightCorner(nu, nu) = r_rate * Eigen::MatrixXd::Identity(nu, nu);
    qp.S[k].setZero();
    qp.S[k].rightCols(nu) = -r_rate * Eigen::MatrixXd::Identity(nu, nu);
    qp.R[k] = r_rate * Eigen::MatrixXd::Identity(nu, nu);
    qp.A[k].setZero();
    qp.A[k].topLeftCorner(ns, ns) = jac.leftCols(ns);
    qp.B[k].setZero();
    qp.B[k].topRows(ns) = jac.rightCols(nu);
    qp.B[k].bottomRows(nu) = Eigen::MatrixXd::Identity(nu, nu);  // Previous input <- u_k.
    qp.u_lower[k] << -35 * deg - u_lin(0), -25 * deg - u_lin(1), 0.0 - u_lin(2);
    qp.u_upper[k] << 35 * deg - u_lin(0), 25 * deg - u_lin(1), 100.0 - u_lin(2);
  }
  qp.initial_state.setZero();
  qp.initial_state(model::state::xt) = -3.0;
  qp.initial_state(model::state::yt) = 0.8;
  qp.initial_state(model::state::psit) = 0.15;
  qp.initial_state(model::state::xi) = -3.0;
  qp.initial_state(model::state::yi) = 0.8;
  qp.initial_state(model::state::psii) = 0.15;
  qp.initial_state_fixed = true;
  return qp;
}

/// Largest |a - b| over the states and inputs of two solutions.
inline double max_primal_difference(const OcpQpSolution& a, const OcpQpSolution& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k)
    worst = std::max(worst, (a.x[k] - b.x[k]).cwiseAbs().maxCoeff());
  for (std::size_t k = 0; k < a.u.size(); ++k) {
    if (a.u[k].size() > 0) worst = std::max(worst, (a.u[k] - b.u[k]).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace furrow::ocp::testing
