#include "furrow/nmhe/nmhe_parameters.hpp"

#include "furrow/ocp/qp_solver_names.hpp"

namespace furrow::nmhe {

namespace {
using Binding = runtime::ParameterBinding<NmheOptions>;

/// Smallest standard deviation the schema accepts (weights stay below 1e12).
constexpr double kMinSigma = 1e-6;

void bind_window(Binding& b) {
  b.real(keys::kHorizon, &NmheOptions::horizon_s, {1e-3, 1000.0}, "s",
         "estimation window t_h; a whole number of control periods (paper: 3 s)");
  b.integer(keys::kRk4Steps, &NmheOptions::rk4_steps, {1.0, double{kMaxRk4Steps}},
            "RK4 steps per shooting interval");
  b.text(keys::kQpSolver, &NmheOptions::qp_solver, ocp::qp_solver_names(),
         "QP backend of the real-time iteration");
  b.integer(keys::kQpMaxIterations, &NmheOptions::qp_max_iterations, {1.0, 1000.0},
            "interior-point iteration limit of the one QP per sample");
  b.real(keys::kQpTolerance, &NmheOptions::qp_tolerance, {1e-14, 1.0}, "",
         "KKT residual at which the QP counts as converged");
  b.boolean(keys::kQpPreparedRecursion, &NmheOptions::qp_prepared_recursion,
            "solve each QP by the filter recursion prepared before the measurement (the backend "
            "only when a bound before the newest node is active)");
  b.boolean(keys::kQpDeferWindow, &NmheOptions::qp_defer_window,
            "feedback solves the newest node only and the next preparation completes the window "
            "(where the newest node's bounds are every node's)");
}

void bind_sigmas(Binding& b) {
  b.real(keys::kSigmaPosition, &NmheOptions::sigma_position_m, {.minimum = kMinSigma}, "m",
         "standard deviation of each GNSS coordinate (paper: 0.03 m)");
  b.real(keys::kSigmaSpeed, &NmheOptions::sigma_speed_mps, {.minimum = kMinSigma}, "m/s",
         "standard deviation of the wheel speed (paper: 0.1 m/s)");
  b.real(keys::kSigmaTractorSteering, &NmheOptions::sigma_tractor_steering_rad,
         {.minimum = kMinSigma}, "rad", "standard deviation of delta^t (paper: 0.0175 rad)");
  b.real(keys::kSigmaTrailerSteering, &NmheOptions::sigma_trailer_steering_rad,
         {.minimum = kMinSigma}, "rad", "standard deviation of delta^i (paper: 0.0175 rad)");
  b.real(keys::kSigmaHydrostat, &NmheOptions::sigma_hydrostat_pct, {.minimum = kMinSigma}, "%",
         "standard deviation of HP (paper: 3 %)");
  b.real(keys::kSigmaDrawbar, &NmheOptions::sigma_drawbar_rad, {.minimum = kMinSigma}, "rad",
         "standard deviation of beta (paper: 0.0175 rad)");
}

void bind_arrival(Binding& b) {
  b.reals(keys::kDUpdate, &NmheOptions::d_update, {.minimum = 1e-12}, "",
          "arrival-cost update weight D_update (inverse process-noise variance per period) in "
          "the paper's order x^t y^t psi^t x^i y^i psi^i mu kappa eta beta v");
  b.boolean(keys::kHoldUnexcited, &NmheOptions::hold_unexcited,
            "forget (add D_update to the arrival covariance) only what the leaving data excites; "
            "otherwise add d_hold (false: always D_update, the paper)");
  b.reals(keys::kDHold, &NmheOptions::d_hold, {.minimum = 1e-12}, "",
          "process-noise variance per period of an unexcited state, paper order as d_update "
          "(taken as min(d_hold, d_update))");
  b.real(keys::kExcitationSpeed, &NmheOptions::excitation_speed_mps, {1e-3, 100.0}, "m/s",
         "ground speed from which the track excites heading and mu fully");
  b.real(keys::kExcitationYawRate, &NmheOptions::excitation_yaw_rate_rad_per_s, {1e-4, 10.0},
         "rad/s", "yaw rate per unit kappa (eta) from which the steering excites it fully");
  b.real(keys::kHoldMemory, &NmheOptions::hold_memory_s, {0.01, 1000.0}, "s",
         "time constant of the excitation-weighted mean of each traction parameter at which it "
         "is held when its excitation falls");
  b.real(keys::kRelearnVariance, &NmheOptions::relearn_variance, {0.0, 1.0}, "",
         "prior variance of kappa and eta, once excited, after mu moved by more than 0.1 (new "
         "ground); 0: no reopening");
  b.real(keys::kEtaFollowsKappa, &NmheOptions::unexcited_eta_follows_kappa_s, {0.0, 3600.0}, "s",
         "time constant at which an unexcited eta's prior relaxes towards an excited kappa; 0: "
         "off");
}

void bind_gating(Binding& b) {
  b.boolean(keys::kGatingEnabled, &NmheOptions::gating_enabled,
            "chi-square innovation gate on each GNSS fix against the window's prediction");
  b.real(keys::kGatingProbability, &NmheOptions::gate_probability, {0.5, 0.999999}, "",
         "probability that a consistent fix passes the gate");
  b.real(keys::kGatingModelError, &NmheOptions::gate_model_error_m, {0.0, 100.0}, "m",
         "standard deviation per GNSS coordinate of the model's one-period error, added to the "
         "prediction's covariance");
  b.integer(keys::kGatingRestart, &NmheOptions::gate_restart_after_rejections, {0.0, 1000000.0},
            "consecutive rejected fixes that agree with each other after which the window "
            "restarts from the fix, keeping heading, speed and traction (0: never)");
  b.real(keys::kGatingConsistency, &NmheOptions::gate_restart_consistency_m, {1e-6, 100.0}, "m",
         "refused fixes agree when their innovations differ by at most this per coordinate");
}

Binding make_binding() {
  Binding b;
  bind_window(b);
  bind_sigmas(b);
  bind_arrival(b);
  bind_gating(b);
  b.choice(keys::kDrawbarModel, &NmheOptions::drawbar_model,
           {{"per_interval", DrawbarModel::per_interval},
            {"window_constant", DrawbarModel::window_constant},
            {"link_yaw", DrawbarModel::link_yaw}},
           "beta from the state's hitch-link yaw (beta = psi^t - link yaw), per interval like the "
           "inputs, or once per window as the paper's p");
  b.real(keys::kInitialTraction, &NmheOptions::initial_traction, {0.0, 1.0}, "",
         "mu = kappa = eta assumed at the start");
  b.real(keys::kDrawbarLimit, &NmheOptions::drawbar_limit_rad, {1e-3, 1.5}, "rad",
         "bound |beta| <= limit (paper: 20 deg)");
  return b;
}
}  // namespace

const runtime::ParameterBinding<NmheOptions>& nmhe_binding() {
  static const Binding binding = make_binding();
  return binding;
}

runtime::ParameterSchema nmhe_parameter_schema() {
  return nmhe_binding().schema();
}

std::vector<runtime::ParameterIssue> read_options(const runtime::ParameterSet& parameters,
                                                  double period_s, NmheOptions& options) {
  return nmhe_binding().read_checked(parameters, options, [period_s](NmheOptions& read) {
    read.period_s = period_s;
    return relation_issues(read);
  });
}

}  // namespace furrow::nmhe
