#pragma once
// The paper's adaptive kinematic model (furrow::model::derivative, eq. 1) in the Model shape
// that Rk4Integrator takes, so that NMPC and NMHE integrate the very same right-hand side.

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
};

struct VehicleKinematics {
  static constexpr int kStateSize = model::kStateSize;
  static constexpr int kInputSize = model::kInputSize;
  static constexpr int kParameterSize = model::kParameterSize;

  model::VehicleConstants constants{};
  ArticulationSource articulation = ArticulationSource::parameter;

  template <class Scalar>
  model::State<Scalar> operator()(const model::State<Scalar>& x, const model::Input<Scalar>& u,
                                  const model::Parameters<Scalar>& p) const {
    if (articulation == ArticulationSource::parameter) {
      return model::derivative<Scalar>(x, u, p, constants);
    }
    model::Parameters<Scalar> consistent = p;
    consistent(model::param::beta) =
        x(model::state::psit) - x(model::state::psii) - u(model::input::delta_i);
    return model::derivative<Scalar>(x, u, consistent, constants);
  }
};

}  // namespace furrow::ocp
