#pragma once
// The paper's adaptive kinematic model (furrow::model::derivative, eq. 1) in the Model shape
// that Rk4Integrator takes, so that NMPC and NMHE integrate the very same right-hand side.

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"

namespace furrow::ocp {

struct VehicleKinematics {
  static constexpr int kStateSize = model::kStateSize;
  static constexpr int kInputSize = model::kInputSize;
  static constexpr int kParameterSize = model::kParameterSize;

  model::VehicleConstants constants{};

  template <class Scalar>
  model::State<Scalar> operator()(const model::State<Scalar>& x, const model::Input<Scalar>& u,
                                  const model::Parameters<Scalar>& p) const {
    return model::derivative<Scalar>(x, u, p, constants);
  }
};

}  // namespace furrow::ocp
