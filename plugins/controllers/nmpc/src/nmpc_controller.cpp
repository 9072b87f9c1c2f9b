#include "furrow/nmpc/nmpc_controller.hpp"

#include <cmath>
#include <stdexcept>

namespace furrow::nmpc {

namespace {
using runtime::TickStatus;
constexpr int kNx = model::kStateSize;
constexpr int kNu = model::kInputSize;
// Each correction costs a roll-out and the factorisation of the stages up to the last one whose
// active set changed (less than an interior-point iteration). The same number runs in prepare, at
// the predicted initial state, and in feedback: on the figure-8 (configs/ekf_nmpc.toml) feedback
// then corrects 55 ticks, with at most 7, and 2 go on to the backend (docs/nmpc.md, "The RTI
// split").
constexpr int kActiveSetCorrections = 8;
}  // namespace

runtime::Status NmpcController::configure(const runtime::ParameterSet& parameters,
                                          const runtime::PluginContext& context) {
  NmpcSettings settings;
  runtime::Status status = read_settings(parameters, context.period_s, settings);
  if (!status) return status;
  try {
    auto problem = std::make_unique<NmpcProblem>(settings, context.vehicle);
    std::unique_ptr<ocp::RtiSolver> rti;
    std::unique_ptr<ocp::IpoptOcpSolver> ipopt;
    if (settings.solver == NlpSolver::rti) {
      std::unique_ptr<ocp::OcpQpSolver> qp_solver = ocp::make_qp_solver(settings.qp_solver);
      if (!qp_solver) {
        return runtime::Status::error("nmpc: qp_solver = \"" + settings.qp_solver +
                                      "\" is not a known QP solver");
      }
      ocp::QpSolverOptions qp_options;
      qp_options.max_iterations = settings.qp_max_iterations;
      qp_options.tolerance = settings.qp_tolerance;
      qp_options.warm_start = settings.qp_warm_start;
      qp_options.max_time_us = settings.qp_max_time_us;
      // The QP step of an unchanged active set is factorised in prepare(): feedback rolls it
      // out and checks it; where a bound changes, a few active-set corrections, and the
      // backend only when they do not settle it (docs/nmpc.md, "The RTI split").
      ocp::RtiOptions rti_options;
      rti_options.shift_tail = ocp::ShiftTail::zero_input;
      rti_options.prepared_active_set = true;
      rti_options.active_set_corrections = kActiveSetCorrections;
      rti_options.prepare_corrections = kActiveSetCorrections;
      rti = std::make_unique<ocp::RtiSolver>(problem->ocp(), std::move(qp_solver), qp_options,
                                             rti_options);
    } else {
      ocp::IpoptOptions ipopt_options;
      ipopt_options.max_iterations = settings.ipopt_max_iterations;
      ipopt_options.tolerance = settings.ipopt_tolerance;
      ipopt = std::make_unique<ocp::IpoptOcpSolver>(problem->ocp(), ipopt_options);
    }
    settings_ = settings;
    context_ = context;
    shift_intervals_ = static_cast<int>(std::lround(context.period_s / settings.interval_s()));
    actuators_ = ActuatorObserver(settings, context.period_s);
    ipopt_iterate_ = ocp::ShootingTrajectory(settings.intervals, kAugmentedStateSize, kNu);
    status = open_qp_record(settings, rti.get());
    if (!status) return status;
    problem_ = std::move(problem);
    rti_ = std::move(rti);
    ipopt_ = std::move(ipopt);
  } catch (const std::exception& error) {
    return runtime::Status::error(std::string("nmpc: ") + error.what());
  }
  return activate();
}

runtime::Status NmpcController::activate() {
  guess_valid_ = false;
  actuators_.reset();
  last_reference_ = context_.reference;
  last_parameters_ = model::full_traction(0.0);
  last_result_ = ocp::OcpSolveResult{};
  last_status_ = 0;
  return runtime::Status::ok();
}

runtime::Status NmpcController::open_qp_record(const NmpcSettings& settings,
                                               const ocp::RtiSolver* rti) {
  if (settings.qp_record_file.empty()) return runtime::Status::ok();
  if (rti == nullptr) {
    return runtime::Status::error(std::string("nmpc: ") + keys::kQpRecordFile +
                                  " needs solver = \"rti\" (Ipopt solves no QPs)");
  }
  try {
    qp_recorder_.open({settings.qp_record_file, settings.qp_record_every, settings.qp_record_max},
                      rti->qp().dims);
  } catch (const std::exception& error) {
    return runtime::Status::error(std::string("nmpc: ") + keys::kQpRecordFile + ": " +
                                  error.what());
  }
  return runtime::Status::ok();
}

void NmpcController::deactivate() {
  const ocp::QpFileStatus written = qp_recorder_.flush();
  if (!written.ok) {
    throw std::runtime_error(std::string("nmpc: ") + keys::kQpRecordFile + ": " + written.message);
  }
}

void NmpcController::cleanup() noexcept {
  rti_.reset();
  ipopt_.reset();
  problem_.reset();
}

std::vector<std::string> NmpcController::diagnostic_names() const {
  return {"qp_iterations",     "kkt_residual", "status", "cost",
          "reinitialisations", "qp_timeouts",  "qp_path"};
}

void NmpcController::diagnostics(std::span<double> values) const noexcept {
  const double row[] = {static_cast<double>(last_result_.iterations),
                        last_result_.kkt_residual,
                        static_cast<double>(last_status_),
                        last_result_.cost,
                        static_cast<double>(reinitialisations_),
                        static_cast<double>(qp_timeouts_),
                        static_cast<double>(last_result_.path)};
  for (std::size_t i = 0; i < values.size() && i < std::size(row); ++i) values[i] = row[i];
}

const ocp::ShootingTrajectory& NmpcController::prediction() const noexcept {
  return rti_ ? rti_->iterate() : ipopt_iterate_;
}

bool NmpcController::estimate_jumped(const AugmentedState& z0) const noexcept {
  const ocp::ShootingTrajectory& w = prediction();
  const Eigen::VectorXd& predicted = w.x[0];
  double path_m = 0.0;
  for (std::size_t k = 0; k + 1 < w.x.size(); ++k) {
    path_m += std::hypot(w.x[k + 1](model::state::xt) - w.x[k](model::state::xt),
                         w.x[k + 1](model::state::yt) - w.x[k](model::state::yt));
  }
  const double jump_m = std::max(std::hypot(z0(model::state::xt) - predicted(model::state::xt),
                                            z0(model::state::yt) - predicted(model::state::yt)),
                                 std::hypot(z0(model::state::xi) - predicted(model::state::xi),
                                            z0(model::state::yi) - predicted(model::state::yi)));
  const auto yaw_jump = [&](int index) {
    const double d = z0(index) - predicted(index);
    return std::abs(std::atan2(std::sin(d), std::cos(d)));
  };
  return !std::isfinite(path_m) ||
         jump_m > settings_.recovery_jump_ratio * (path_m + settings_.recovery_scale_m) ||
         yaw_jump(model::state::psit) > settings_.recovery_yaw_jump_rad ||
         yaw_jump(model::state::psii) > settings_.recovery_yaw_jump_rad;
}

void NmpcController::reinitialise(const reference::Reference& reference, double time_s,
                                  const AugmentedState& z0) noexcept {
  ocp::ShootingTrajectory& w = rti_ ? rti_->mutable_iterate() : ipopt_iterate_;
  problem_->feedforward_guess(reference, time_s, z0, w);
  if (rti_) rti_->discard_qp_warm_start();  // The old multipliers belong to the old guess.
  ++reinitialisations_;
}

TickStatus NmpcController::fail(std::string_view message) noexcept {
  guess_valid_ = false;
  last_status_ = static_cast<int>(last_result_.termination);
  return TickStatus::failed(message);
}

TickStatus NmpcController::feedback(const runtime::ControlRequest& request,
                                    runtime::Command& command) noexcept {
  if (!problem_) return TickStatus::failed("nmpc: not configured");
  const reference::Reference* reference =
      request.reference != nullptr ? request.reference : context_.reference;
  if (request.estimate == nullptr || reference == nullptr) {
    last_result_ = ocp::OcpSolveResult{};
    return fail("nmpc: the request lacks an estimate or a reference");
  }
  last_reference_ = reference;
  const runtime::Estimate& estimate = *request.estimate;
  const model::InputVector previous_input = request.previous_command != nullptr
                                                ? request.previous_command->input
                                                : model::InputVector::Zero();
  if (!estimate.state.allFinite() || !estimate.parameters.allFinite() ||
      !previous_input.allFinite()) {
    last_result_ = ocp::OcpSolveResult{};
    last_result_.termination = ocp::OcpTermination::non_finite;
    return fail("nmpc: non-finite estimate or previous command");
  }
  // Rates are counted from what the actuators hold now, not from the last command.
  const model::InputVector actuators =
      problem_->clamp_input(actuators_.update(request.measurement, previous_input));
  const AugmentedState z0 = problem_->initial_state(estimate.state, estimate.parameters, actuators,
                                                    problem_->clamp_input(previous_input));
  // Used by the next prepare(): the preparation runs before the next estimate exists.
  last_parameters_ = estimate.parameters;

  if (!guess_valid_ || estimate_jumped(z0)) {
    problem_->set_parameters(estimate.parameters);
    reinitialise(*reference, request.time_s, z0);
    problem_->set_reference(*reference, request.time_s);
    if (rti_) {
      const ocp::PrepareResult prepared = rti_->prepare();
      if (!prepared.ready()) {
        last_result_ = ocp::OcpSolveResult{};
        last_result_.termination = prepared.termination;
        return fail("nmpc: preparation after re-initialisation failed");
      }
    }
  } else if (rti_ && !rti_->prepared()) {
    problem_->set_parameters(estimate.parameters);
    problem_->set_reference(*reference, request.time_s);
    if (!rti_->prepare().ready()) return fail("nmpc: preparation failed");
  }

  model::InputVector u;
  if (rti_) {
    last_result_ = rti_->feedback(z0);
    last_status_ = static_cast<int>(rti_->last_qp_status());
    qp_recorder_.offer(rti_->qp(), rti_->qp_solution());
    if (last_result_.termination == ocp::OcpTermination::max_time_reached) ++qp_timeouts_;
    if (!last_result_.usable) {
      guess_valid_ = false;
      return TickStatus::failed("nmpc: the QP failed; the guess is rebuilt next tick");
    }
    u = rti_->iterate().x[shift_intervals_].tail<kNu>();
  } else {
    problem_->set_parameters(estimate.parameters);
    problem_->set_reference(*reference, request.time_s);
    last_result_ = ipopt_->solve(z0, ipopt_iterate_);
    last_status_ = static_cast<int>(last_result_.termination);
    if (!last_result_.usable) {
      guess_valid_ = false;
      return TickStatus::failed("nmpc: ipopt failed; the guess is rebuilt next tick");
    }
    u = ipopt_iterate_.x[shift_intervals_].tail<kNu>();
  }
  if (!u.allFinite()) {
    last_result_.termination = ocp::OcpTermination::non_finite;
    return fail("nmpc: non-finite input");
  }
  guess_valid_ = true;
  command.input = problem_->clamp_input(u);
  command.mode = runtime::CommandMode::run;
  if (last_result_.termination == ocp::OcpTermination::max_iterations) {
    return TickStatus::degraded("nmpc: the solver hit its iteration limit");
  }
  if (last_result_.termination == ocp::OcpTermination::max_time_reached) {
    return TickStatus::degraded("nmpc: the QP hit its time budget (qp.max_time_us)");
  }
  return TickStatus::ok();
}

TickStatus NmpcController::prepare(double next_time_s) noexcept {
  if (!problem_) return TickStatus::failed("nmpc: not configured");
  if (!guess_valid_ || last_reference_ == nullptr) {
    return TickStatus::ok();  // feedback() rebuilds the guess from the next estimate
  }
  ocp::ShootingTrajectory& w = rti_ ? rti_->mutable_iterate() : ipopt_iterate_;
  for (int i = 0; i < shift_intervals_; ++i) {
    if (rti_) {
      rti_->shift();
    } else {
      // Same shift for the Ipopt warm start: nodes one interval ahead, input held at the tail.
      const int n = problem_->horizon();
      for (int k = 0; k < n; ++k) w.x[k].swap(w.x[k + 1]);
      for (int k = 0; k + 1 < n; ++k) w.u[k].swap(w.u[k + 1]);
      w.u[n - 1].setZero();
      problem_->ocp().dynamics().simulate(w.x[n - 1], w.u[n - 1], problem_->ocp().parameters,
                                          w.x[n]);
    }
  }
  problem_->set_parameters(last_parameters_);
  problem_->set_reference(*last_reference_, next_time_s);
  if (rti_) {
    const ocp::PrepareResult prepared = rti_->prepare();
    if (!prepared.ready()) {
      guess_valid_ = false;
      return TickStatus::failed("nmpc: preparation failed; the guess is rebuilt next tick");
    }
  }
  return TickStatus::ok();
}

}  // namespace furrow::nmpc
