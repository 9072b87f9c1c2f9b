#pragma once
// Which states the arrival cost forgets when a node leaves the window: the process noise added
// to the arrival covariance is D_update for a state the leaving data excites and the smaller
// min(d_hold, D_update) for one it does not (a directional forgetting, docs/nmhe.md "Arrival
// cost"). Without it, D_update's large entries forget in one period what the window cannot
// re-learn: the positions and headings during a GNSS dropout, kappa and eta on a straight.
//
// The excitation e in [0, 1] per state is the estimators' shared rule
// (furrow/estimators/traction_excitation.hpp) applied to the leaving node z_0, the window's mean
// steering and whether the window left behind re-measures the vehicle (g = 1 while at least half
// of its nodes hold a GNSS fix, else 0); speed and beta are measured at every node (e = 1). The
// variance added is hold + e (full - hold).

#include <Eigen/Core>

#include "furrow/estimators/traction_excitation.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/nmhe/nmhe_options.hpp"

namespace furrow::nmhe {

using estimators::Excitation;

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
  estimators::TractionExcitation rule_;
  Eigen::VectorXd full_;
  Eigen::VectorXd hold_;
  int mu_;
  int kappa_;
  int eta_;
};

}  // namespace furrow::nmhe
