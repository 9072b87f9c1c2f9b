#include "furrow/replay/replay_columns.hpp"

namespace furrow::replay {

runtime::ParameterSchema replay_parameter_schema(const std::string& doc) {
  runtime::ParameterSchema schema;
  schema.add({.key = "log_path", .type = runtime::ParameterType::string, .doc = doc});
  return schema;
}

}  // namespace furrow::replay
