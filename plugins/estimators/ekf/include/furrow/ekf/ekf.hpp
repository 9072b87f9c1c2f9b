#pragma once
// The ISL-LMPC extended Kalman filter (paper Sec. IV-A): the model of eq. (1) with beta taken
// from its measurement, GNSS positions and wheel speed fused in two groups, each behind its own
// Mahalanobis gate. The traction (mu, kappa, eta) is either estimated, as random-walk states
// appended to the seven model states (forgotten only as far as the data excite them, kept in
// their bounds by projection; docs/ekf.md "Traction"), or fixed at 1 as in the paper.
//
// One feedback(y_k, u_{k-1}) predicts x from t_{k-1} to t_k, then updates with y_k.
// Yaw angles stay continuous (never wrapped), because controllers compare them with an
// unwrapped reference.

#include <cstdint>

#include "furrow/ekf/discrete_model.hpp"
#include "furrow/ekf/ekf_options.hpp"
#include "furrow/ekf/traction_random_walk.hpp"
#include "furrow/estimators/chi_square_gate.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"
#include "furrow/runtime/signals.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::ekf {

using estimators::InnovationGate;

/// What the filter did, cumulatively and on the last feedback; becomes the log's diagnostics.
struct EkfCounters {
  std::uint64_t rejected_gnss = 0;      ///< GNSS groups the gate rejected, since construction.
  std::uint64_t rejected_speed = 0;     ///< Speed measurements the gate rejected.
  std::uint64_t resets = 0;             ///< Times a non-finite result reset the filter.
  std::uint64_t reinitialisations = 0;  ///< Restarts from a fix after repeated GNSS rejections.
  std::uint64_t projections = 0;        ///< Updates whose traction the bounds projected back.
  double nis_gnss = 0.0;    ///< NIS of the last feedback's GNSS group (0 when none was valid).
  double nis_speed = 0.0;   ///< NIS of the last feedback's speed (0 when none was valid).
  bool gnss_used = false;   ///< Last feedback applied a GNSS update.
  bool speed_used = false;  ///< Last feedback applied a speed update.
};

class Ekf {
 public:
  /// Throws std::invalid_argument with validate()'s message when the options are invalid.
  Ekf(const EkfOptions& options, const model::VehicleConstants& vehicle);

  /// Fuses y_k given u_{k-1}. Until the first valid GNSS fix it fails with
  /// "waiting for first GNSS fix"; that fix initialises the state. After
  /// `reinitialise_after_rejections` consecutive GNSS rejections it restarts from the current
  /// fix. Leaves `estimate` untouched whenever it fails.
  runtime::TickStatus feedback(const runtime::Measurement& measurement,
                               const runtime::Command& previous_command,
                               runtime::Estimate& estimate) noexcept;

  /// Forgets the state: the next valid GNSS fix initialises again. Counters are kept.
  void reset() noexcept;

  bool initialised() const noexcept { return initialised_; }
  /// The seven model states and their covariance.
  model::StateVector state() const noexcept { return state_.head<model::kStateSize>(); }
  StateMatrix covariance() const noexcept {
    return covariance_.topLeftCorner<model::kStateSize, model::kStateSize>();
  }
  /// (mu, kappa, eta): the estimate, or (1, 1, 1) with traction fixed.
  Eigen::Vector3d traction() const noexcept { return state_.tail<kTractionSize>(); }
  const AugmentedVector& augmented_state() const noexcept { return state_; }
  const AugmentedMatrix& augmented_covariance() const noexcept { return covariance_; }
  const TractionRandomWalk& traction_random_walk() const noexcept { return random_walk_; }
  /// The beta the last prediction used: the last valid measurement, 0 before any.
  double beta_rad() const noexcept { return beta_rad_; }
  const EkfCounters& counters() const noexcept { return counters_; }
  const EkfOptions& options() const noexcept { return options_; }
  const InnovationGate& gnss_gate() const noexcept { return gnss_gate_; }
  const InnovationGate& speed_gate() const noexcept { return speed_gate_; }

 private:
  enum class GroupOutcome { applied, rejected, numerically_broken };

  void initialise(const runtime::Measurement& measurement,
                  const runtime::Command& previous_command) noexcept;
  model::InputVector prediction_input(const runtime::Measurement& measurement,
                                      const runtime::Command& previous_command) const noexcept;
  void predict(const model::InputVector& input, bool gnss) noexcept;
  /// The gated GNSS update and its consequences (counters, restart); returns the tick's status.
  runtime::TickStatus update_gnss(const runtime::Measurement& measurement,
                                  const runtime::Command& previous_command,
                                  bool& numerically_broken) noexcept;
  void update_speed(const runtime::Measurement& measurement, runtime::TickStatus& status,
                    bool& numerically_broken) noexcept;
  /// Keeps the traction in its bounds after an update (estimated mode only).
  void keep_traction_bounds() noexcept;
  /// While eta is held and kappa is not, the prediction relaxes eta towards kappa (options'
  /// time constant > 0): `next` and `jacobian` are the prediction's.
  void let_unexcited_eta_follow_kappa(AugmentedVector& next,
                                      AugmentedMatrix& jacobian) const noexcept;
  void publish(double time_s, runtime::Estimate& estimate) const noexcept;
  template <int Dimension>
  GroupOutcome update_group(const Eigen::Matrix<double, Dimension, 1>& innovation,
                            const Eigen::Matrix<double, Dimension, kAugmentedSize>& selection,
                            const Eigen::Matrix<double, Dimension, Dimension>& noise,
                            const InnovationGate& gate, double& nis) noexcept;
  bool estimate_is_finite() const noexcept;

  EkfOptions options_;
  PeriodIntegrator integrator_;  ///< Constructed from validated options.
  Eigen::Matrix<double, 4, kAugmentedSize> gnss_selection_;
  Eigen::Matrix<double, 1, kAugmentedSize> speed_selection_;
  AugmentedMatrix process_noise_;  ///< The model states' part; the traction's is set per tick.
  TractionRandomWalk random_walk_;
  Eigen::Matrix4d gnss_noise_;
  Eigen::Matrix<double, 1, 1> speed_noise_;
  InnovationGate gnss_gate_;
  InnovationGate speed_gate_;

  bool initialised_ = false;
  AugmentedVector state_ = AugmentedVector::Zero();
  AugmentedMatrix covariance_ = AugmentedMatrix::Zero();
  double beta_rad_ = 0.0;
  int consecutive_gnss_rejections_ = 0;
  EkfCounters counters_;
};

}  // namespace furrow::ekf
