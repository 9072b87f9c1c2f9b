#pragma once
// Explicit Runge-Kutta 4 over one shooting interval with forward sensitivities from Eigen's
// AutoDiff: the whole interval (all steps) is evaluated once in AutoDiff scalars seeded with
// the identity on (x, u[, p]), so A, B (and P) are exact derivatives of the discrete map the
// solver actually uses, with no hand-written Jacobian.
//
// A Model is a copyable functor with compile-time sizes and a scalar-templated right-hand side:
//   struct Model {
//     static constexpr int kStateSize = ..., kInputSize = ..., kParameterSize = ...;
//     template <class Scalar>
//     Eigen::Matrix<Scalar, kStateSize, 1> operator()(const Eigen::Matrix<Scalar, kStateSize, 1>&
//     x,
//         const Eigen::Matrix<Scalar, kInputSize, 1>& u,
//         const Eigen::Matrix<Scalar, kParameterSize, 1>& p) const;   // xdot
//   };
// The input and parameters are held constant over the interval (zero-order hold).
//
// Optionally the Model declares the states its right-hand side reads:
//     static constexpr std::array<bool, kStateSize> kStateEntersRhs = {...};
// A state marked false (e.g. a position under translation invariance) enters no stage, so
// x_next = x + h sum b_i k_i depends on it only through x itself: its column of A is the unit
// vector and it is not seeded. Fewer AutoDiff directions give the same A, B, P.

#include <array>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/AutoDiff>

#include "furrow/ocp/discrete_dynamics.hpp"

namespace furrow::ocp {

enum class ParameterSensitivity : bool { skip = false, compute = true };

namespace rk4_detail {
template <class Model>
constexpr std::array<bool, Model::kStateSize> states_entering_rhs() noexcept {
  std::array<bool, Model::kStateSize> entering{};
  if constexpr (requires { Model::kStateEntersRhs; }) {
    entering = Model::kStateEntersRhs;
  } else {
    entering.fill(true);
  }
  return entering;
}
template <class Model>
constexpr std::array<int, Model::kStateSize> state_directions() noexcept {
  std::array<int, Model::kStateSize> direction{};
  int seeded = 0;
  for (int i = 0; i < Model::kStateSize; ++i) {
    direction[i] = states_entering_rhs<Model>()[i] ? seeded++ : -1;
  }
  return direction;
}
template <class Model>
constexpr int seeded_states() noexcept {
  int seeded = 0;
  for (bool entering : states_entering_rhs<Model>()) seeded += entering ? 1 : 0;
  return seeded;
}
}  // namespace rk4_detail

template <class Model>
class Rk4Integrator final : public DiscreteDynamics {
 public:
  static constexpr int kNx = Model::kStateSize;
  static constexpr int kNu = Model::kInputSize;
  static constexpr int kNp = Model::kParameterSize;
  using StateVector = Eigen::Matrix<double, kNx, 1>;
  using InputVector = Eigen::Matrix<double, kNu, 1>;
  using ParameterVector = Eigen::Matrix<double, kNp, 1>;

  /// Throws std::invalid_argument for a non-positive interval or step count.
  Rk4Integrator(Model model, double interval_s, int steps_per_interval,
                ParameterSensitivity parameter_sensitivity = ParameterSensitivity::skip)
      : model_(std::move(model)),
        step_s_(interval_s / steps_per_interval),
        steps_(steps_per_interval),
        parameter_sensitivity_(parameter_sensitivity) {
    if (!(interval_s > 0.0)) {
      throw std::invalid_argument("Rk4Integrator: interval_s must be > 0, got " +
                                  std::to_string(interval_s));
    }
    if (steps_per_interval < 1) {
      throw std::invalid_argument("Rk4Integrator: steps_per_interval must be >= 1, got " +
                                  std::to_string(steps_per_interval));
    }
  }

  int state_size() const noexcept override { return kNx; }
  int input_size() const noexcept override { return kNu; }
  int parameter_size() const noexcept override { return kNp; }
  bool computes_parameter_sensitivity() const noexcept override {
    return parameter_sensitivity_ == ParameterSensitivity::compute;
  }
  double step_s() const noexcept { return step_s_; }
  int steps_per_interval() const noexcept { return steps_; }
  const Model& model() const noexcept { return model_; }

