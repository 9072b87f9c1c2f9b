#pragma once
// A path-following controller for the tractor-trailer, written as a Furrow controller plugin.
//
//   tractor steering  pure pursuit: steer along the arc through a look-ahead point on the
//                     reference path, geometric look-ahead distance.
//   trailer steering  proportional on the trailer's cross-track error.
//   hydrostat         feedforward v_ref / (mu K) plus a PI on the along-track lag, because a
//                     time-based reference runs away from a vehicle that falls behind.
// Every output is clamped to the actuator bounds of the paper's NMPC (eq. 9).

#include <numbers>

#include "furrow/runtime/parameter_binding.hpp"
#include "furrow/runtime/plugin.hpp"
#include "reference_path.hpp"

namespace pure_pursuit {

/// Actuator bounds (paper eq. 9).
inline constexpr double kMaxTractorSteerRad = 35.0 * std::numbers::pi / 180.0;
inline constexpr double kMaxTrailerSteerRad = 25.0 * std::numbers::pi / 180.0;
inline constexpr double kMinHydrostatPct = 0.0;
inline constexpr double kMaxHydrostatPct = 100.0;

/// Where the trailer law takes the trailer's position from.
enum class TrailerPosition {
  hitch_geometry,  ///< From the tractor's pose, beta and the last trailer command.
  estimate,        ///< The estimator's (x^i, y^i).
};

/// Tuning, as validated by the schema.
struct PurePursuitSettings {
  double lookahead_min_m = 1.5;
  double lookahead_time_s = 1.0;
  double trailer_cross_track_gain_rad_per_m = 1.0;
  TrailerPosition trailer_position = TrailerPosition::hitch_geometry;
  double along_track_kp_per_s = 0.5;
  double along_track_ki_per_s2 = 0.02;
  double speed_correction_max_mps = 0.5;
  double search_window_s = 5.0;
  double search_step_s = 0.05;
  bool use_traction_estimates = true;
};

class PurePursuitController final : public furrow::runtime::Controller {
 public:
  /// Each parameter declared once, bound to its member of PurePursuitSettings (the defaults).
  static const furrow::runtime::ParameterBinding<PurePursuitSettings>& binding();
  /// The parameters `furrow describe pure_pursuit` lists and `furrow check` validates.
  static furrow::runtime::ParameterSchema schema();

  furrow::runtime::Status configure(const furrow::runtime::ParameterSet& parameters,
                                    const furrow::runtime::PluginContext& context) override;
  furrow::runtime::Status activate() override;

  furrow::runtime::TickStatus feedback(const furrow::runtime::ControlRequest& request,
                                       furrow::runtime::Command& command) noexcept override;

  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

 private:
  /// Steering held, hydrostat to zero: what we write whenever the tick cannot be trusted.
  void write_hold(const furrow::runtime::ControlRequest& request,
                  furrow::runtime::Command& command) const noexcept;

  PurePursuitSettings settings_{};
  furrow::model::VehicleConstants vehicle_{};
  double period_s_ = 0.2;
  const furrow::reference::Reference* context_reference_ = nullptr;
  ReferencePath tractor_path_{kTractor, 5.0, 0.05};
  ReferencePath trailer_path_{kTrailer, 5.0, 0.05};

  // Tick state: the PI's integral and the last errors (for diagnostics).
  double along_track_integral_m_s_ = 0.0;
  double tractor_cross_track_m_ = 0.0;
  double trailer_cross_track_m_ = 0.0;
  double along_track_lag_m_ = 0.0;
  double lookahead_m_ = 0.0;
};

}  // namespace pure_pursuit
