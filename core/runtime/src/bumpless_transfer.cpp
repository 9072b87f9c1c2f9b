#include "bumpless_transfer.hpp"

#include <algorithm>
#include <cmath>

namespace furrow::runtime {

namespace {

/// `target` moved at most `step` away from `from`; whether it had to be moved.
bool limit_step(double from, double step, double& target) noexcept {
  const double limited = std::clamp(target, from - step, from + step);
  const bool moved = limited != target;
  target = limited;
  return moved;
}

}  // namespace

BumplessTransfer::BumplessTransfer(const CommandBounds& bounds, double period_s) noexcept
    : tractor_step_rad_(bounds.tractor_steer_rate_rad_per_s * period_s),
      trailer_step_rad_(bounds.trailer_steer_rate_rad_per_s * period_s),
      hydrostat_rise_pct_(bounds.hydrostat_rate_pct_per_s * period_s) {}

bool BumplessTransfer::apply(int source, const Command& previous, Command& command) noexcept {
  if (source != source_) transferring_ = true;
  source_ = source;
  if (!transferring_ || !previous.input.allFinite()) return false;
  bool moved = limit_step(previous.input(model::input::delta_t), tractor_step_rad_,
                          command.input(model::input::delta_t));
  moved |= limit_step(previous.input(model::input::delta_i), trailer_step_rad_,
                      command.input(model::input::delta_i));
  double& hp = command.input(model::input::hp);
  const double highest_pct = previous.input(model::input::hp) + hydrostat_rise_pct_;
  if (hp > highest_pct) {
    hp = highest_pct;
    moved = true;
  }
  // The transfer ends on the first tick the source's own command is within one step.
  transferring_ = moved;
  return moved;
}

}  // namespace furrow::runtime
