#pragma once
// Everything the NMHE is configured with (the member initialisers are the plugin's defaults,
// paper Sec. III-A), and the checks its schema cannot express.
// Messages name the plugin's parameter keys (see keys below and docs/nmhe.md).

#include <array>
#include <string>
#include <vector>

#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::nmhe {

/// How the drawbar angle beta (a model parameter, measured every sample) is estimated.
enum class DrawbarModel {
  per_interval,     ///< One value per interval, like the inputs (beta changes within 3 s).
  window_constant,  ///< One value for the whole window, as the paper's p (with D_update's entry).
  /// Not a decision variable: the state carries the hitch link's yaw psi^L = psi^t - beta
  /// (ocp::ArticulationSource::link_yaw) and beta is measured as psi^t - psi^L at every node.
  link_yaw,
};

namespace keys {
inline constexpr const char* kHorizon = "horizon_s";
inline constexpr const char* kRk4Steps = "integration.rk4_steps";
inline constexpr const char* kQpSolver = "qp.solver";
inline constexpr const char* kQpMaxIterations = "qp.max_iterations";
inline constexpr const char* kQpTolerance = "qp.tolerance";
inline constexpr const char* kQpPreparedRecursion = "qp.prepared_recursion";
inline constexpr const char* kQpDeferWindow = "qp.defer_window";
inline constexpr const char* kSigmaPosition = "sigma.position_m";
inline constexpr const char* kSigmaSpeed = "sigma.speed_mps";
inline constexpr const char* kSigmaTractorSteering = "sigma.tractor_steering_rad";
inline constexpr const char* kSigmaTrailerSteering = "sigma.trailer_steering_rad";
inline constexpr const char* kSigmaHydrostat = "sigma.hydrostat_pct";
inline constexpr const char* kSigmaDrawbar = "sigma.drawbar_angle_rad";
inline constexpr const char* kDUpdate = "arrival.d_update";
inline constexpr const char* kDrawbarModel = "drawbar_model";
inline constexpr const char* kInitialTraction = "initial.traction";
inline constexpr const char* kDrawbarLimit = "bounds.drawbar_angle_rad";
inline constexpr const char* kHoldUnexcited = "arrival.hold_unexcited";
inline constexpr const char* kDHold = "arrival.d_hold";
inline constexpr const char* kExcitationSpeed = "arrival.excitation_speed_mps";
inline constexpr const char* kExcitationYawRate = "arrival.excitation_yaw_rate_rad_per_s";
inline constexpr const char* kHoldMemory = "arrival.hold_memory_s";
inline constexpr const char* kRelearnVariance = "arrival.relearn_variance";
inline constexpr const char* kEtaFollowsKappa = "arrival.unexcited_eta_follows_kappa_s";
inline constexpr const char* kGatingEnabled = "gating.enabled";
inline constexpr const char* kGatingProbability = "gating.probability";
inline constexpr const char* kGatingModelError = "gating.model_error_m";
inline constexpr const char* kGatingRestart = "gating.reinitialise_after_rejections";
inline constexpr const char* kGatingConsistency = "gating.restart_consistency_m";
}  // namespace keys

/// D_update in the paper's order (eq. 8 and the list after it).
enum PaperOrder : int { xt = 0, yt, psit, xi, yi, psii, mu, kappa, eta, beta, v };
inline constexpr int kDUpdateSize = 11;

struct NmheOptions {
  double period_s = 0.2;   ///< Interval length: the run's control period.
  double horizon_s = 3.0;  ///< Window length; N = horizon_s / period_s intervals.
  int rk4_steps = 1;       ///< RK4 steps per interval (one is within 6e-5 m of the flow).
  std::string qp_solver = "riccati_ipm";
  int qp_max_iterations = 40;
  double qp_tolerance = 1e-7;
  /// Solve the QP by the filter recursion prepared before the measurement arrives (the
  /// backend only when a bound before the newest node is active); false: always the backend.
  bool qp_prepared_recursion = true;
  /// Let the feedback return once the newest node is solved and complete the rest of the
  /// window in the next prepare(), where that gives the same newest node; false: the feedback
  /// completes the window.
  bool qp_defer_window = true;

