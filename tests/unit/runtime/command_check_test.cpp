// The core's check of a controller's command: finite and within the actuator ranges of
// [vehicle] (steering stops, hydrostat 0 .. 100 %), with the refused value in the message.

#include "command_check.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace furrow::testing {
namespace {

namespace rt = furrow::runtime;

rt::Command command_of(double tractor_rad, double trailer_rad, double hp_pct) {
  rt::Command command;
  command.input << tractor_rad, trailer_rad, hp_pct;
  return command;
}

TEST(CommandCheck, ACommandWithinTheRangesAndAtTheStopsPasses) {
  const rt::CommandBounds bounds;
  rt::CommandCheck check(bounds);
  EXPECT_EQ(check.check(command_of(0.1, -0.2, 50.0)).code, rt::TickCode::ok);
  EXPECT_EQ(
      check
          .check(command_of(bounds.tractor_steer_limit_rad, -bounds.trailer_steer_limit_rad, 100.0))
          .code,
      rt::TickCode::ok);
  EXPECT_EQ(check.check(command_of(0.0, 0.0, 0.0)).code, rt::TickCode::ok);
}

TEST(CommandCheck, AnOutOfRangeInputIsRefusedNamingItsValueAndRange) {
  rt::CommandCheck check(rt::CommandBounds{});
  const rt::TickStatus steering = check.check(command_of(1000.0, 0.0, 50.0));
  EXPECT_EQ(steering.code, rt::TickCode::failed);
  EXPECT_EQ(steering.message, "command out of range: delta_t = 1000 outside [-0.6109, 0.6109] rad");
  const rt::TickStatus hydrostat = check.check(command_of(0.0, 0.0, -1.0));
  EXPECT_EQ(hydrostat.message, "command out of range: hp = -1 outside [0, 100] %");
}

TEST(CommandCheck, ANonFiniteInputIsRefused) {
  rt::CommandCheck check(rt::CommandBounds{});
  const rt::TickStatus status =
      check.check(command_of(0.0, std::numeric_limits<double>::quiet_NaN(), 50.0));
  EXPECT_EQ(status.code, rt::TickCode::failed);
  EXPECT_EQ(status.message, "non-finite command");
  EXPECT_EQ(check.check(command_of(0.0, 0.0, std::numeric_limits<double>::infinity())).message,
            "non-finite command");
}

}  // namespace
}  // namespace furrow::testing
