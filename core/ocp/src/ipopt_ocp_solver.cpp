#include "furrow/ocp/ipopt_ocp_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <stdexcept>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt reads bounds beyond +-1e19 as absent (nlp_lower/upper_bound_inf).
constexpr double kIpoptInfinity = 1e20;

double finite_bound(double bound) {
  return std::clamp(bound, -kIpoptInfinity, kIpoptInfinity);
}

/// The multiple-shooting NLP in Ipopt's terms. Variables are ordered x_0, u_0, x_1, u_1, ...,
/// x_{N-1}, u_{N-1}, x_N; constraint block k is F(x_k, u_k, p) - x_{k+1}.
class ShootingNlp final : public Ipopt::TNLP {
 public:
  ShootingNlp(ShootingOcp& ocp, const Eigen::VectorXd* x_hat, ShootingTrajectory& trajectory)
      : ocp_(ocp),
        x_hat_(x_hat),
        trajectory_(trajectory),
        n_(ocp.horizon()),
        nx_(ocp.state_size()),
        nu_(ocp.input_size()),
        work_(ocp.horizon(), ocp.state_size(), ocp.input_size()),
        next_state_(Eigen::VectorXd::Zero(nx_)),
        A_(Eigen::MatrixXd::Zero(nx_, nx_)),
        B_(Eigen::MatrixXd::Zero(nx_, nu_)),
        P_(Eigen::MatrixXd::Zero(nx_, ocp.parameter_size())),
        stage_residual_(Eigen::VectorXd::Zero(ocp.stage_cost().residual_size())),
        terminal_residual_(Eigen::VectorXd::Zero(ocp.terminal_cost().residual_size())) {}

