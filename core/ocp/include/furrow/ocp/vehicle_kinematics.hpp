#pragma once
// The paper's adaptive kinematic model (furrow::model::derivative, eq. 1) in the Model shape
// that Rk4Integrator takes, so that NMPC and NMHE integrate the very same right-hand side.

#include <array>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"

namespace furrow::ocp {

/// Where the prediction takes the hitch angle beta from.
enum class ArticulationSource {
  /// p(beta), held over the horizon as the paper's eq. (1) does.
  parameter,
  /// beta = psi^t - psi^i - delta^i at every instant (the angle convention of docs/model.md), so
  /// the prediction knows that a towed trailer's hitch angle follows its steering.
  state,
  /// The state's trailer-yaw slot holds the yaw of the link at the hitch, psi^L = psi^i +
  /// delta^i = psi^t - beta (the trailer body in the forward layout, the drawbar otherwise);
  /// beta = psi^t - psi^L and the trailer wheel heads along psi^L - delta^i. Eq. (1)'s trailer yaw
  /// rate, derived for a held delta^i, is the link's; a step of delta^i turns the wheel at once
  /// instead of leaving it on its old heading (docs/nmhe.md, "The hitch link's yaw").
  link_yaw,
};

struct VehicleKinematics {
  static constexpr int kStateSize = model::kStateSize;
  static constexpr int kInputSize = model::kInputSize;
  static constexpr int kParameterSize = model::kParameterSize;
  /// Eq. (1) reads the yaws and the speed, never the positions (translation invariance), in
  /// every articulation source: Rk4Integrator seeds no AutoDiff direction for them.
  static constexpr std::array<bool, kStateSize> kStateEntersRhs = [] {
    std::array<bool, kStateSize> entering{};
    entering[model::state::psit] = true;
    entering[model::state::psii] = true;
    entering[model::state::v] = true;
    return entering;
  }();

  model::VehicleConstants constants{};
  ArticulationSource articulation = ArticulationSource::parameter;

  template <class Scalar>
  model::State<Scalar> operator()(const model::State<Scalar>& x, const model::Input<Scalar>& u,
                                  const model::Parameters<Scalar>& p) const {
    if (articulation == ArticulationSource::parameter) {
      return model::derivative<Scalar>(x, u, p, constants);
    }
    if (articulation == ArticulationSource::link_yaw) {
      model::State<Scalar> wheel = x;
      wheel(model::state::psii) = x(model::state::psii) - u(model::input::delta_i);
      model::Parameters<Scalar> hitch = p;
      hitch(model::param::beta) = x(model::state::psit) - x(model::state::psii);
      return model::derivative<Scalar>(wheel, u, hitch, constants);
    }
    model::Parameters<Scalar> consistent = p;
    consistent(model::param::beta) =
        x(model::state::psit) - x(model::state::psii) - u(model::input::delta_i);
    return model::derivative<Scalar>(x, u, consistent, constants);
  }
};

}  // namespace furrow::ocp
