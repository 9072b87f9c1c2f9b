#include <cmath>

#include "tick_record.hpp"

namespace furrow::runtime {

BodyErrors body_errors(bool from_truth, const TruthSample* truth, const TickRecord& tick,
                       const Measurement& measurement,
                       const reference::ReferencePoint& ref) noexcept {
  namespace s = model::state;
  namespace o = model::output;
  BodyErrors errors;
  if (from_truth && truth != nullptr) {
    errors.tractor_m =
        std::hypot(truth->state(s::xt) - ref.state(s::xt), truth->state(s::yt) - ref.state(s::yt));
    errors.trailer_m =
        std::hypot(truth->state(s::xi) - ref.state(s::xi), truth->state(s::yi) - ref.state(s::yi));
  } else if (!from_truth && tick.read_status.usable() && measurement.gnss_valid()) {
    const auto& y = measurement.values;
    errors.tractor_m = std::hypot(y(o::xt) - ref.state(s::xt), y(o::yt) - ref.state(s::yt));
    errors.trailer_m = std::hypot(y(o::xi) - ref.state(s::xi), y(o::yi) - ref.state(s::yi));
  }
  return errors;
}

}  // namespace furrow::runtime
