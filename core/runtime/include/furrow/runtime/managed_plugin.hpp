#pragma once
// Core-side owner of one plugin instance: drives its lifecycle in order and turns anything a
// lifecycle hook (configure, activate, deactivate, cleanup) throws into a Status that names
// the instance and its type.

#include <exception>
#include <string>
#include <utility>

#include "furrow/runtime/plugin_loader.hpp"

namespace furrow::runtime {

enum class LifecycleState { unconfigured, inactive, active, finalized };

template <class Interface>
class ManagedPlugin {
 public:
  ManagedPlugin() = default;
  ManagedPlugin(PluginHandle<Interface> instance, std::string instance_name, std::string type_name)
      : instance_(std::move(instance)),
        instance_name_(std::move(instance_name)),
        type_name_(std::move(type_name)) {}
  ManagedPlugin(ManagedPlugin&& other) noexcept { take(other); }
  /// The instance held before is shut down (deactivated, cleaned up) before it is destroyed.
  ManagedPlugin& operator=(ManagedPlugin&& other) noexcept {
    if (this != &other) {
      shutdown_quietly();
      take(other);
    }
    return *this;
  }
  ~ManagedPlugin() { shutdown_quietly(); }

  Status configure(const ParameterSet& parameters, const PluginContext& context) {
    if (state_ != LifecycleState::unconfigured) return wrong_state("configure");
    Status status = guarded("configure", [&] { return instance_->configure(parameters, context); });
    if (status) state_ = LifecycleState::inactive;
    return status;
  }

  Status activate() {
    if (state_ != LifecycleState::inactive) return wrong_state("activate");
    Status status = guarded("activate", [&] { return instance_->activate(); });
    if (status) state_ = LifecycleState::active;
    return status;
  }

  /// Deactivates (if active) and cleans up (if configured); safe to call more than once. A
  /// hook that throws is contained: the instance still ends finalized, and the returned error
  /// names the instance, its type, the hook and the exception's text.
  Status shutdown() {
    if (!instance_) return Status::ok();
    Status result = Status::ok();
    if (state_ == LifecycleState::active) {
      result = guarded("deactivate", [&] {
        instance_->deactivate();
        return Status::ok();
      });
      state_ = LifecycleState::inactive;
    }
    if (state_ == LifecycleState::inactive) {
      Status cleaned = guarded("cleanup", [&] {
        instance_->cleanup();
        return Status::ok();
      });
      state_ = LifecycleState::finalized;
      if (!cleaned)
        result = result ? std::move(cleaned)
                        : Status::error(result.message() + "; " + cleaned.message());
    }
    return result;
  }

  Interface& get() noexcept { return *instance_; }
  const Interface& get() const noexcept { return *instance_; }
  LifecycleState state() const noexcept { return state_; }
  const std::string& instance_name() const noexcept { return instance_name_; }
  const std::string& type_name() const noexcept { return type_name_; }
  /// "controller (nmpc)", for messages.
  std::string label() const { return instance_name_ + " (" + type_name_ + ")"; }

 private:
  template <class Hook>
  Status guarded(const char* hook_name, Hook&& hook) {
    try {
      Status status = hook();
      if (status) return status;
      return Status::error(label() + ": " + hook_name + " failed: " + status.message());
    } catch (const std::exception& error) {
      return Status::error(label() + ": " + hook_name + " threw: " + error.what());
    } catch (...) {
      return Status::error(label() + ": " + hook_name + " threw an unknown exception");
    }
  }

  /// For the destructor and assignment, which have nowhere to report to.
  void shutdown_quietly() noexcept {
    try {
      (void)shutdown();
    } catch (...) {  // Only an allocation failure while composing the message can land here.
    }
  }

  /// Moves `other`'s instance and state here; `other` is left empty (nothing to shut down).
  void take(ManagedPlugin& other) noexcept {
    instance_ = std::move(other.instance_);
    instance_name_ = std::move(other.instance_name_);
    type_name_ = std::move(other.type_name_);
    state_ = std::exchange(other.state_, LifecycleState::unconfigured);
  }

  Status wrong_state(const char* hook_name) const {
    return Status::error(label() + ": " + hook_name + " called in the wrong lifecycle state");
  }

  PluginHandle<Interface> instance_;
  std::string instance_name_;
  std::string type_name_;
  LifecycleState state_ = LifecycleState::unconfigured;
};

}  // namespace furrow::runtime
