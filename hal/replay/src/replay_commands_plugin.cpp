// Exports furrow::replay::ReplayCommands as controller plugin "replay_commands".
#include "furrow/replay/replay_commands.hpp"
#include "furrow/runtime/abi.hpp"

FURROW_PLUGIN(furrow::replay::ReplayCommands, furrow::runtime::PluginKind::controller,
              "replay_commands", "1.0.0",
              "Sends the commands a log.csv recorded, at their recorded times")
