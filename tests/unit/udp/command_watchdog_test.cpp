// The emulator's command watchdog: armed by the first command, fires once per silence longer
// than the timeout, and ends the timeout when commands resume.
#include "command_watchdog.hpp"

#include <gtest/gtest.h>

namespace furrow::emulator {
namespace {

TEST(CommandWatchdog, StaysQuietBeforeTheFirstCommand) {
  CommandWatchdog watchdog(0.5);
  EXPECT_FALSE(watchdog.expired(100.0));
  EXPECT_FALSE(watchdog.timed_out());
  EXPECT_EQ(watchdog.silence_s(100.0), 0.0);
}

TEST(CommandWatchdog, FiresOnceWhenTheSilenceExceedsTheTimeout) {
  CommandWatchdog watchdog(0.5);
  EXPECT_FALSE(watchdog.command_received(1.0));
  EXPECT_FALSE(watchdog.expired(1.5));  // exactly the timeout: not yet
  EXPECT_TRUE(watchdog.expired(1.52));
  EXPECT_TRUE(watchdog.timed_out());
  EXPECT_NEAR(watchdog.silence_s(1.52), 0.52, 1e-12);
  EXPECT_FALSE(watchdog.expired(3.0));  // once per silence
}

TEST(CommandWatchdog, EndsTheTimeoutWhenCommandsResume) {
  CommandWatchdog watchdog(0.5);
  ASSERT_FALSE(watchdog.command_received(0.0));
  ASSERT_TRUE(watchdog.expired(1.0));
  EXPECT_TRUE(watchdog.command_received(2.0));  // resumed
  EXPECT_FALSE(watchdog.timed_out());
  EXPECT_FALSE(watchdog.expired(2.4));
  EXPECT_TRUE(watchdog.expired(2.6));
}

}  // namespace
}  // namespace furrow::emulator
