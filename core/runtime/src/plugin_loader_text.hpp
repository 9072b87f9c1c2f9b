#pragma once
// Wording shared by the loader's error messages, so every message names kinds the same way.

#include <string>

#include "config_text.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::runtime::detail {

/// "an estimator", "a controller", "a hardware driver".
inline std::string kind_with_article(PluginKind kind) {
  switch (kind) {
    case PluginKind::estimator:
      return "an estimator";
    case PluginKind::controller:
      return "a controller";
    case PluginKind::hardware:
      return "a hardware driver";
  }
  return "an unknown kind of plugin";
}

/// The value in double quotes, escaped as TOML and the config messages write strings.
using config_detail::quoted;

}  // namespace furrow::runtime::detail
