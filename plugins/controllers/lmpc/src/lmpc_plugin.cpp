// Exports the LMPC controller's descriptor for the plugin loader.
#include "furrow/lmpc/lmpc_controller.hpp"
#include "furrow/runtime/abi.hpp"

FURROW_PLUGIN(furrow::lmpc::LmpcController, furrow::runtime::PluginKind::controller, "lmpc",
              "1.0.0",
              "Input-state linearisation + linear MPC on the virtual double-integrator model "
              "(paper Sec. IV)")
