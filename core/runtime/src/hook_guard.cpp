#include "hook_guard.hpp"

#include <algorithm>
#include <cstdio>

#include "fixed_text.hpp"

namespace furrow::runtime {

HookGuard::HookGuard(std::string_view label, std::string_view hook) noexcept {
  copy_truncated(label_, label);
  copy_truncated(hook_, hook);
}

TickStatus HookGuard::contain(const char* what) noexcept {
  if (what != nullptr) {
    std::snprintf(message_.data(), message_.size(), "%s: %s threw: %s", label_.data(), hook_.data(),
                  what);
  } else {
    std::snprintf(message_.data(), message_.size(), "%s: %s threw an unknown exception",
                  label_.data(), hook_.data());
  }
  return TickStatus::failed(message_.data());
}

}  // namespace furrow::runtime
