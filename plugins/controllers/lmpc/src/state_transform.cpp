#include "furrow/lmpc/state_transform.hpp"

namespace furrow::lmpc {

model::StateVector from_linear_state(const LinearState& s, double mu) noexcept {
  model::StateVector x;
  x(model::state::xt) = s(z::xt);
  x(model::state::yt) = s(z::yt);
  x(model::state::psit) = std::atan2(s(z::vyt), s(z::vxt));
  x(model::state::xi) = s(z::xi);
  x(model::state::yi) = s(z::yi);
  x(model::state::psii) = std::atan2(s(z::vyi), s(z::vxi));
  x(model::state::v) = std::hypot(s(z::vxt), s(z::vyt)) / mu;
  return x;
}

}  // namespace furrow::lmpc