  /// Measurement standard deviations, H = diag(sigma^-2) (paper Sec. III-A).
  double sigma_position_m = 0.03;
  double sigma_speed_mps = 0.1;
  double sigma_tractor_steering_rad = 0.0175;
  double sigma_trailer_steering_rad = 0.0175;
  double sigma_hydrostat_pct = 3.0;
  double sigma_drawbar_rad = 0.0175;

  /// Arrival-cost update weight (the inverse process-noise covariance), paper order.
  std::array<double, kDUpdateSize> d_update = {10.0, 10.0, 0.1,  10.0, 10.0, 0.1,
                                               0.01, 1e-4, 1e-4, 1.0,  1.0};
  /// Forget (add D_update) only what the data leaving the window excites; otherwise add the
  /// smaller d_hold (docs/nmhe.md, "Arrival cost"). False: always D_update (the paper).
  bool hold_unexcited = true;
  /// Process-noise variance per period of a state the leaving data does not excite, paper
  /// order, used as min(d_hold, d_update): positions and yaws without GNSS in the window
  /// dead-reckon (0.01 m, 0.01 rad per period); traction on a straight or at rest holds
  /// (0.001 per period).
  std::array<double, kDUpdateSize> d_hold = {1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4,
                                             1e-6, 1e-6, 1e-6, 1.0,  1.0};
  /// Ground speed at which the track excites heading and mu fully (below: (v / this)^2).
  double excitation_speed_mps = 0.3;
  /// Yaw rate per unit kappa (resp. eta) at which the steering excites kappa (eta) fully.
  double excitation_yaw_rate_rad_per_s = 0.1;
  /// Memory of what the data taught each traction parameter while they excited it: an
  /// exponential mean of the window's estimates weighted by excitation / variance, with this
  /// time constant. A parameter whose excitation falls is held at this mean, not at the last
  /// window's value, which the fading data (a curve's exit, the first metres of a straight)
  /// bias most.
  double hold_memory_s = 10.0;
  /// When mu moves by more than 0.1 (other ground), the prior variance of kappa and eta at
  /// the next shift whose data excites them: the random walk of d_update (1e-4 per period)
  /// would take minutes of curve to forget a change of 0.3. 0: no reopening.
  double relearn_variance = 0.0;
  /// While kappa is excited and eta is not (a curve driven with the trailer's wheel nearly
  /// straight), eta's prior relaxes towards kappa with this time constant: both axles run on
  /// the same ground, and the data cannot say otherwise. 0: eta stays where it was held.
  double unexcited_eta_follows_kappa_s = 3.0;

  /// Chi-square innovation gate on the newest GNSS fix against the window's prediction.
  bool gating_enabled = true;
  double gate_probability = 0.999;
  /// Standard deviation per GNSS coordinate of the model's one-period error, added to the
  /// prediction's covariance (the window's dynamics carry no process noise of their own).
  double gate_model_error_m = 0.1;
  /// Consecutive rejected fixes that agree with each other after which the window restarts
  /// from the fix (0: never): 25 is 5 s at 0.2 s, longer than an outlier burst is rejected
  /// whole, and a receiver that settled on a new solution is followed after it.
  int gate_restart_after_rejections = 25;
  /// Refused fixes agree when each one's innovation (fix - prediction) lies within this of the
  /// previous refused one's, per coordinate: a scatter of outliers never restarts the window.
  double gate_restart_consistency_m = 0.3;

  DrawbarModel drawbar_model = DrawbarModel::link_yaw;
  double initial_traction = 1.0;                 ///< mu = kappa = eta at the start.
  double drawbar_limit_rad = 0.349065850398866;  ///< |beta| <= 20 deg.

  /// N, or 0 when horizon_s is not a whole number of periods.
  int intervals() const noexcept;
};

inline constexpr int kMaxIntervals = 200;
inline constexpr int kMaxRk4Steps = 64;

/// What the schema cannot express, each issue naming its key: a control period > 0 and a
/// horizon that is a whole number (1..200) of them.
std::vector<runtime::ParameterIssue> relation_issues(const NmheOptions& options);

/// Ok, or every issue of options built in code: the schema's ranges and choices (nmhe_binding)
/// and relation_issues, as one error ("nmhe: key: message; ...").
runtime::Status validate(const NmheOptions& options);

}  // namespace furrow::nmhe
