#pragma once
// Per-run figures the operating-envelope sweep judges a strategy by (docs/outputs.md): tracking
// after the start transient, per segment; the share of ticks with a steering command at its
// stop; whether the vehicle left the track; and the estimation error of the traction parameters
// against the simulated truth. Fed once per tick by the control loop; constant-time and
// allocation-free.

#include <array>
#include <cstdint>
#include <limits>
#include <numbers>

#include "furrow/model/vehicle_layout.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/runtime/gnss_outage_metrics.hpp"
#include "furrow/runtime/run_metrics.hpp"

namespace furrow::runtime {

struct EnvelopeSettings {
  /// Ticks before this time are the start transient (`run.settle_s`).
  double settle_s = 20.0;
  /// An error above this after the start transient has left the track (`run.left_track_m`).
  double left_track_m = 1.0;
  /// The steering stops a command is judged against (`vehicle.*_steer_limit_rad`).
  double tractor_steer_limit_rad = 35.0 * std::numbers::pi / 180.0;
  double trailer_steer_limit_rad = 25.0 * std::numbers::pi / 180.0;
  /// Estimation counts as settled this long after the simulated traction last changed
  /// (`run.estimation_settle_s`).
  double estimation_settle_s = 10.0;
  /// GNSS outages and their recoveries are judged apart (gnss_outage_metrics.hpp).
  GnssOutageSettings gnss_outage{};
};

/// A command within this of its stop counts as at the stop: solvers land on a bound to within
/// their tolerance, not exactly (0.06 degrees).
inline constexpr double kSteerAtLimitToleranceRad = 1e-3;

/// What one tick contributes. Null pointers and NaN errors mark what the tick did not have.
struct EnvelopeTick {
  double time_s = 0.0;
  reference::Segment segment = reference::Segment::straight;
  double err_tractor_m = 0.0;
  double err_trailer_m = 0.0;
  bool gnss_valid = true;  ///< Whether the tick's measurement had a GNSS fix.
  /// The command of a tick on which estimation and control ran (null on the safe-stop tick).
  const model::InputVector* command = nullptr;
  const model::ParameterVector* estimated = nullptr;  ///< Null when the estimate is unusable.
  const model::ParameterVector* truth = nullptr;      ///< Null without simulated truth.
};

/// Counts of commanded ticks and of those at each steering stop.
struct SteeringAtLimit {
  std::uint64_t ticks = 0;
  std::uint64_t tractor = 0;
  std::uint64_t trailer = 0;
  double tractor_share() const noexcept;  ///< NaN without ticks.
  double trailer_share() const noexcept;
};

/// The traction parameters whose estimation error is measured, in this order.
inline constexpr std::array<int, 3> kEstimatedTraction = {model::param::mu, model::param::kappa,
                                                          model::param::eta};

class EnvelopeMetrics {
 public:
  explicit EnvelopeMetrics(EnvelopeSettings settings = {}) noexcept
      : settings_(settings), outages_(settings.gnss_outage) {}

  void observe(const EnvelopeTick& tick) noexcept;

  const EnvelopeSettings& settings() const noexcept { return settings_; }
  const GnssOutageMetrics& gnss_outages() const noexcept { return outages_; }
  /// After the start, outside GNSS outages and their recoveries (gnss_outages()).
  const TrackingError& tractor_after_start() const noexcept { return tractor_after_start_; }
  const TrackingError& trailer_after_start() const noexcept { return trailer_after_start_; }
  const SteeringAtLimit& steering() const noexcept { return steering_; }
  const SteeringAtLimit& steering_after_start() const noexcept { return steering_after_start_; }
  /// Left the track after the start, outside GNSS outages and their recoveries.
  bool left_track() const noexcept { return left_track_; }
  /// Time of the first tick that left the track; NaN when none did.
  double left_track_time_s() const noexcept { return left_track_time_s_; }
  /// |estimate - truth| of kEstimatedTraction[i], per reference segment.
  const TrackingError& estimation_error(std::size_t i) const noexcept { return estimation_[i]; }
  const TrackingError& estimation_error_after_start(std::size_t i) const noexcept {
    return estimation_after_start_[i];
  }
  /// The same after the start and at least estimation_settle_s after the last change of the
  /// true traction (the figure the estimation bounds are stated for).
  const TrackingError& estimation_error_settled(std::size_t i) const noexcept {
    return estimation_settled_[i];
  }

 private:
  void observe_steering(const model::InputVector& command, bool after_start) noexcept;
  void observe_estimation(const EnvelopeTick& tick, bool after_start) noexcept;

  EnvelopeSettings settings_;
  GnssOutageMetrics outages_;
  TrackingError tractor_after_start_, trailer_after_start_;
  SteeringAtLimit steering_, steering_after_start_;
  bool left_track_ = false;
  double left_track_time_s_ = std::numeric_limits<double>::quiet_NaN();
  std::array<TrackingError, kEstimatedTraction.size()> estimation_{}, estimation_after_start_{},
      estimation_settled_{};
  model::ParameterVector last_truth_ =
      model::ParameterVector::Constant(std::numeric_limits<double>::quiet_NaN());
  double truth_changed_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace furrow::runtime