  void simulate(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u,
                const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::Ref<Eigen::VectorXd> x_next) noexcept override {
    const InputVector u_fixed = u;
    const ParameterVector p_fixed = p;
    StateVector state = x;
    for (int step = 0; step < steps_; ++step) {
      state = rk4_step<double>(state, u_fixed, p_fixed);
    }
    x_next = state;
  }

  void linearize(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::MatrixXd> B,
                 Eigen::Ref<Eigen::MatrixXd> P) noexcept override {
    if (parameter_sensitivity_ == ParameterSensitivity::compute) {
      linearize_seeded<kSeededStates + kNu + kNp>(x, u, p, x_next, A, B, &P);
    } else {
      linearize_seeded<kSeededStates + kNu>(x, u, p, x_next, A, B, nullptr);
    }
  }

 private:
  template <class Scalar>
  using State = Eigen::Matrix<Scalar, kNx, 1>;
  template <class Scalar>
  using Input = Eigen::Matrix<Scalar, kNu, 1>;
  template <class Scalar>
  using Parameters = Eigen::Matrix<Scalar, kNp, 1>;

  template <class Scalar>
  State<Scalar> rk4_step(const State<Scalar>& x, const Input<Scalar>& u,
                         const Parameters<Scalar>& p) const {
    const double h = step_s_;
    const State<Scalar> k1 = model_(x, u, p);
    const State<Scalar> k2 = model_(State<Scalar>(x + (0.5 * h) * k1), u, p);
    const State<Scalar> k3 = model_(State<Scalar>(x + (0.5 * h) * k2), u, p);
    const State<Scalar> k4 = model_(State<Scalar>(x + h * k3), u, p);
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

  /// AutoDiff direction of each state, -1 for one the right-hand side does not read.
  static constexpr std::array<int, kNx> kStateDirection = rk4_detail::state_directions<Model>();
  static constexpr int kSeededStates = rk4_detail::seeded_states<Model>();

  // Seeds directions in the order (seeded x, u, p); kDirections decides whether p is seeded.
  template <int kDirections>
  void linearize_seeded(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& p,
                        Eigen::Ref<Eigen::VectorXd> x_next, Eigen::Ref<Eigen::MatrixXd> A,
                        Eigen::Ref<Eigen::MatrixXd> B, Eigen::Ref<Eigen::MatrixXd>* P) const {
    using Derivatives = Eigen::Matrix<double, kDirections, 1>;
    using Dual = Eigen::AutoDiffScalar<Derivatives>;
    constexpr bool seed_parameters = kDirections == kSeededStates + kNu + kNp;

    State<Dual> state;
    Input<Dual> input;
    Parameters<Dual> parameters;
    for (int i = 0; i < kNx; ++i) {
      state(i) = kStateDirection[i] >= 0 ? Dual(x(i), kDirections, kStateDirection[i])
                                         : Dual(x(i), Derivatives::Zero());
    }
    for (int i = 0; i < kNu; ++i) input(i) = Dual(u(i), kDirections, kSeededStates + i);
    for (int i = 0; i < kNp; ++i) {
      parameters(i) = seed_parameters ? Dual(p(i), kDirections, kSeededStates + kNu + i)
                                      : Dual(p(i), Derivatives::Zero());
    }
    for (int step = 0; step < steps_; ++step) {
      state = rk4_step<Dual>(state, input, parameters);
    }
    for (int i = 0; i < kNx; ++i) {
      x_next(i) = state(i).value();
      const Derivatives& d = state(i).derivatives();
      for (int j = 0; j < kNx; ++j) {
        A(i, j) = kStateDirection[j] >= 0 ? d(kStateDirection[j]) : (i == j ? 1.0 : 0.0);
      }
      B.row(i) = d.template segment<kNu>(kSeededStates).transpose();
      if constexpr (seed_parameters) {
        P->row(i) = d.template segment<kNp>(kSeededStates + kNu).transpose();
      }
    }
  }

  Model model_;
  double step_s_;
  int steps_;
  ParameterSensitivity parameter_sensitivity_;
};

}  // namespace furrow::ocp
