#include "pure_pursuit_controller.hpp"

#include <algorithm>
#include <cmath>

#include "furrow/model/hitch_geometry.hpp"

namespace pure_pursuit {

namespace fr = furrow::runtime;
namespace fm = furrow::model;

namespace {

/// Traction coefficients below this make the model's inversions ill-conditioned; an
/// estimate that low means the vehicle is stuck and no steering law helps.
constexpr double kMinTraction = 0.2;

}  // namespace

const fr::ParameterBinding<PurePursuitSettings>& PurePursuitController::binding() {
  static const fr::ParameterBinding<PurePursuitSettings> bound = [] {
    using S = PurePursuitSettings;
    fr::ParameterBinding<S> b;
    b.real("lookahead_min_m", &S::lookahead_min_m, {0.3, 10.0}, "m",
           "Shortest look-ahead distance of the tractor's pure pursuit");
    b.real("lookahead_time_s", &S::lookahead_time_s, {0.0, 10.0}, "s",
           "Look-ahead distance per reference speed: max(lookahead_min_m, lookahead_time_s * "
           "v_ref)");
    b.real("trailer_cross_track_gain_rad_per_m", &S::trailer_cross_track_gain_rad_per_m, {0.0, 5.0},
           "rad/m", "Trailer steering per metre the trailer is left of its path");
    b.choice("trailer_position", &S::trailer_position,
             {{"hitch_geometry", TrailerPosition::hitch_geometry},
              {"estimate", TrailerPosition::estimate}},
             "Trailer position for its law: from tractor pose, beta and the last delta_i, or the "
             "estimator's x^i, y^i");
    b.real("along_track_kp_per_s", &S::along_track_kp_per_s, {0.0, 5.0}, "1/s",
           "Speed added per metre the tractor lags behind the reference");
    b.real("along_track_ki_per_s2", &S::along_track_ki_per_s2, {0.0, 1.0}, "1/s^2",
           "Speed added per metre-second of accumulated lag");
    b.real("speed_correction_max_mps", &S::speed_correction_max_mps, {0.0, 2.0}, "m/s",
           "Largest speed change the along-track PI may add to v_ref");
    b.real("search_window_s", &S::search_window_s, {0.5, 60.0}, "s",
           "How far before and after the current time to search the reference for the closest "
           "and look-ahead points");
    b.real("search_step_s", &S::search_step_s, {0.001, 1.0}, "s", "Sampling step of that search");
    b.boolean("use_traction_estimates", &S::use_traction_estimates,
              "Use mu, kappa, eta from an estimator that learns traction (else 1)");
    return b;
  }();
  return bound;
}

fr::ParameterSchema PurePursuitController::schema() {
  return binding().schema();
}

fr::Status PurePursuitController::configure(const fr::ParameterSet& parameters,
                                            const fr::PluginContext& context) {
  PurePursuitSettings s;
  if (fr::Status read = fr::issues_status("pure_pursuit", binding().read(parameters, s)); !read) {
    return read;
  }

  // Ranges are the schema's job; what is left are relations between values.
  if (s.search_step_s >= s.search_window_s) {
    return fr::Status::error("search_step_s (" + std::to_string(s.search_step_s) +
                             " s) must be smaller than search_window_s (" +
                             std::to_string(s.search_window_s) + " s)");
  }
  const fm::VehicleConstants& v = context.vehicle;
  if (!(v.tractor_wheelbase_m > 0.0 && v.trailer_length_m > 0.0 && v.hitch_offset_m >= 0.0 &&
        v.hydrostat_gain_mps_per_pct > 0.0)) {
    return fr::Status::error(
        "vehicle constants must be positive (tractor_wheelbase_m, trailer_length_m, "
        "hydrostat_gain_mps_per_pct) and hitch_offset_m non-negative");
  }
  if (!(context.period_s > 0.0)) {
    return fr::Status::error("control period must be positive, got " +
                             std::to_string(context.period_s) + " s");
  }

  settings_ = s;
  vehicle_ = v;
  period_s_ = context.period_s;
  context_reference_ = context.reference;
  tractor_path_ = ReferencePath(kTractor, s.search_window_s, s.search_step_s);
  trailer_path_ = ReferencePath(kTrailer, s.search_window_s, s.search_step_s);
  return fr::Status::ok();
}

fr::Status PurePursuitController::activate() {
  along_track_integral_m_s_ = 0.0;
  return fr::Status::ok();
}

void PurePursuitController::write_hold(const fr::ControlRequest& request,
                                       fr::Command& command) const noexcept {
  fm::InputVector held = fm::InputVector::Zero();
  if (request.previous_command != nullptr && request.previous_command->input.allFinite()) {
    held(fm::input::delta_t) = std::clamp(request.previous_command->input(fm::input::delta_t),
                                          -kMaxTractorSteerRad, kMaxTractorSteerRad);
    held(fm::input::delta_i) = std::clamp(request.previous_command->input(fm::input::delta_i),
                                          -kMaxTrailerSteerRad, kMaxTrailerSteerRad);
  }
  command.input = held;
  command.mode = fr::CommandMode::run;
}

fr::TickStatus PurePursuitController::feedback(const fr::ControlRequest& request,
                                               fr::Command& command) noexcept {
  const fr::Estimate* estimate = request.estimate;
  const furrow::reference::Reference* reference =
      request.reference != nullptr ? request.reference : context_reference_;
  if (estimate == nullptr || reference == nullptr) {
    write_hold(request, command);
    return fr::TickStatus::failed("pure_pursuit: no estimate or no reference");
  }
  if (!estimate->state.allFinite() || !estimate->parameters.allFinite() ||
      !std::isfinite(request.time_s)) {
    write_hold(request, command);
    return fr::TickStatus::failed("pure_pursuit: non-finite estimate");
  }

  const fm::StateVector& x = estimate->state;
  const fm::ParameterVector& p = estimate->parameters;
  const bool traction = settings_.use_traction_estimates && estimate->traction_estimated;
  const double mu = traction ? std::clamp(p(fm::param::mu), kMinTraction, 1.0) : 1.0;
  const double kappa = traction ? std::clamp(p(fm::param::kappa), kMinTraction, 1.0) : 1.0;
  const double eta = traction ? std::clamp(p(fm::param::eta), kMinTraction, 1.0) : 1.0;

  const Eigen::Vector2d tractor(x(fm::state::xt), x(fm::state::yt));
  // The joint angle last commanded; the actuator lags it by ~0.3 s, close enough for
  // a law whose error changes over metres.
  const bool previous_finite =
      request.previous_command != nullptr && request.previous_command->input.allFinite();
  const double previous_delta_i_rad =
      previous_finite ? std::clamp(request.previous_command->input(fm::input::delta_i),
                                   -kMaxTrailerSteerRad, kMaxTrailerSteerRad)
                      : 0.0;
  const Eigen::Vector2d trailer =
      settings_.trailer_position == TrailerPosition::estimate
          ? Eigen::Vector2d(x(fm::state::xi), x(fm::state::yi))
          : fm::trailer_wheel_m(x(fm::state::xt), x(fm::state::yt), x(fm::state::psit),
                                p(fm::param::beta), previous_delta_i_rad, vehicle_);
  const double tractor_yaw_rad = x(fm::state::psit);

  // --- Tractor: pure pursuit on a geometric look-ahead point. ---
  // The closest point is searched around the current reference time, so the follower stays
  // on the right lobe of a self-crossing path even when it lags or leads in time.
  const PathPoint tractor_closest = tractor_path_.closest(*reference, tractor, request.time_s);
  const furrow::reference::ReferencePoint now = reference->at(request.time_s);
  const double reference_speed_mps = now.state(fm::state::v);
  lookahead_m_ = std::max(settings_.lookahead_min_m,
                          settings_.lookahead_time_s * std::abs(reference_speed_mps));
  const Eigen::Vector2d goal =
      tractor_path_.lookahead(*reference, tractor, tractor_closest.time_s, lookahead_m_);
  // The goal in the tractor's frame (origin at the rear wheel, x forward, y left).
  const Eigen::Vector2d to_goal = goal - tractor;
  const double goal_left_m =
      -std::sin(tractor_yaw_rad) * to_goal.x() + std::cos(tractor_yaw_rad) * to_goal.y();
  const double goal_distance_sq = to_goal.squaredNorm();
  // Arc through the rear wheel, tangent to the heading, through the goal: kappa = 2 y / d^2.
  const double arc_curvature_per_m =
      goal_distance_sq > 1e-6 ? 2.0 * goal_left_m / goal_distance_sq : 0.0;
  // Eq. (1): yaw rate = mu v tan(kappa delta_t) / L^t = mu v * curvature.
  const double delta_t_rad =
      std::clamp(std::atan(vehicle_.tractor_wheelbase_m * arc_curvature_per_m) / kappa,
                 -kMaxTractorSteerRad, kMaxTractorSteerRad);

  // --- Trailer: proportional on its cross-track error. ---
  // With delta_i = psi^d - psi^i, a positive delta_i swings the drawbar left of the trailer;
  // once towed straight again, the trailer's heading matches the tractor's and its wheel runs
  // L^d sin(delta_i) to the right of the tractor's track. So a trailer left of its path
  // (positive cross-track) needs a positive delta_i. The figure-8 reference already moves the
  // trailer as a towed rigid body, so no feedforward: the law only removes deviations.
  // By default the trailer's position comes from the hitch geometry, not from the estimator's
  // trailer states: estimators built on eq. (1) predict the trailer's response to delta_i
  // unlike the physical hitch (eq. (1) has no joint-rate term; docs/sim.md), so their trailer
  // states drift while the trailer steers, and a law fed by them feeds that drift back.
  const PathPoint trailer_closest = trailer_path_.closest(*reference, trailer, request.time_s);
  trailer_cross_track_m_ = cross_track_m(trailer_closest, trailer);
  const double delta_i_rad =
      std::clamp(settings_.trailer_cross_track_gain_rad_per_m * trailer_cross_track_m_ / eta,
                 -kMaxTrailerSteerRad, kMaxTrailerSteerRad);

  // --- Speed: feedforward plus PI on the along-track lag. ---
  // The reference point moves on with time; a vehicle that fell behind must drive faster
  // than v_ref to catch up, one that is ahead slower.
  tractor_cross_track_m_ = cross_track_m(tractor_closest, tractor);
  along_track_lag_m_ = along_track_lag_m(tractor_path_.at(*reference, request.time_s), tractor);
  const double correction_limit_mps = settings_.speed_correction_max_mps;
  const double proportional_mps = settings_.along_track_kp_per_s * along_track_lag_m_;
  const double candidate_integral_m_s = along_track_integral_m_s_ + along_track_lag_m_ * period_s_;
  const double correction_mps =
      std::clamp(proportional_mps + settings_.along_track_ki_per_s2 * candidate_integral_m_s,
                 -correction_limit_mps, correction_limit_mps);
  // Ground speed is mu v and v settles at K HP (eq. 1), so HP = v_wanted / (mu K). (Feeding
  // back the estimated wheel speed as well would pass its noise to the hydrostat and gains
  // nothing at the start, where the hydrostat's 50 %/s rate limit is what holds the vehicle.)
  const double unclamped_hp_pct =
      (reference_speed_mps + correction_mps) / (mu * vehicle_.hydrostat_gain_mps_per_pct);
  const double hp_pct = std::clamp(unclamped_hp_pct, kMinHydrostatPct, kMaxHydrostatPct);
  // Anti-windup: integrate only while neither the correction nor the hydrostat saturates.
  const bool saturated =
      std::abs(correction_mps) >= correction_limit_mps || hp_pct != unclamped_hp_pct;
  if (!saturated) along_track_integral_m_s_ = candidate_integral_m_s;

  fm::InputVector u;
  u << delta_t_rad, delta_i_rad, hp_pct;
  if (!u.allFinite()) {
    write_hold(request, command);
    return fr::TickStatus::failed("pure_pursuit: non-finite command");
  }
  command.input = u;
  command.mode = fr::CommandMode::run;
  return fr::TickStatus::ok();
}

std::vector<std::string> PurePursuitController::diagnostic_names() const {
  return {"cross_track_m", "trailer_cross_track_m", "along_track_lag_m", "lookahead_m"};
}

void PurePursuitController::diagnostics(std::span<double> values) const noexcept {
  const double all[] = {tractor_cross_track_m_, trailer_cross_track_m_, along_track_lag_m_,
                        lookahead_m_};
  for (std::size_t i = 0; i < values.size() && i < std::size(all); ++i) values[i] = all[i];
}

}  // namespace pure_pursuit
