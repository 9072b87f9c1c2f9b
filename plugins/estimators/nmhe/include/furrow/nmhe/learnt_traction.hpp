#pragma once
// What the data taught one traction parameter while they excited it: an exponential mean of the
// window's estimates, each weighted by its excitation e in [0, 1], with the time constant
// `memory_s`. The NMHE holds a parameter whose excitation falls at this mean
// (docs/nmhe.md "Arrival cost"): the last window before the fall saw the fading data (a curve's
// exit, the zero-mean corrections of a straight), which carry the actuators' model error more
// than the parameter, and its value is the most biased one of the curve.

namespace furrow::nmhe {

class LearntTraction {
 public:
  /// period_s, memory_s > 0.
  LearntTraction(double period_s, double memory_s) noexcept;

  /// Forgets everything (a new start).
  void reset() noexcept;
  /// One period's window estimate `value` at excitation `excitation` (0: ignored). Not
  /// weighted by the window's variance: a window that pins a parameter at its bound reports
  /// almost none, and the variance at node N depends on how the QP was solved.
  void observe(double value, double excitation) noexcept;

  /// Whether any excited estimate has been seen since the reset.
  bool known() const noexcept { return information_ > 0.0; }
  /// The weighted mean (meaningful when known()).
  double value() const noexcept { return value_; }

 private:
  double decay_;  ///< exp(-period / memory) per observation.
  double information_ = 0.0;
  double value_ = 0.0;
};

}  // namespace furrow::nmhe
