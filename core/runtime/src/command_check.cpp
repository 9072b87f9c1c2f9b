#include "command_check.hpp"

#include <cstdio>

namespace furrow::runtime {

namespace {

struct InputRange {
  const char* name;
  const char* unit;
  double minimum, maximum;
};

std::array<InputRange, model::kInputSize> ranges_of(const CommandBounds& bounds) noexcept {
  std::array<InputRange, model::kInputSize> ranges{};
  ranges[model::input::delta_t] = {"delta_t", "rad", -bounds.tractor_steer_limit_rad,
                                   bounds.tractor_steer_limit_rad};
  ranges[model::input::delta_i] = {"delta_i", "rad", -bounds.trailer_steer_limit_rad,
                                   bounds.trailer_steer_limit_rad};
  ranges[model::input::hp] = {"hp", "%", bounds.hydrostat_min_pct, bounds.hydrostat_max_pct};
  return ranges;
}

// A command exactly at a stop, up to rounding, is within it.
constexpr double kToleranceAtStop = 1e-9;

bool inside(double value, const InputRange& range) noexcept {
  // Written so that NaN fails both comparisons.
  return value >= range.minimum - kToleranceAtStop && value <= range.maximum + kToleranceAtStop;
}

}  // namespace

TickStatus CommandCheck::check(const Command& command) noexcept {
  if (!command.input.allFinite()) return TickStatus::failed("non-finite command");
  const auto ranges = ranges_of(bounds_);
  for (int j = 0; j < model::kInputSize; ++j) {
    const InputRange& range = ranges[static_cast<std::size_t>(j)];
    if (inside(command.input(j), range)) continue;
    std::snprintf(message_.data(), message_.size(),
                  "command out of range: %s = %.6g outside [%.4g, %.4g] %s", range.name,
                  command.input(j), range.minimum, range.maximum, range.unit);
    return TickStatus::failed(message_.data());
  }
  return TickStatus::ok();
}

}  // namespace furrow::runtime
