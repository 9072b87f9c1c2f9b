#pragma once
// Containment at the plugin boundary for tick hooks: the core calls every tick hook through a
// HookGuard, so an exception a plugin throws becomes a failed TickStatus whose message names
// the instance, its type, the hook and the exception's text, e.g.
//   "controller (nmpc): feedback threw: matrix not positive definite".
// The text is copied into the guard's own fixed buffer (one guard per call site, so two
// faults of one tick never share it): containing needs no allocation by the core, and the
// status's message stays valid until the same hook throws again.

#include <array>
#include <exception>
#include <string_view>

#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

class HookGuard {
 public:
  HookGuard() = default;
  /// `label`: "controller (nmpc)"; `hook`: "feedback". Both copied (truncated to fit).
  HookGuard(std::string_view label, std::string_view hook) noexcept;

  /// Runs `hook` (returning a TickStatus); an exception it throws becomes a failed status.
  template <class Hook>
  TickStatus call(Hook&& hook) noexcept {
    try {
      return hook();
    } catch (const std::exception& error) {
      return contain(error.what());
    } catch (...) {
      return contain(nullptr);
    }
  }

  std::string_view label() const noexcept { return label_.data(); }

 private:
  /// `what` null: an exception that is not a std::exception.
  TickStatus contain(const char* what) noexcept;

  std::array<char, 64> label_{};
  std::array<char, 24> hook_{};
  std::array<char, 256> message_{};
};

}  // namespace furrow::runtime
