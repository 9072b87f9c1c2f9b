#include "furrow/runtime/plugin.hpp"

namespace furrow::runtime {

std::string_view plugin_kind_name(PluginKind kind) noexcept {
  switch (kind) {
    case PluginKind::estimator:
      return "estimator";
    case PluginKind::controller:
      return "controller";
    case PluginKind::hardware:
      return "hardware";
  }
  return "unknown";
}

}  // namespace furrow::runtime
