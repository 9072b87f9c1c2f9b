#pragma once
// A controller that records which lifecycle hooks ran, in order, and can be told to fail or
// throw in any of them: for driving ManagedPlugin and the core's containment directly.

#include <stdexcept>
#include <string>
#include <vector>

#include "furrow/runtime/managed_plugin.hpp"

namespace furrow::testing {

namespace rt = furrow::runtime;

class LifecycleController final : public rt::Controller {
 public:
  explicit LifecycleController(std::vector<std::string>* journal) : journal_(journal) {}

  rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
    return hook("configure");
  }
  rt::Status activate() override { return hook("activate"); }
  void deactivate() override { (void)hook("deactivate"); }
  void cleanup() override { (void)hook("cleanup"); }
  rt::TickStatus feedback(const rt::ControlRequest&, rt::Command&) noexcept override {
    return rt::TickStatus::ok();
  }

  std::string fail_in;   ///< This hook returns an error status.
  std::string throw_in;  ///< This hook throws std::runtime_error.

 private:
  rt::Status hook(const std::string& name) {
    journal_->push_back(name);
    if (throw_in == name) throw std::runtime_error("bad " + name);
    if (fail_in == name) return rt::Status::error("refused " + name);
    return rt::Status::ok();
  }
  std::vector<std::string>* journal_;
};

/// A handle that does not own `plugin` (no library: the deleter destroys nothing).
inline rt::ManagedPlugin<rt::Controller> managed(LifecycleController& plugin) {
  return {rt::PluginHandle<rt::Controller>(&plugin, rt::PluginDeleter{}), "controller", "recorder"};
}

}  // namespace furrow::testing