  bool solution_received() const { return solution_received_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = variable_count();
    m = n_ * nx_;
    nnz_jac_g = n_ * (nx_ * nx_ + nx_ * nu_ + nx_);
    nnz_h_lag = 0;
    index_style = TNLP::C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (int k = 0; k <= n_; ++k) {
      for (int i = 0; i < nx_; ++i) {
        const bool pinned = k == 0 && x_hat_ != nullptr;
        x_l[x_offset(k) + i] = pinned ? (*x_hat_)(i) : finite_bound(ocp_.x_lower[k](i));
        x_u[x_offset(k) + i] = pinned ? (*x_hat_)(i) : finite_bound(ocp_.x_upper[k](i));
      }
      if (k == n_) break;
      for (int i = 0; i < nu_; ++i) {
        x_l[u_offset(k) + i] = finite_bound(ocp_.u_lower[k](i));
        x_u[u_offset(k) + i] = finite_bound(ocp_.u_upper[k](i));
      }
    }
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (int k = 0; k <= n_; ++k) {
      Eigen::Map<Eigen::VectorXd>(x + x_offset(k), nx_) = trajectory_.x[k];
      if (k < n_) Eigen::Map<Eigen::VectorXd>(x + u_offset(k), nu_) = trajectory_.u[k];
    }
    if (x_hat_ != nullptr) Eigen::Map<Eigen::VectorXd>(x, nx_) = *x_hat_;
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    unpack(x);
    obj_value = ocp_.objective(work_);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    unpack(x);
    Eigen::Map<Eigen::VectorXd> gradient(grad_f, n);
    const LeastSquaresCost& stage = ocp_.stage_cost();
    const LeastSquaresCost& terminal = ocp_.terminal_cost();
    for (int k = 0; k < n_; ++k) {
      stage.residual(work_.x[k], work_.u[k], ocp_.stage_reference[k], stage_residual_);
      const Eigen::VectorXd weighted = 2.0 * stage.weight() * stage_residual_;
      gradient.segment(x_offset(k), nx_) = stage.state_map().transpose() * weighted;
      gradient.segment(u_offset(k), nu_) = stage.input_map().transpose() * weighted;
    }
    terminal.residual(work_.x[n_], Eigen::VectorXd(), ocp_.terminal_reference, terminal_residual_);
    gradient.segment(x_offset(n_), nx_) =
        terminal.state_map().transpose() * (2.0 * terminal.weight() * terminal_residual_);
    if (ocp_.initial_state() == InitialState::free_with_arrival_cost) {
      gradient.segment(0, nx_) += 2.0 * ocp_.arrival_weight * (work_.x[0] - ocp_.arrival_state);
    }
    return gradient.allFinite();
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    unpack(x);
    Eigen::Map<Eigen::VectorXd> gaps(g, m);
    for (int k = 0; k < n_; ++k) {
      ocp_.dynamics().simulate(work_.x[k], work_.u[k], ocp_.parameters, next_state_);
      gaps.segment(k * nx_, nx_) = next_state_ - work_.x[k + 1];
    }
    return gaps.allFinite();
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    int entry = 0;
    if (values == nullptr) {
      for (int k = 0; k < n_; ++k) {
        for (int r = 0; r < nx_; ++r) {
          for (int c = 0; c < nx_; ++c, ++entry)
            set_entry(i_row, j_col, entry, k, r, x_offset(k) + c);
          for (int c = 0; c < nu_; ++c, ++entry)
            set_entry(i_row, j_col, entry, k, r, u_offset(k) + c);
          set_entry(i_row, j_col, entry++, k, r, x_offset(k + 1) + r);
        }
      }
      return true;
    }
    unpack(x);
    for (int k = 0; k < n_; ++k) {
      ocp_.dynamics().linearize(work_.x[k], work_.u[k], ocp_.parameters, next_state_, A_, B_, P_);
      for (int r = 0; r < nx_; ++r) {
        for (int c = 0; c < nx_; ++c) values[entry++] = A_(r, c);
        for (int c = 0; c < nu_; ++c) values[entry++] = B_(r, c);
        values[entry++] = -1.0;
      }
    }
    return std::all_of(values, values + entry, [](double v) { return std::isfinite(v); });
  }

  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (status != Ipopt::SUCCESS && status != Ipopt::STOP_AT_ACCEPTABLE_POINT &&
        status != Ipopt::MAXITER_EXCEEDED) {
      return;
    }
    unpack(x);
    if (!work_.all_finite()) return;
    for (int k = 0; k <= n_; ++k) trajectory_.x[k] = work_.x[k];
    for (int k = 0; k < n_; ++k) trajectory_.u[k] = work_.u[k];
    solution_received_ = true;
  }

 private:
  int variable_count() const { return (n_ + 1) * nx_ + n_ * nu_; }
  int x_offset(int k) const { return k * (nx_ + nu_); }
  int u_offset(int k) const { return k * (nx_ + nu_) + nx_; }

  void set_entry(Index* i_row, Index* j_col, int entry, int k, int r, int column) const {
    i_row[entry] = k * nx_ + r;
    j_col[entry] = column;
  }

  void unpack(const Number* x) {
    for (int k = 0; k <= n_; ++k) {
      work_.x[k] = Eigen::Map<const Eigen::VectorXd>(x + x_offset(k), nx_);
      if (k < n_) work_.u[k] = Eigen::Map<const Eigen::VectorXd>(x + u_offset(k), nu_);
    }
  }

  ShootingOcp& ocp_;
  const Eigen::VectorXd* x_hat_;
  ShootingTrajectory& trajectory_;
  int n_;
  int nx_;
  int nu_;
  ShootingTrajectory work_;
  Eigen::VectorXd next_state_;
  Eigen::MatrixXd A_;
  Eigen::MatrixXd B_;
  Eigen::MatrixXd P_;
  Eigen::VectorXd stage_residual_;
  Eigen::VectorXd terminal_residual_;
  bool solution_received_ = false;
};

OcpTermination termination_from(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return OcpTermination::converged;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return OcpTermination::max_iterations;
    case Ipopt::Infeasible_Problem_Detected:
      return OcpTermination::infeasible;
    case Ipopt::Invalid_Number_Detected:
      return OcpTermination::non_finite;
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return OcpTermination::invalid_input;
    default:
      return OcpTermination::numerical_error;
  }
}

std::string_view message_of(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "ipopt: optimal solution found";
    case Ipopt::Solved_To_Acceptable_Level:
      return "ipopt: solved to acceptable level";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "ipopt: maximum number of iterations exceeded";
    case Ipopt::Infeasible_Problem_Detected:
      return "ipopt: converged to a point of local infeasibility";
    case Ipopt::Invalid_Number_Detected:
      return "ipopt: invalid number in a function or derivative";
    case Ipopt::Restoration_Failed:
      return "ipopt: restoration phase failed";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "ipopt: search direction too small";
    default:
      return "ipopt: solve failed";
  }
}

}  // namespace

struct IpoptOcpSolver::Impl {
  ShootingOcp& ocp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> application;
  Eigen::VectorXd x_hat;
};

