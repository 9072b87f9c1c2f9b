#pragma once
// Which states the arrival cost forgets when a node leaves the window: the process noise added
// to the arrival covariance is D_update for a state the leaving data excites and the smaller
// min(d_hold, D_update) for one it does not (a directional forgetting, docs/nmhe.md "Arrival
// cost"). Without it, D_update's large entries forget in one period what the window cannot
// re-learn: the positions and headings during a GNSS dropout, kappa and eta on a straight.
//
// Excitation e in [0, 1] per state, from the leaving node z_0, the window's mean steering and
// whether the window left behind re-measures the vehicle (g = 1 while at least half of its nodes
// hold a GNSS fix, else 0), with the ground speed s = mu v:
//   positions  g                     (the window re-measures them)
//   headings   g min(1, (s / s_ref)^2)   (the track shows the heading only while moving)
//   mu         g min(1, (s / s_ref)^2)
//   kappa      g min(1, (s |delta^t| / L^t / r_ref)^2)   (yaw rate per unit kappa)
//   eta        g min(1, (s |delta^i| / L^i / r_ref)^2)
//   speed, beta  1 (measured at every node)
// and the variance added is hold + e (full - hold).

#include <Eigen/Core>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/nmhe/nmhe_options.hpp"

namespace furrow::nmhe {

struct Excitation {
  double position = 1.0;
  double heading = 1.0;
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
};

class ArrivalForgetting {
 public:
  /// full / hold: the process-noise variances of the augmented state (nz each, hold <= full);
  /// the traction's indices in it.
  ArrivalForgetting(const NmheOptions& options, const model::VehicleConstants& constants,
                    Eigen::VectorXd full, Eigen::VectorXd hold, int mu_index, int kappa_index,
                    int eta_index);

  /// z0: the leaving node's augmented state; delta_t, delta_i the window's mean steering.
  Excitation excitation(const Eigen::Ref<const Eigen::VectorXd>& z0, double delta_t, double delta_i,
                        bool gnss_in_window) const noexcept;
  /// hold + e (full - hold) per state into `variance` (nz, preallocated).
  void variance(const Excitation& excitation, Eigen::Ref<Eigen::VectorXd> variance) const noexcept;
  const Eigen::VectorXd& full() const noexcept { return full_; }

 private:
  double speed_reference_mps_;
  double yaw_rate_reference_;
  double tractor_wheelbase_m_;
  double trailer_length_m_;
  Eigen::VectorXd full_;
  Eigen::VectorXd hold_;
  int mu_;
  int kappa_;
  int eta_;
};

}  // namespace furrow::nmhe
