# tests/unit/replay: the recorded-log reader and the replay plugins' tick contract.
furrow_add_test(replay_recorded_log_test SOURCES recorded_log_test.cpp
  LIBRARIES furrow_replay_core)
furrow_add_test(replay_plugins_test SOURCES replay_plugins_test.cpp LIBRARIES furrow_replay_core)
