#include "terminate_safe_stop.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "tick_executor.hpp"

namespace furrow::runtime {

namespace {

struct TerminateTarget {
  std::atomic<Hardware*> hardware{nullptr};
  std::atomic<const Command*> last_command{nullptr};
  std::array<char, 64> label{};
};

TerminateTarget g_target;

/// The text of the exception being handled, if any.
const char* current_exception_text() noexcept {
  const std::exception_ptr current = std::current_exception();
  if (!current) return "no exception";
  try {
    std::rethrow_exception(current);
  } catch (const std::exception& error) {
    return error.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

[[noreturn]] void terminate_with_safe_stop() noexcept {
  static std::atomic<bool> entered{false};
  Hardware* hardware = g_target.hardware.load();
  const Command* last = g_target.last_command.load();
  if (!entered.exchange(true) && hardware != nullptr && last != nullptr) {
    std::fprintf(stderr, "furrow: fatal: std::terminate called (%s); sending the safe stop\n",
                 current_exception_text());
    TickStatus status = TickStatus::failed("the driver threw");
    try {
      status = hardware->write(safe_stop_command(*last));
    } catch (...) {
    }
    if (status.usable()) {
      std::fprintf(stderr, "furrow: safe stop sent through %s\n", g_target.label.data());
    } else {
      std::fprintf(stderr, "furrow: safe stop through %s failed: %.*s\n", g_target.label.data(),
                   static_cast<int>(status.message.size()), status.message.data());
    }
  }
  std::abort();
}

}  // namespace

TerminateSafeStop::TerminateSafeStop(Hardware& hardware, const Command& last_command,
                                     std::string_view hardware_label) noexcept {
  const std::size_t length = std::min(hardware_label.size(), g_target.label.size() - 1);
  std::copy_n(hardware_label.data(), length, g_target.label.data());
  g_target.label[length] = '\0';
  g_target.last_command.store(&last_command);
  g_target.hardware.store(&hardware);
  previous_ = std::set_terminate(&terminate_with_safe_stop);
}

TerminateSafeStop::~TerminateSafeStop() {
  std::set_terminate(previous_);
  g_target.hardware.store(nullptr);
  g_target.last_command.store(nullptr);
}

}  // namespace furrow::runtime
