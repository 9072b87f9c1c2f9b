# tests/unit/config: the strict TOML loader (scenario includes, --set overrides, schema validation).
foreach(contract loading overrides validation)
  furrow_add_test(config_${contract}_test
    SOURCES config_${contract}_test.cpp
    LIBRARIES furrow_runtime
    LABELS config
    TIMEOUT 60)
endforeach()
