#pragma once
// The controller chain of `[controller] fallback = {...}`: the primary controller and its
// fallbacks, each a fully configured plugin, in order. On a tick the executor asks the links
// in turn for a command until one gives a usable one (ok or degraded status, finite, within the
// actuator ranges, in time); the links it did not ask are kept warm after the write: each gets
// the same request (the tick's estimate, measurement and the command the vehicle got the tick
// before) and runs its own preparation, so a switch starts from a controller that has followed
// the run all along. Every hook is guarded; the chain is sized at setup and its tick path
// allocates nothing.

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "command_check.hpp"
#include "furrow/runtime/plugin.hpp"
#include "hook_guard.hpp"
#include "tick_record.hpp"

namespace furrow::runtime {

/// One link as the run assembles it: "controller.fallback", "controller.fallback (lmpc)".
struct ChainMember {
  Controller* controller = nullptr;
  std::string instance;
  std::string label;
};

class ControllerChain {
 public:
  /// The index of the hold command (hydrostat 0, steering held) after the last link.
  static constexpr int kHold = -1;

  /// `members[0]` is the primary.
  ControllerChain(std::vector<ChainMember> members, const CommandBounds& bounds);

  std::size_t size() const noexcept { return links_.size(); }
  std::string_view label(std::size_t link) const noexcept { return links_[link].label; }
  const Command& command(std::size_t link) const noexcept { return links_[link].command; }

  /// Starts a tick: no link has run its feedback or been refused yet.
  void begin_tick() noexcept;
  /// The link's feedback (guarded) into its own command, then the core's check of it.
  TickStatus feed(std::size_t link, const ControlRequest& request) noexcept;
  /// Marks the link's command of this tick as not used, and why (for the switch event).
  void refuse(std::size_t link, std::string_view reason) noexcept;
  /// The link's preparation for `next_time_s` (guarded).
  TickStatus prepare(std::size_t link, double next_time_s) noexcept;
  /// After the write: the feedback of every fallback not asked this tick (when `request` is
  /// given: the estimate was usable), then each fallback's preparation.
  void keep_fallbacks_warm(const ControlRequest* request, double next_time_s) noexcept;

  /// The switch to `source` (a link, or kHold) as a degraded status whose message names the
  /// target and why the links before it were refused ("to controller.fallback (lmpc):
  /// controller (nmpc): non-finite command"), or "back to controller (nmpc)". `no_run_reason`
  /// is given when no link ran. Valid until the next call.
  TickStatus describe_switch(int source, std::string_view no_run_reason) noexcept;

  /// Links 1 .. size - 1 this tick.
  std::span<const ChainLinkStatus> fallback_statuses() const noexcept {
    return std::span<const ChainLinkStatus>(statuses_).subspan(1);
  }

 private:
  struct Link {
    Link(const ChainMember& member, const CommandBounds& bounds);
    Controller* controller;
    std::string instance, label;
    HookGuard feedback_guard, prepare_guard;
    CommandCheck check;
    Command command;
    bool fed = false;
    std::string_view refusal;
  };

  /// Appends `text` at `used` (cut to fit); returns the new length.
  std::size_t append(std::size_t used, std::string_view text) noexcept;

  std::vector<Link> links_;
  std::vector<ChainLinkStatus> statuses_;
  std::array<char, 256> switch_message_{};
};

}  // namespace furrow::runtime
