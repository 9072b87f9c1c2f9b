// issues_status: a plugin's validate issues as the one error its configure() returns.
#include "furrow/runtime/plugin.hpp"

namespace furrow::runtime {

Status issues_status(std::string_view type_name, const std::vector<ParameterIssue>& issues) {
  if (issues.empty()) return Status::ok();
  std::string message(type_name);
  message += ": ";
  for (std::size_t i = 0; i < issues.size(); ++i) {
    if (i > 0) message += "; ";
    if (!issues[i].key.empty()) message += issues[i].key + ": ";
    message += issues[i].message;
  }
  return Status::error(std::move(message));
}

}  // namespace furrow::runtime
