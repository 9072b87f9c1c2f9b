#pragma once
// The vehicle's vocabulary: sizes and index names of state, input, parameter and output
// vectors (paper eqs. 2-5), shared by every estimator, controller and driver.

#include <Eigen/Core>

namespace furrow::model {

inline constexpr int kStateSize = 7;
inline constexpr int kInputSize = 3;
inline constexpr int kParameterSize = 4;
inline constexpr int kOutputSize = 9;

/// x = (x^t, y^t, psi^t, x^i, y^i, psi^i, v): positions in m, yaw in rad, wheel speed in m/s.
namespace state {
enum Index : int { xt = 0, yt, psit, xi, yi, psii, v };
}
/// u = (delta^t, delta^i, HP): steering angles in rad, hydrostat position in %.
namespace input {
enum Index : int { delta_t = 0, delta_i, hp };
}
/// p = (mu, kappa, eta, beta): traction coefficients in [0, 1], drawbar angle in rad.
namespace param {
enum Index : int { mu = 0, kappa, eta, beta };
}
/// y = (x^t, y^t, x^i, y^i, v, delta^t, delta^i, HP, beta).
namespace output {
enum Index : int { xt = 0, yt, xi, yi, v, delta_t, delta_i, hp, beta };
}

template <class Scalar>
using State = Eigen::Matrix<Scalar, kStateSize, 1>;
template <class Scalar>
using Input = Eigen::Matrix<Scalar, kInputSize, 1>;
template <class Scalar>
using Parameters = Eigen::Matrix<Scalar, kParameterSize, 1>;
template <class Scalar>
using Output = Eigen::Matrix<Scalar, kOutputSize, 1>;

using StateVector = State<double>;
using InputVector = Input<double>;
using ParameterVector = Parameters<double>;
using OutputVector = Output<double>;

/// Column-name stems, in index order; used by logs and docs.
inline constexpr const char* kStateNames[kStateSize] = {"xt", "yt",   "psit", "xi",
                                                        "yi", "psii", "v"};
inline constexpr const char* kInputNames[kInputSize] = {"delta_t", "delta_i", "hp"};
inline constexpr const char* kParameterNames[kParameterSize] = {"mu", "kappa", "eta", "beta"};
inline constexpr const char* kOutputNames[kOutputSize] = {"xt",      "yt",      "xi", "yi",  "v",
                                                          "delta_t", "delta_i", "hp", "beta"};

}  // namespace furrow::model
