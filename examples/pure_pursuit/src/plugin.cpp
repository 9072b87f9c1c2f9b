// The one line that turns the class into a loadable plugin: it exports the descriptor the
// loader reads (kind, type name, version, schema, create/destroy) under a fixed symbol.
#include "furrow/runtime/abi.hpp"
#include "pure_pursuit_controller.hpp"

FURROW_PLUGIN(pure_pursuit::PurePursuitController, furrow::runtime::PluginKind::controller,
              "pure_pursuit", "1.0.0",
              "Pure pursuit steering, proportional trailer steering, PI speed on a time-based "
              "reference")
