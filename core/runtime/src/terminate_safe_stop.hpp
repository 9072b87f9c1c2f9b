#pragma once
// The last resort: while a run is on, std::terminate (a noexcept plugin hook that threw, or
// any other fatal error) first sends the safe stop through the hardware driver, from the last
// command the loop holds, says so on stderr, then aborts. Containment at the plugin boundary
// (hook_guard.hpp) catches everything it can; this catches what it cannot.

#include <exception>
#include <string_view>

#include "furrow/runtime/plugin.hpp"

namespace furrow::runtime {

class TerminateSafeStop {
 public:
  /// Installs the handler; `last_command` and `hardware` must outlive this object.
  TerminateSafeStop(Hardware& hardware, const Command& last_command,
                    std::string_view hardware_label) noexcept;
  /// Puts the previous handler back.
  ~TerminateSafeStop();
  TerminateSafeStop(const TerminateSafeStop&) = delete;
  TerminateSafeStop& operator=(const TerminateSafeStop&) = delete;

 private:
  std::terminate_handler previous_;
};

}  // namespace furrow::runtime
