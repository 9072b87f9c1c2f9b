// The bumpless transfer alone: after a change of the command's source each steering command
// moves at most rate limit x period per tick until the new source's command is reached, and a
// rising hydrostat likewise; a falling hydrostat passes; with no switch the command passes
// unchanged.

#include "bumpless_transfer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace furrow::testing {
namespace {

namespace rt = furrow::runtime;

rt::Command steering(double tractor_rad, double trailer_rad, double hp_pct = 50.0) {
  rt::Command command;
  command.input << tractor_rad, trailer_rad, hp_pct;
  return command;
}

TEST(BumplessTransfer, WithoutASwitchTheCommandPassesUnchanged) {
  rt::BumplessTransfer transfer(rt::CommandBounds{}, 0.2);
  rt::Command command = steering(0.5, -0.4);
  EXPECT_FALSE(transfer.apply(0, steering(0.0, 0.0), command));
  EXPECT_EQ(command.input(0), 0.5);
  EXPECT_EQ(command.input(1), -0.4);
}

TEST(BumplessTransfer, ASwitchRampsEachSteeringAtItsRateUntilTheSourceIsReached) {
  rt::CommandBounds bounds;  // 0.5 rad/s each: 0.1 rad per 0.2 s tick.
  bounds.trailer_steer_rate_rad_per_s = 0.25;
  rt::BumplessTransfer transfer(bounds, 0.2);
  rt::Command previous = steering(0.3, 0.1);
  const double expected_tractor[] = {0.2, 0.1, 0.0, -0.1, -0.1};
  const double expected_trailer[] = {0.05, 0.0, -0.05, -0.1, -0.1};
  for (int k = 0; k < 5; ++k) {
    rt::Command command = steering(-0.1, -0.1, 50.0);  // The fallback's, from the first tick.
    (void)transfer.apply(1, previous, command);
    EXPECT_NEAR(command.input(0), expected_tractor[k], 1e-12) << "tick " << k;
    EXPECT_NEAR(command.input(1), expected_trailer[k], 1e-12) << "tick " << k;
    EXPECT_EQ(command.input(2), 50.0) << "the hydrostat at the same 50 % is not touched";
    previous = command;
  }
  EXPECT_FALSE(transfer.transferring());
  // Transfer over: the fallback's own steps pass unchanged.
  rt::Command jump = steering(0.4, 0.2);
  EXPECT_FALSE(transfer.apply(1, previous, jump));
  EXPECT_EQ(jump.input(0), 0.4);
}

TEST(BumplessTransfer, ARisingHydrostatIsRampedAtItsRateAndAFallingOnePasses) {
  rt::CommandBounds bounds;  // 50 %/s: 10 % per 0.2 s tick.
  rt::BumplessTransfer transfer(bounds, 0.2);
  rt::Command previous = steering(0.0, 0.0, 0.0);  // The hold command's hydrostat.
  const double expected_pct[] = {10.0, 20.0, 30.0, 35.0, 35.0};
  for (int k = 0; k < 5; ++k) {
    rt::Command command = steering(0.0, 0.0, 35.0);  // The fallback asks for 35 % at once.
    const bool ramped = transfer.apply(1, previous, command);
    EXPECT_NEAR(command.input(2), expected_pct[k], 1e-12) << "tick " << k;
    EXPECT_EQ(ramped, k < 3) << "tick " << k;
    previous = command;
  }
  EXPECT_FALSE(transfer.transferring());
  // A switch to a source that wants less drive: the hydrostat falls at once.
  rt::Command slower = steering(0.0, 0.0, 0.0);
  EXPECT_FALSE(transfer.apply(-1, previous, slower));
  EXPECT_EQ(slower.input(2), 0.0);
  // Negative control: without a switch the same rise passes unramped.
  rt::Command rise = steering(0.0, 0.0, 90.0);
  EXPECT_FALSE(transfer.apply(-1, slower, rise));
  EXPECT_EQ(rise.input(2), 90.0);
}

TEST(BumplessTransfer, TheSwitchBackIsRampedToo) {
  rt::BumplessTransfer transfer(rt::CommandBounds{}, 0.2);
  rt::Command held = steering(0.2, 0.0, 0.0);
  (void)transfer.apply(-1, steering(0.2, 0.0), held);
  rt::Command primary = steering(-0.5, 0.0);
  EXPECT_TRUE(transfer.apply(0, held, primary));
  EXPECT_NEAR(primary.input(0), 0.1, 1e-12);
}

}  // namespace
}  // namespace furrow::testing
