// Exports furrow::replay::ReplayHardware as hardware plugin "replay".
#include "furrow/replay/replay_hardware.hpp"
#include "furrow/runtime/abi.hpp"

FURROW_PLUGIN(furrow::replay::ReplayHardware, furrow::runtime::PluginKind::hardware, "replay",
              "1.0.0",
              "Replays a recorded log.csv: its measurements at their recorded times, commands not "
              "applied (open loop)")
