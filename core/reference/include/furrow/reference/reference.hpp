#pragma once
// A time-based reference trajectory for tractor and trailer (paper Sec. V).

#include <cstdint>
#include <string_view>

#include "furrow/model/vehicle_layout.hpp"

namespace furrow::reference {

enum class Segment : std::uint8_t { straight = 0, curve = 1 };

inline constexpr std::string_view segment_name(Segment s) {
  return s == Segment::straight ? "straight" : "curve";
}

/// The reference at one instant. `state` uses the model's state layout
/// (x^t, y^t, psi^t, x^i, y^i, psi^i, v), so controllers compare it with estimates directly.
struct ReferencePoint {
  double time_s = 0.0;
  model::StateVector state = model::StateVector::Zero();
  Segment segment = Segment::straight;
};

/// Sampling must be cheap, allocation-free and defined for every time: before the start it
/// returns the first point, after the end the last point (with zero speed).
class Reference {
 public:
  virtual ~Reference() = default;
  virtual ReferencePoint at(double time_s) const noexcept = 0;
  /// Time of the last point, s.
  virtual double duration_s() const noexcept = 0;
};

}  // namespace furrow::reference
