// The last resort: a noexcept plugin hook that throws ends the process through std::terminate
// (the core cannot catch it), and the core's handler still sends the safe stop through the
// hardware driver first. Death tests: the child's stderr shows the driver receiving the safe
// stop. The negative control: once the run is over the default handler is back and nothing is
// sent.

#include "terminate_safe_stop.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

/// A controller that breaks the "do not throw" rule inside a noexcept hook.
class TerminatingController final : public rt::Controller {
 public:
  rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
    return rt::Status::ok();
  }
  rt::TickStatus feedback(const rt::ControlRequest&, rt::Command& command) noexcept override {
    command.input(model::input::hp) = 50.0;
    if (++calls == 3) throw_from_noexcept();
    return rt::TickStatus::ok();
  }
  int calls = 0;

 private:
  [[noreturn]] static void throw_from_noexcept() {
    throw std::runtime_error("injected noexcept throw");
  }
};

void report_safe_stop(const rt::Command& command) noexcept {
  if (command.mode == rt::CommandMode::safe_stop) {
    std::fprintf(stderr, "driver: safe stop received, hp %g\n", command.input(model::input::hp));
  }
}

void run_into_terminate() {
  LoopDoubles doubles(10.0);
  TerminatingController controller;
  doubles.hardware.on_write = &report_safe_stop;
  rt::LoopParticipants parts = doubles.participants();
  parts.controller = &controller;
  rt::ControlLoop loop(quiet_settings(0.2, 2.0), parts);
  const std::atomic<bool> stop{false};
  (void)loop.run(log_path_for("terminate"), stop);
}

TEST(TerminateSafeStopDeathTest, ANoexceptHookThatThrowsStillGetsTheSafeStopOut) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(run_into_terminate(), ::testing::KilledBySignal(SIGABRT),
              "std::terminate called \\(injected noexcept throw\\); sending the safe stop\n"
              "driver: safe stop received, hp 0\n"
              "furrow: safe stop sent through hardware \\(test_udp\\)");
}

TEST(TerminateSafeStopDeathTest, WithoutARunInProgressTerminateSendsNothing) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  ScriptedHardware hardware;
  hardware.on_write = &report_safe_stop;
  {
    const rt::Command last;
    const rt::TerminateSafeStop installed(hardware, last, "hardware (test_udp)");
  }  // Removed again: the default handler is back.
  // The default handler's words, and no safe stop.
  EXPECT_EXIT(std::terminate(), ::testing::KilledBySignal(SIGABRT),
              "^terminate called without an active exception\n$");
}

}  // namespace
}  // namespace furrow::testing
