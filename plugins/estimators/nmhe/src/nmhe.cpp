#include "furrow/nmhe/nmhe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "furrow/model/vehicle_layout.hpp"
#include "furrow/ocp/qp_solver.hpp"

namespace furrow::nmhe {

namespace {

// What weak data can still do to a held parameter: on a straight the only information on
// kappa and eta is the response to zero-mean steering corrections, which the model's actuator
// errors bias, so the hold is nearly a freeze (at most 0.01 of standard deviation, less when
// the window knew the value better).
constexpr double kHoldVariance = 1e-3;
namespace st = model::state;
namespace out = model::output;
namespace par = model::param;

std::vector<ocp::ParameterRole> parameter_roles(DrawbarModel drawbar) {
  std::vector<ocp::ParameterRole> roles(model::kParameterSize, ocp::ParameterRole::constant);
  switch (drawbar) {
    case DrawbarModel::per_interval:
      roles[par::beta] = ocp::ParameterRole::per_interval;
      break;
    case DrawbarModel::window_constant:
      break;
    case DrawbarModel::link_yaw:
      roles[par::beta] = ocp::ParameterRole::unused;
      break;
  }
  return roles;
}

ocp::ArticulationSource articulation(DrawbarModel drawbar) {
  return drawbar == DrawbarModel::link_yaw ? ocp::ArticulationSource::link_yaw
                                           : ocp::ArticulationSource::parameter;
}

/// Paper order of D_update for each model state.
constexpr int kPaperIndexOfState[model::kStateSize] = {
    PaperOrder::xt, PaperOrder::yt,   PaperOrder::psit, PaperOrder::xi,
    PaperOrder::yi, PaperOrder::psii, PaperOrder::v};
constexpr int kPaperIndexOfParameter[model::kParameterSize] = {PaperOrder::mu, PaperOrder::kappa,
                                                               PaperOrder::eta, PaperOrder::beta};

bool usable(const runtime::Measurement& m, int output) noexcept {
  return m.valid[output] && std::isfinite(m.values(output));
}
}  // namespace

Nmhe::Nmhe(const NmheOptions& options, const model::VehicleConstants& constants)
    : Nmhe(options, constants, ocp::make_qp_solver(options.qp_solver)) {}

Nmhe::Nmhe(const NmheOptions& options, const model::VehicleConstants& constants,
           std::unique_ptr<ocp::OcpQpSolver> qp_backend)
    : options_(options),
      constants_(constants),
      integrator_(ocp::VehicleKinematics{constants, articulation(options.drawbar_model)},
                  options.period_s, std::max(1, options.rk4_steps),
                  ocp::ParameterSensitivity::compute),
      dynamics_(integrator_, parameter_roles(options.drawbar_model)),
      learnt_{LearntTraction(options.period_s, options.hold_memory_s),
              LearntTraction(options.period_s, options.hold_memory_s)} {
  const runtime::Status valid = validate(options_);
  if (!valid) throw std::invalid_argument(valid.message());
  const int nx = model::kStateSize;
  const int nz = dynamics_.state_size();
  const int nw = dynamics_.input_size();
  const bool beta_per_interval = options_.drawbar_model == DrawbarModel::per_interval;
  const bool link_yaw = options_.drawbar_model == DrawbarModel::link_yaw;

  output_weight_ = Eigen::VectorXd::Zero(model::kOutputSize);
  const double position = 1.0 / (options_.sigma_position_m * options_.sigma_position_m);
  output_weight_(out::xt) = output_weight_(out::yt) = position;
  output_weight_(out::xi) = output_weight_(out::yi) = position;
  output_weight_(out::v) = std::pow(options_.sigma_speed_mps, -2);
  output_weight_(out::delta_t) = std::pow(options_.sigma_tractor_steering_rad, -2);
  output_weight_(out::delta_i) = std::pow(options_.sigma_trailer_steering_rad, -2);
  output_weight_(out::hp) = std::pow(options_.sigma_hydrostat_pct, -2);
  output_weight_(out::beta) = std::pow(options_.sigma_drawbar_rad, -2);

  // Node residuals: what eq. (5) takes from the (augmented) state.
  std::vector<int> node_outputs = {out::xt, out::yt, out::xi, out::yi, out::v};
  std::vector<int> node_columns = {st::xt, st::yt, st::xi, st::yi, st::v};
  if (options_.drawbar_model == DrawbarModel::window_constant) {
    node_outputs.push_back(out::beta);
    node_columns.push_back(nx + par::beta);  // beta is the 4th constant parameter.
  }
  if (link_yaw) node_outputs.push_back(out::beta);
  const int ny = static_cast<int>(node_outputs.size());
  Eigen::MatrixXd output_map = Eigen::MatrixXd::Zero(ny, nz);
  node_outputs_.resize(ny);
  for (int r = 0; r < ny; ++r) {
    node_outputs_(r) = node_outputs[r];
    if (r < static_cast<int>(node_columns.size())) output_map(r, node_columns[r]) = 1.0;
  }
  if (link_yaw) {  // beta = psi^t - psi^L.
    output_map(ny - 1, st::psit) = 1.0;
    output_map(ny - 1, st::psii) = -1.0;
  }
  // Interval residuals: the measured actuator positions (and beta) against the inputs w.
  interval_outputs_.resize(nw);
  interval_outputs_(model::input::delta_t) = out::delta_t;
  interval_outputs_(model::input::delta_i) = out::delta_i;
  interval_outputs_(model::input::hp) = out::hp;
  if (beta_per_interval) interval_outputs_(model::kInputSize) = out::beta;

  // D_update (paper order) onto the augmented state. Its entries are the process-noise
  // variances per period (docs/nmhe.md, "Arrival cost"): the prior that starts the window and
  // the bound on every later arrival weight is their inverse.
  Eigen::VectorXd process_noise_variance = Eigen::VectorXd::Zero(nz);
  for (int i = 0; i < nx; ++i) process_noise_variance(i) = options_.d_update[kPaperIndexOfState[i]];
  const auto& constant = dynamics_.constant_parameters();
  for (std::size_t i = 0; i < constant.size(); ++i) {
    process_noise_variance(nx + static_cast<int>(i)) =
        options_.d_update[kPaperIndexOfParameter[constant[i]]];
  }
  initial_weight_ = process_noise_variance.cwiseInverse();
  Eigen::VectorXd hold_variance = process_noise_variance;
  for (int i = 0; i < nx; ++i) {
    hold_variance(i) = std::min(hold_variance(i), options_.d_hold[kPaperIndexOfState[i]]);
  }
  for (std::size_t i = 0; i < constant.size(); ++i) {
    const int z = nx + static_cast<int>(i);
    hold_variance(z) =
        std::min(hold_variance(z), options_.d_hold[kPaperIndexOfParameter[constant[i]]]);
  }

  ocp::MheArrivalCostOptions arrival;
  arrival.process_noise_covariance = process_noise_variance.asDiagonal();
  arrival.missing_input_variance = Eigen::VectorXd::Zero(nw);
  for (int i = 0; i < nw; ++i) {
    arrival.missing_input_variance(i) = 1.0 / output_weight_(interval_outputs_(i));
  }
  ocp::QpSolverOptions qp;
  qp.max_iterations = options_.qp_max_iterations;
  qp.tolerance = options_.qp_tolerance;
  ocp::MheRtiOptions mhe;
  mhe.prepared_recursion = options_.qp_prepared_recursion;
  mhe.defer_window_completion = options_.qp_defer_window;
  if (!qp_backend) throw std::invalid_argument("nmhe: no QP backend for " + options_.qp_solver);
  solver_ =
      std::make_unique<ocp::MheRtiSolver>(dynamics_, options_.intervals(), std::move(output_map),
                                          std::move(qp_backend), qp, std::move(arrival), mhe);
  for (int i = 0; i < 3; ++i) {  // mu, kappa, eta in [0, 1].
    solver_->state_lower(nx + i) = 0.0;
    solver_->state_upper(nx + i) = 1.0;
  }
  if (beta_per_interval) {
    solver_->input_lower(model::kInputSize) = -options_.drawbar_limit_rad;
    solver_->input_upper(model::kInputSize) = options_.drawbar_limit_rad;
  } else if (!link_yaw) {
    solver_->state_lower(nx + par::beta) = -options_.drawbar_limit_rad;
    solver_->state_upper(nx + par::beta) = options_.drawbar_limit_rad;
  }

  forgetting_ = std::make_unique<ArrivalForgetting>(
      options_, constants_, process_noise_variance, hold_variance,
      state_index_of_parameter(par::mu), state_index_of_parameter(par::kappa),
      state_index_of_parameter(par::eta));
  process_noise_ = process_noise_variance;
  if (options_.gating_enabled) {
    gate_ =
        GnssGate(options_.gate_probability, options_.sigma_position_m, options_.gate_model_error_m);
  }
  node_measurement_ = Eigen::VectorXd::Zero(ny);
  node_weight_ = Eigen::VectorXd::Zero(ny);
  interval_measurement_ = Eigen::VectorXd::Zero(nw);
  interval_weight_ = Eigen::VectorXd::Zero(nw);
  state_guess_ = Eigen::VectorXd::Zero(nz);
  input_guess_ = Eigen::VectorXd::Zero(nw);
  arrival_weight_ = Eigen::MatrixXd::Zero(nz, nz);
  reset();
}

int Nmhe::state_index_of_parameter(int parameter) const noexcept {
  const auto& constant = dynamics_.constant_parameters();
  for (std::size_t i = 0; i < constant.size(); ++i) {
    if (constant[i] == parameter) return model::kStateSize + static_cast<int>(i);
  }
  return -1;
}

void Nmhe::reset() noexcept {
  started_ = false;
  prepare_pending_ = false;
  consecutive_rejections_ = 0;
  counters_ = NmheCounters{};
  last_good_ = runtime::Estimate{};
}

void Nmhe::start(const runtime::Measurement& m, const runtime::Estimate* keep) noexcept {
  const Eigen::Vector2d tractor(m.values(out::xt), m.values(out::yt));
  const Eigen::Vector2d trailer(m.values(out::xi), m.values(out::yi));
  const double beta =
      usable(m, out::beta)
          ? std::clamp(m.values(out::beta), -options_.drawbar_limit_rad, options_.drawbar_limit_rad)
          : 0.0;
  const double delta_i = usable(m, out::delta_i) ? m.values(out::delta_i) : 0.0;
  // Heading from the two antennas (exact when drawbar and trailer are aligned), then
  // psi^t - psi^i = beta + delta^i. A restart keeps the last estimate's headings instead: the
  // antennas are only 0.2 m apart in the forward layout (0.2 rad of noise), and the yaw stays
  // continuous over laps.
  const Eigen::Vector2d towing = tractor - trailer;
  const double psi_i = keep ? keep->state(st::psii) : std::atan2(towing.y(), towing.x());
  const double traction[3] = {keep ? keep->parameters(par::mu) : options_.initial_traction,
                              keep ? keep->parameters(par::kappa) : options_.initial_traction,
                              keep ? keep->parameters(par::eta) : options_.initial_traction};
  state_guess_.setZero();
  state_guess_(st::xt) = tractor.x();
  state_guess_(st::yt) = tractor.y();
  state_guess_(st::psit) = keep ? keep->state(st::psit) : psi_i + beta + delta_i;
  state_guess_(st::xi) = trailer.x();
  state_guess_(st::yi) = trailer.y();
  // The link's yaw psi^L = psi^i + delta^i when the state carries it.
  state_guess_(st::psii) =
      options_.drawbar_model == DrawbarModel::link_yaw ? psi_i + delta_i : psi_i;
  const double measured_speed = usable(m, out::v) ? std::max(0.0, m.values(out::v)) : 0.0;
  state_guess_(st::v) = keep ? keep->state(st::v) : measured_speed;
  const int parameters[3] = {par::mu, par::kappa, par::eta};
  for (int i = 0; i < 3; ++i) state_guess_(state_index_of_parameter(parameters[i])) = traction[i];
  const int beta_state = state_index_of_parameter(par::beta);
  if (beta_state >= 0) state_guess_(beta_state) = beta;
  input_guess_.setZero();
  for (int i = 0; i < model::kInputSize; ++i) {
    const int o = interval_outputs_(i);
    input_guess_(i) = usable(m, o) ? m.values(o) : 0.0;
  }
  if (options_.drawbar_model == DrawbarModel::per_interval) {
    input_guess_(model::kInputSize) = beta;
  }
  arrival_weight_ = initial_weight_.asDiagonal();
  solver_->initialize(state_guess_, input_guess_, state_guess_, arrival_weight_);
  (void)solver_->prepare();
  previous_measurement_ = m;
  started_ = true;
  prepare_pending_ = false;
  consecutive_rejections_ = 0;
  for (bool& held : held_) held = false;
  // A restart keeps the traction (the ground has not changed), and with it what was learnt.
  if (!keep) {
    for (LearntTraction& learnt : learnt_) learnt.reset();
    for (bool& relearn : relearn_) relearn = false;
  }
  last_good_.time_s = m.time_s;
  last_good_.state = state_guess_.head(model::kStateSize);
  last_good_.state(st::psii) = psi_i;
  last_good_.parameters << traction[0], traction[1], traction[2], beta;
  last_good_.traction_estimated = true;
}

Nmhe::FixVerdict Nmhe::gate_fix() noexcept {
  counters_.nis = 0.0;
  // Node rows 0..3 are the GNSS coordinates (constructor); a fix needs all four.
  for (int r = 0; r < 4; ++r) {
    if (!(node_weight_(r) > 0.0)) return FixVerdict::none;
  }
  if (!options_.gating_enabled || !solver_->predict_newest()) return FixVerdict::used;
  counters_.nis = gate_.nis(node_measurement_.head<4>(), solver_->predicted_state(),
                            solver_->predicted_covariance());
  if (gate_.accepts(counters_.nis)) return FixVerdict::used;
  ++counters_.rejected_gnss;
  if (refusal_restarts()) return FixVerdict::restart;
  node_weight_.head<4>().setZero();
  return FixVerdict::rejected;
}

bool Nmhe::refusal_restarts() noexcept {
  if (options_.gate_restart_after_rejections <= 0) return false;
  namespace st = model::state;
  const Eigen::VectorXd& predicted = solver_->predicted_state();
  const Eigen::Vector4d innovation =
      node_measurement_.head<4>() -
      Eigen::Vector4d(predicted(st::xt), predicted(st::yt), predicted(st::xi), predicted(st::yi));
  // A receiver that jumped to a new solution keeps its offset from fix to fix (the prediction
  // drifts by centimetres per period); a burst of scattered outliers does not. Only a run of
  // agreeing refusals counts towards the restart.
  const bool refused_before = consecutive_rejections_ > 0;  // The previous fix was refused.
  const bool agrees =
      refused_before && (innovation - last_refused_innovation_).cwiseAbs().maxCoeff() <=
                            options_.gate_restart_consistency_m;
  consecutive_rejections_ = agrees ? consecutive_rejections_ + 1 : 1;
  last_refused_innovation_ = innovation;
  // The first refusal with no fix left in the window (a fix returning after a dropout) meets a
  // prediction that is dead reckoning through ground the window never saw, and a traction
  // change there is no outlier: the window restarts from the fix at once. A window emptied by
  // its own refusals (a burst longer than the window) is not such a case.
  if (!refused_before) {
    bool dead_reckoned = true;
    for (int k = 0; k < solver_->horizon() && dead_reckoned; ++k) {
      dead_reckoned = !(solver_->node_weight(k)(0) > 0.0);
    }
    if (dead_reckoned) return true;
  }
  return consecutive_rejections_ >= options_.gate_restart_after_rejections;
}

Excitation Nmhe::set_forgetting() noexcept {
  if (!options_.hold_unexcited || !solver_->window_full()) return Excitation{};
  // Nodes 1..N stay in the window after the shift. The window re-learns the positions,
  // headings and traction by itself only while at least half of them hold a fix; from there
  // on the arrival cost must keep them (a GNSS dropout), so it stops forgetting while the
  // last fixes leave and it absorbs what they show.
  int fixes = 0;
  for (int k = 1; k <= solver_->horizon(); ++k) fixes += solver_->node_weight(k)(0) > 0.0 ? 1 : 0;
  const bool gnss_in_window = 2 * fixes >= solver_->horizon();
  // Sustained steering over the window (its mean) shows kappa and eta; the zero-mean steering
  // corrections of a straight do not, beyond what the model's actuator errors hide.
  double delta_t = 0.0;
  double delta_i = 0.0;
  for (const Eigen::VectorXd& w : solver_->iterate().u) {
    delta_t += w(model::input::delta_t);
    delta_i += w(model::input::delta_i);
  }
  const double intervals = static_cast<double>(solver_->horizon());
  const Excitation e = forgetting_->excitation(solver_->iterate().x[0], delta_t / intervals,
                                               delta_i / intervals, gnss_in_window);
  forgetting_->variance(e, process_noise_);
  solver_->set_arrival_process_noise(process_noise_);
  return e;
}

void Nmhe::learn_traction(const Excitation& e) noexcept {
  // mu is shown wherever the vehicle moves with fixes, and the window follows it within a few
  // periods: a change of mu well beyond its noise (0.01-0.02 on average, more at walking speed)
  // says the wheels are on other ground, where what the old ground taught of kappa and eta no
  // longer holds.
  constexpr double kGroundChange = 0.1;
  const double mu = solver_->newest_state()(state_index_of_parameter(par::mu));
  if (!learnt_[0].known() && !learnt_[1].known()) learnt_ground_mu_ = mu;
  if (std::abs(mu - learnt_ground_mu_) > kGroundChange) {
    for (LearntTraction& learnt : learnt_) learnt.reset();
    for (bool& relearn : relearn_) relearn = true;
    learnt_ground_mu_ = mu;
  }
  const int parameters[2] = {par::kappa, par::eta};
  const double excitation[2] = {e.kappa, e.eta};
  for (int i = 0; i < 2; ++i) {
    const int z = state_index_of_parameter(parameters[i]);
    learnt_[i].observe(solver_->newest_state()(z), excitation[i]);
  }
}

void Nmhe::hold_unexcited(const Excitation& e) noexcept {
  // Below this excitation the window's data says too little to keep a parameter where it was
  // learnt, so the arrival cost takes over the window's estimate and its confidence (the
  // window-constant parameter's variance at node N is its variance at node 0).
  constexpr double kHoldExcitation = 0.25;
  const int parameters[3] = {par::mu, par::kappa, par::eta};
  const double excitation[3] = {e.mu, e.kappa, e.eta};
  for (int i = 0; i < 3; ++i) {
    const bool unexcited = excitation[i] < kHoldExcitation;
    if (unexcited && !held_[i]) {
      const int z = state_index_of_parameter(parameters[i]);
      const double variance = std::min(kHoldVariance, solver_->newest_covariance()(z, z));
      const LearntTraction* learnt = i > 0 ? &learnt_[i - 1] : nullptr;  // kappa, eta.
      const double value = learnt && learnt->known() ? learnt->value() : solver_->iterate().x[0](z);
      solver_->anchor_arrival(z, value, variance);
    }
    bool* relearn = i > 0 ? &relearn_[i - 1] : nullptr;
    if (!unexcited && relearn && *relearn) {
      // On new ground their prior says what the old ground was (options_.relearn_variance).
      const int z = state_index_of_parameter(parameters[i]);
      solver_->anchor_arrival(z, solver_->iterate().x[0](z), options_.relearn_variance);
      *relearn = false;
    }
    held_[i] = unexcited;
  }
  let_unexcited_eta_follow_kappa();
}

void Nmhe::let_unexcited_eta_follow_kappa() noexcept {
  const double time_constant_s = options_.unexcited_eta_follows_kappa_s;
  if (!(time_constant_s > 0.0) || !held_[2] || held_[1]) return;
  // A first-order relaxation of eta's prior mean towards the window's kappa over one period;
  // the prior keeps the held variance, so eta stays as firm as the hold made it.
  const int kappa = state_index_of_parameter(par::kappa);
  const int eta = state_index_of_parameter(par::eta);
  const Eigen::VectorXd& arrival = solver_->iterate().x[0];
  const double a = 1.0 - std::exp(-options_.period_s / time_constant_s);
  const double value = arrival(eta) + a * (arrival(kappa) - arrival(eta));
  const double variance = std::min(kHoldVariance, solver_->newest_covariance()(eta, eta));
  solver_->anchor_arrival(eta, value, variance);
}

void Nmhe::fill_node_data(const runtime::Measurement& m) noexcept {
  for (int r = 0; r < node_outputs_.size(); ++r) {
    const int o = node_outputs_(r);
    const bool ok = usable(m, o);
    node_measurement_(r) = ok ? m.values(o) : 0.0;
    node_weight_(r) = ok ? output_weight_(o) : 0.0;
  }
}

void Nmhe::fill_interval_data(const runtime::Measurement& m) noexcept {
  // The interval (t_{k-1}, t_k] held one input value: take the mean of the actuator positions
  // measured at both ends (the midpoint of a smooth signal), or the one that is valid.
  for (int i = 0; i < interval_outputs_.size(); ++i) {
    const int o = interval_outputs_(i);
    const bool now = usable(m, o);
    const bool before = usable(previous_measurement_, o);
    double value = 0.0;
    if (now && before) {
      value = 0.5 * (m.values(o) + previous_measurement_.values(o));
    } else if (now) {
      value = m.values(o);
    } else if (before) {
      value = previous_measurement_.values(o);
    }
    interval_measurement_(i) = value;
    interval_weight_(i) = (now || before) ? output_weight_(o) : 0.0;
  }
}

void Nmhe::publish(runtime::Estimate& estimate, double time_s) noexcept {
  const Eigen::VectorXd& z = solver_->newest_state();
  estimate.time_s = time_s;
  estimate.state = z.head(model::kStateSize);
  estimate.parameters(par::mu) = z(state_index_of_parameter(par::mu));
  estimate.parameters(par::kappa) = z(state_index_of_parameter(par::kappa));
  estimate.parameters(par::eta) = z(state_index_of_parameter(par::eta));
  switch (options_.drawbar_model) {
    case DrawbarModel::per_interval:
      estimate.parameters(par::beta) = solver_->newest_input()(model::kInputSize);
      break;
    case DrawbarModel::window_constant:
      estimate.parameters(par::beta) = z(state_index_of_parameter(par::beta));
      break;
    case DrawbarModel::link_yaw: {
      // The wheel's heading under the newest interval's steering; beta within its bound like
      // every published estimate (the state itself is left as solved).
      const double link_yaw = z(st::psii);
      estimate.state(st::psii) = link_yaw - solver_->newest_input()(model::input::delta_i);
      estimate.parameters(par::beta) = std::clamp(
          z(st::psit) - link_yaw, -options_.drawbar_limit_rad, options_.drawbar_limit_rad);
      break;
    }
  }
  estimate.traction_estimated = true;
}

runtime::TickStatus Nmhe::feedback(const runtime::Measurement& measurement,
                                   runtime::Estimate& estimate) noexcept {
  if (!started_) {
    const bool fix = usable(measurement, out::xt) && usable(measurement, out::yt) &&
                     usable(measurement, out::xi) && usable(measurement, out::yi);
    if (!fix) {
      counters_.last_status = static_cast<int>(runtime::TickCode::failed);
      return runtime::TickStatus::failed("nmhe waiting for the first GNSS fix");
    }
    start(measurement, nullptr);
  } else if (prepare_pending_) {
    const runtime::TickStatus prepared = prepare();  // The caller skipped it.
    if (!prepared.usable()) return prepared;
  }
  fill_node_data(measurement);
  fill_interval_data(measurement);
  solver_->set_newest_interval(interval_measurement_, interval_weight_);
  const FixVerdict verdict = gate_fix();
  if (verdict == FixVerdict::restart) {
    ++counters_.reinitialisations;
    const runtime::Estimate keep = last_good_;
    start(measurement, &keep);
    fill_node_data(measurement);
    fill_interval_data(measurement);
    solver_->set_newest_interval(interval_measurement_, interval_weight_);
  }
  consecutive_rejections_ = verdict == FixVerdict::rejected ? consecutive_rejections_ : 0;
  counters_.gnss_used = (verdict == FixVerdict::used || verdict == FixVerdict::restart) ? 1 : 0;
  solver_->set_newest_node(node_measurement_, node_weight_);
  const ocp::OcpSolveResult result = solver_->feedback();
  previous_measurement_ = measurement;
  prepare_pending_ = true;
  return conclude(result, verdict, measurement.time_s, estimate);
}

runtime::TickStatus Nmhe::conclude(const ocp::OcpSolveResult& result, FixVerdict verdict,
                                   double time_s, runtime::Estimate& estimate) noexcept {
  counters_.qp_iterations = result.iterations;
  // A deferred window's residual and cost come with its completion in prepare().
  if (!solver_->window_pending()) counters_.kkt_residual = result.kkt_residual;
  counters_.feedback_time_s = result.time_s;
  counters_.backend_qp_solves += solver_->last_solve_used_backend() ? 1 : 0;
  counters_.measured_nodes = solver_->horizon() + 1 - solver_->first_measured_node();
  if (!result.usable) {
    ++counters_.failed_qps;
    counters_.last_status = static_cast<int>(runtime::TickCode::failed);
    estimate = last_good_;
    estimate.time_s = time_s;
    return runtime::TickStatus::failed("nmhe qp failed; last good estimate kept");
  }
  if (!solver_->window_pending()) record_window(result);
  const double heading_variance = solver_->newest_covariance()(st::psit, st::psit);
  counters_.heading_std_rad = std::sqrt(std::max(0.0, heading_variance));
  publish(estimate, time_s);
  last_good_ = estimate;
  counters_.last_status = static_cast<int>(runtime::TickCode::degraded);
  if (result.termination == ocp::OcpTermination::max_iterations) {
    return runtime::TickStatus::degraded("nmhe qp hit its iteration limit");
  }
  if (verdict == FixVerdict::rejected) {
    return runtime::TickStatus::degraded("nmhe gnss rejected by innovation gate");
  }
  if (verdict == FixVerdict::restart) {
    return runtime::TickStatus::degraded("nmhe gnss rejected repeatedly: restarted from fix");
  }
  counters_.last_status = static_cast<int>(runtime::TickCode::ok);
  return runtime::TickStatus::ok();
}

void Nmhe::record_window(const ocp::OcpSolveResult& window) noexcept {
  counters_.kkt_residual = window.kkt_residual;
  if (!window.usable) return;
  counters_.cost = window.cost;
  counters_.arrival_cost = solver_->arrival_cost_value();
}

runtime::TickStatus Nmhe::prepare() noexcept {
  if (!started_ || !prepare_pending_) return runtime::TickStatus::ok();
  prepare_pending_ = false;
  if (solver_->window_pending()) {
    // The rest of the last feedback's window, before anything below reads the iterate.
    const ocp::OcpSolveResult window = solver_->complete_window();
    counters_.qp_iterations += window.iterations;
    counters_.backend_qp_solves += solver_->last_solve_used_backend() ? 1 : 0;
    if (!window.usable) ++counters_.failed_qps;
    record_window(window);
  }
  const Excitation excitation = set_forgetting();
  if (options_.hold_unexcited && solver_->window_full()) learn_traction(excitation);
  if (solver_->shift() == ocp::ArrivalUpdateStatus::kept_previous) {
    ++counters_.arrival_updates_kept;
  }
  if (options_.hold_unexcited && solver_->window_full()) hold_unexcited(excitation);
  const ocp::PrepareResult prepared = solver_->prepare();
  if (!prepared.ready()) {
    started_ = false;  // The next GNSS fix starts a fresh window.
    return runtime::TickStatus::failed("nmhe prepare: non-finite sensitivities; restarting");
  }
  return runtime::TickStatus::ok();
}

}  // namespace furrow::nmhe