IpoptOcpSolver::IpoptOcpSolver(ShootingOcp& ocp, const IpoptOptions& options) {
  if (options.max_iterations < 1) {
    throw std::invalid_argument("IpoptOcpSolver: max_iterations must be >= 1");
  }
  if (!(options.tolerance > 0.0)) {
    throw std::invalid_argument("IpoptOcpSolver: tolerance must be > 0");
  }
  if (options.lbfgs_memory < 1) {
    throw std::invalid_argument("IpoptOcpSolver: lbfgs_memory must be >= 1");
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> application = IpoptApplicationFactory();
  application->Options()->SetIntegerValue("print_level", 0);
  application->Options()->SetStringValue("sb", "yes");
  application->Options()->SetIntegerValue("max_iter", options.max_iterations);
  application->Options()->SetNumericValue("tol", options.tolerance);
  application->Options()->SetStringValue("hessian_approximation", "limited-memory");
  application->Options()->SetIntegerValue("limited_memory_max_history", options.lbfgs_memory);
  application->Options()->SetStringValue("mu_strategy", "adaptive");
  if (application->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("IpoptOcpSolver: Ipopt failed to initialise");
  }
  impl_ = std::make_unique<Impl>(Impl{ocp, application, Eigen::VectorXd::Zero(ocp.state_size())});
}

IpoptOcpSolver::~IpoptOcpSolver() = default;

OcpSolveResult IpoptOcpSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& x_hat,
                                     ShootingTrajectory& trajectory) noexcept {
  return run(&x_hat, trajectory);
}

OcpSolveResult IpoptOcpSolver::solve(ShootingTrajectory& trajectory) noexcept {
  return run(nullptr, trajectory);
}

OcpSolveResult IpoptOcpSolver::run(const Eigen::Ref<const Eigen::VectorXd>* x_hat,
                                   ShootingTrajectory& trajectory) noexcept {
  const auto start = std::chrono::steady_clock::now();
  OcpSolveResult result;
  ShootingOcp& ocp = impl_->ocp;
  const bool fixed = ocp.initial_state() == InitialState::fixed;
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (fixed != (x_hat != nullptr) || trajectory.horizon() != ocp.horizon() ||
      trajectory.x.size() != static_cast<std::size_t>(ocp.horizon() + 1) ||
      (x_hat != nullptr && x_hat->size() != ocp.state_size()) || !ocp.sizes_intact()) {
    result.message = "ipopt: sizes or initial-state mode do not match the problem";
    result.time_s = elapsed();
    return result;
  }
  if (!ocp.bounds_consistent()) {
    result.termination = OcpTermination::infeasible;
    result.message = "a lower bound exceeds its upper bound";
    result.time_s = elapsed();
    return result;
  }
  try {
    if (x_hat != nullptr) impl_->x_hat = *x_hat;
    Ipopt::SmartPtr<ShootingNlp> nlp =
        new ShootingNlp(ocp, x_hat != nullptr ? &impl_->x_hat : nullptr, trajectory);
    const Ipopt::ApplicationReturnStatus status =
        impl_->application->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    result.termination = termination_from(status);
    result.message = message_of(status);
    Ipopt::SmartPtr<Ipopt::SolveStatistics> statistics = impl_->application->Statistics();
    if (Ipopt::IsValid(statistics)) {
      result.iterations = statistics->IterationCount();
      Number dual_infeasibility = 0.0;
      Number constraint_violation = 0.0;
      Number complementarity = 0.0;
      Number kkt_error = 0.0;
      statistics->Infeasibilities(dual_infeasibility, constraint_violation, complementarity,
                                  kkt_error);
      result.kkt_residual = std::max({dual_infeasibility, constraint_violation, complementarity});
    }
    result.usable =
        nlp->solution_received() && (result.termination == OcpTermination::converged ||
                                     result.termination == OcpTermination::max_iterations);
    if (result.usable) result.cost = ocp.objective(trajectory);
  } catch (const std::exception&) {
    result.termination = OcpTermination::numerical_error;
    result.message = "ipopt: an exception escaped the solve";
    result.usable = false;
  } catch (...) {
    result.termination = OcpTermination::numerical_error;
    result.message = "ipopt: an exception escaped the solve";
    result.usable = false;
  }
  result.time_s = elapsed();
  return result;
}

}  // namespace furrow::ocp
