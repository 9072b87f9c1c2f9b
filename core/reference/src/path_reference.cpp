#include "furrow/reference/path_reference.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "furrow/model/hitch_geometry.hpp"
#include "number_text.hpp"

namespace furrow::reference {

namespace {

std::string validation_error(const PathOptions& o, const model::VehicleConstants& c) {
  if (o.pieces.empty()) return "PathOptions.pieces must not be empty";
  if (!(std::isfinite(o.speed_mps) && o.speed_mps > 0.0)) {
    return "PathOptions.speed_mps must be a finite number > 0, got " + number_text(o.speed_mps);
  }
  if (!(o.trailer_step_s > 0.0 && o.trailer_step_s <= 0.1)) {
    return "PathOptions.trailer_step_s must be in (0, 0.1], got " + number_text(o.trailer_step_s);
  }
  if (!std::isfinite(o.start_x_m) || !std::isfinite(o.start_y_m) ||
      !std::isfinite(o.start_heading_rad)) {
    return "PathOptions: the start pose must be finite";
  }
  const double bar_m = model::towed_bar(c).bar_length_m;
  if (!(std::isfinite(bar_m) && bar_m > 0.0)) {
    return "VehicleConstants: the trailer's bar length must be > 0, got " + number_text(bar_m);
  }
  double length_m = 0.0;
  for (std::size_t k = 0; k < o.pieces.size(); ++k) {
    const PathPiece& piece = o.pieces[k];
    if (!(std::isfinite(piece.length_m) && piece.length_m > 0.0) ||
        !std::isfinite(piece.curvature_per_m)) {
      return "PathOptions.pieces[" + std::to_string(k) + "] needs a finite length > 0";
    }
    if (std::abs(piece.curvature_per_m) * bar_m >= 1.0) {
      return "PathOptions.pieces[" + std::to_string(k) + "]: radius " +
             number_text(1.0 / std::abs(piece.curvature_per_m)) +
             " m is not above the trailer "
             "distance " +
             number_text(bar_m) + " m (a towed trailer cannot follow a tighter circle)";
    }
    length_m += piece.length_m;
  }
  if (length_m / o.speed_mps / o.trailer_step_s > kMaxTrailerSamples) {
    return "PathOptions: the path needs more than " + number_text(kMaxTrailerSamples) +
           " trailer samples; shorten it or use a larger trailer_step_s";
  }
  return {};
}

}  // namespace

Result<PathReference> PathReference::create(const PathOptions& options,
                                            const model::VehicleConstants& constants) {
  if (std::string error = validation_error(options, constants); !error.empty()) {
    return Result<PathReference>::failure(std::move(error));
  }
  PathReference reference;
  const model::TowedBar bar = model::towed_bar(constants);
  reference.hinge_ahead_m_ = bar.hinge_ahead_m;
  reference.bar_length_m_ = bar.bar_length_m;
  reference.speed_mps_ = options.speed_mps;
  reference.lay_out(options);
  reference.integrate_trailer(options.trailer_step_s);
  return Result<PathReference>::success(std::move(reference));
}

void PathReference::lay_out(const PathOptions& options) {
  Pose pose{options.start_x_m, options.start_y_m, options.start_heading_rad};
  double start_m = 0.0;
  pieces_.reserve(options.pieces.size());
  for (const PathPiece& shape : options.pieces) {
    Piece piece;
    piece.shape = shape;
    piece.start_m = start_m;
    piece.x_m = pose.x_m;
    piece.y_m = pose.y_m;
    piece.heading_rad = pose.heading_rad;
    pieces_.push_back(piece);
    pose = pose_in(piece, shape.length_m);  // Exactly the end of this piece.
    start_m += shape.length_m;
  }
  length_m_ = start_m;
  duration_s_ = length_m_ / speed_mps_;
}

PathReference::Pose PathReference::pose_in(const Piece& piece, double along_m) noexcept {
  const double k = piece.shape.curvature_per_m;
  if (k == 0.0) {
    return {piece.x_m + along_m * std::cos(piece.heading_rad),
            piece.y_m + along_m * std::sin(piece.heading_rad), piece.heading_rad};
  }
  const double heading_rad = piece.heading_rad + k * along_m;
  return {piece.x_m + (std::sin(heading_rad) - std::sin(piece.heading_rad)) / k,
          piece.y_m - (std::cos(heading_rad) - std::cos(piece.heading_rad)) / k, heading_rad};
}

std::size_t PathReference::piece_index(double s_m) const noexcept {
  // The last piece starting at or before s.
  const auto after = std::upper_bound(pieces_.begin(), pieces_.end(), s_m,
                                      [](double s, const Piece& p) { return s < p.start_m; });
  return after == pieces_.begin() ? 0 : static_cast<std::size_t>(after - pieces_.begin()) - 1;
}

double PathReference::trailer_yaw_rate(const Piece& piece, double along_m,
                                       double trailer_rad) const noexcept {
  // The hinge's velocity across the bar, v sin(a) + s v k cos(a), turns the bar (a tractrix for
  // a hinge at the rear wheel, s = 0), as Figure8Reference does.
  const double articulation_rad = pose_in(piece, along_m).heading_rad - trailer_rad;
  return speed_mps_ *
         (std::sin(articulation_rad) +
          hinge_ahead_m_ * piece.shape.curvature_per_m * std::cos(articulation_rad)) /
         bar_length_m_;
}

void PathReference::integrate_trailer(double trailer_step_s) {
  std::size_t total_steps = 0;
  for (Piece& piece : pieces_) {
    const double duration_s = piece.shape.length_m / speed_mps_;
    piece.first_sample = total_steps;
    piece.steps =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(duration_s / trailer_step_s)));
    piece.step_s = duration_s / static_cast<double>(piece.steps);
    total_steps += piece.steps;
  }
  trailer_yaw_.resize(total_steps + 1);
  trailer_rate_.resize(total_steps + 1);
  double psi_rad = pieces_.front().heading_rad;  // Aligned behind the tractor at the start.
  for (Piece& piece : pieces_) {
    const double h = piece.step_s;
    const double step_m = speed_mps_ * h;
    auto along = [&](double steps) { return std::min(steps * step_m, piece.shape.length_m); };
    for (std::size_t j = 0; j < piece.steps; ++j) {
      const double n = static_cast<double>(j);
      const double k1 = trailer_yaw_rate(piece, along(n), psi_rad);
      trailer_yaw_[piece.first_sample + j] = psi_rad;
      trailer_rate_[piece.first_sample + j] = k1;
      const double k2 = trailer_yaw_rate(piece, along(n + 0.5), psi_rad + 0.5 * h * k1);
      const double k3 = trailer_yaw_rate(piece, along(n + 0.5), psi_rad + 0.5 * h * k2);
      const double k4 = trailer_yaw_rate(piece, along(n + 1.0), psi_rad + h * k3);
      psi_rad += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    piece.end_rate = trailer_yaw_rate(piece, piece.shape.length_m, psi_rad);
  }
  trailer_yaw_[total_steps] = psi_rad;
  trailer_rate_[total_steps] = pieces_.back().end_rate;
}

