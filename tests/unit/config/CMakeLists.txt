# tests/unit/config: the strict TOML loader (scenario includes, --set overrides, schema validation)
# and the parameter binding plugins declare their parameters with.
foreach(contract loading overrides validation)
  furrow_add_test(config_${contract}_test
    SOURCES config_${contract}_test.cpp
    LIBRARIES furrow_runtime
    LABELS config
    TIMEOUT 60)
endforeach()
# The runtime's parameter binding: schema, defaults, checks and reading into a plugin's struct.
furrow_add_test(parameter_binding_test
  SOURCES parameter_binding_test.cpp
  LIBRARIES furrow_runtime
  LABELS config
  TIMEOUT 60)
