#pragma once
// The true traction coefficients (mu, kappa, eta) of the ground under the tractor, over time
// ("steps") or space ("patches" of wet ground). Sized at setup; lookups never allocate.

#include <vector>

namespace furrow::sim {

/// Longitudinal (mu) and side-slip (kappa tractor, eta trailer) traction, each in [0, 1].
struct Traction {
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
};

enum class TractionMode { constant, steps, patches };

/// From `start_s` on (until the next step), the traction is `values`.
struct TractionStep {
  double start_s = 0.0;
  Traction values{};
};

/// A patch of different ground: an axis-aligned rectangle or a circle.
struct TractionPatch {
  enum class Shape { rectangle, circle };
  Shape shape = Shape::rectangle;
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  double center_x_m = 0.0;
  double center_y_m = 0.0;
  double radius_m = 0.0;
  Traction values{};

  /// Euclidean distance from (x, y) to the shape; 0 inside or on its edge.
  double distance_m(double x_m, double y_m) const noexcept;
};

struct TractionProfileSettings {
  TractionMode mode = TractionMode::constant;
  Traction base{};                    ///< Constant mode; before the first step; off patches.
  std::vector<TractionStep> steps{};  ///< Sorted by start_s, strictly increasing.
  std::vector<TractionPatch> patches{};
  /// Patches blend into the base over this distance outside their edge (0: a hard edge).
  double patch_transition_m = 1.0;
};

class TractionProfile {
 public:
  explicit TractionProfile(TractionProfileSettings settings);

  /// Traction at time_s for a tractor whose reference point is at (x_m, y_m).
  Traction at(double time_s, double x_m, double y_m) const noexcept;

  const TractionProfileSettings& settings() const noexcept { return settings_; }

 private:
  Traction from_steps(double time_s) const noexcept;
  Traction from_patches(double x_m, double y_m) const noexcept;
  /// 1 inside a patch, 0 beyond the transition band, a C1 smoothstep in between.
  double patch_weight(const TractionPatch& patch, double x_m, double y_m) const noexcept;

  TractionProfileSettings settings_;
};

}  // namespace furrow::sim