ReferencePoint PathReference::point_at_clamped(double time_s) const noexcept {
  const double s_m = std::clamp(speed_mps_ * time_s, 0.0, length_m_);
  const Piece& piece = pieces_[piece_index(s_m)];
  const Pose tractor = pose_in(piece, std::clamp(s_m - piece.start_m, 0.0, piece.shape.length_m));

  // Cubic Hermite on (psi, psi') samples: error ~ h^4 |psi''''| / 384.
  const double h = piece.step_s;
  const double tau_s =
      std::clamp(time_s - piece.start_m / speed_mps_, 0.0, h * static_cast<double>(piece.steps));
  const std::size_t j = std::min(static_cast<std::size_t>(tau_s / h), piece.steps - 1);
  const double f = tau_s / h - static_cast<double>(j);
  const std::size_t a = piece.first_sample + j;
  const double end_rate = j + 1 == piece.steps ? piece.end_rate : trailer_rate_[a + 1];
  const double f2 = f * f;
  const double f3 = f2 * f;
  const double psi_i = (2 * f3 - 3 * f2 + 1) * trailer_yaw_[a] +
                       (f3 - 2 * f2 + f) * h * trailer_rate_[a] +
                       (-2 * f3 + 3 * f2) * trailer_yaw_[a + 1] + (f3 - f2) * h * end_rate;

  ReferencePoint point;
  point.time_s = time_s;
  point.segment = piece.shape.segment;
  point.state(model::state::xt) = tractor.x_m;
  point.state(model::state::yt) = tractor.y_m;
  point.state(model::state::psit) = tractor.heading_rad;
  point.state(model::state::xi) = tractor.x_m + hinge_ahead_m_ * std::cos(tractor.heading_rad) -
                                  bar_length_m_ * std::cos(psi_i);
  point.state(model::state::yi) = tractor.y_m + hinge_ahead_m_ * std::sin(tractor.heading_rad) -
                                  bar_length_m_ * std::sin(psi_i);
  point.state(model::state::psii) = psi_i;
  point.state(model::state::v) = speed_mps_;
  return point;
}

ReferencePoint PathReference::at(double time_s) const noexcept {
  if (!(time_s >= 0.0)) {  // also NaN: the start point
    ReferencePoint point = point_at_clamped(0.0);
    point.time_s = time_s;
    return point;
  }
  if (time_s > duration_s_) {
    ReferencePoint point = point_at_clamped(duration_s_);
    point.time_s = time_s;
    point.state(model::state::v) = 0.0;
    return point;
  }
  return point_at_clamped(time_s);
}

double PathReference::curvature_at(double time_s) const noexcept {
  if (!(time_s >= 0.0) || time_s > duration_s_) return 0.0;
  return pieces_[piece_index(std::min(speed_mps_ * time_s, length_m_))].shape.curvature_per_m;
}

}  // namespace furrow::reference
