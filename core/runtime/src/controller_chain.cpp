#include "controller_chain.hpp"

#include <algorithm>

namespace furrow::runtime {

ControllerChain::Link::Link(const ChainMember& member, const CommandBounds& bounds)
    : controller(member.controller),
      instance(member.instance),
      label(member.label),
      feedback_guard(member.label, "feedback"),
      prepare_guard(member.label, "prepare"),
      check(bounds) {}

ControllerChain::ControllerChain(std::vector<ChainMember> members, const CommandBounds& bounds) {
  links_.reserve(members.size());
  for (const ChainMember& member : members) links_.emplace_back(member, bounds);
  statuses_.resize(links_.size());
  // The instance names live in the links, which no longer move.
  for (std::size_t i = 0; i < links_.size(); ++i) statuses_[i].instance = links_[i].instance;
}

void ControllerChain::begin_tick() noexcept {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    links_[i].fed = false;
    links_[i].refusal = {};
    statuses_[i].feedback = TickStatus::ok();
    statuses_[i].prepare = TickStatus::ok();
  }
}

TickStatus ControllerChain::feed(std::size_t link, const ControlRequest& request) noexcept {
  Link& l = links_[link];
  l.fed = true;
  TickStatus status =
      l.feedback_guard.call([&] { return l.controller->feedback(request, l.command); });
  if (status.usable()) {
    const TickStatus checked = l.check.check(l.command);
    if (!checked.usable()) status = checked;
  }
  statuses_[link].feedback = status;
  return status;
}

void ControllerChain::refuse(std::size_t link, std::string_view reason) noexcept {
  links_[link].refusal = reason;
}

TickStatus ControllerChain::prepare(std::size_t link, double next_time_s) noexcept {
  Link& l = links_[link];
  const TickStatus status =
      l.prepare_guard.call([&] { return l.controller->prepare(next_time_s); });
  statuses_[link].prepare = status;
  return status;
}

void ControllerChain::keep_fallbacks_warm(const ControlRequest* request,
                                          double next_time_s) noexcept {
  for (std::size_t i = 1; i < links_.size(); ++i) {
    if (request != nullptr && !links_[i].fed) (void)feed(i, *request);
    (void)prepare(i, next_time_s);
  }
}

std::size_t ControllerChain::append(std::size_t used, std::string_view text) noexcept {
  const std::size_t room = switch_message_.size() - 1 - used;
  const std::size_t length = std::min(room, text.size());
  std::copy_n(text.data(), length, switch_message_.data() + used);
  switch_message_[used + length] = '\0';
  return used + length;
}

TickStatus ControllerChain::describe_switch(int source, std::string_view no_run_reason) noexcept {
  std::size_t used = 0;
  if (source == 0) {
    used = append(used, "back to ");
    used = append(used, links_[0].label);
    return TickStatus::degraded(std::string_view(switch_message_.data(), used));
  }
  used = append(used, "to ");
  used = append(used, source == kHold ? std::string_view("the hold command")
                                      : std::string_view(links_[source].label));
  used = append(used, ": ");
  const std::size_t refused = source == kHold ? links_.size() : static_cast<std::size_t>(source);
  bool any = false;
  for (std::size_t i = 0; i < refused; ++i) {
    const Link& l = links_[i];
    if (l.refusal.empty()) continue;
    if (any) used = append(used, "; ");
    // Contained exceptions already name the link.
    if (l.refusal.substr(0, l.label.size()) != l.label) {
      used = append(used, l.label);
      used = append(used, ": ");
    }
    used = append(used, l.refusal);
    any = true;
  }
  if (!any) used = append(used, no_run_reason);
  return TickStatus::degraded(std::string_view(switch_message_.data(), used));
}

}  // namespace furrow::runtime
