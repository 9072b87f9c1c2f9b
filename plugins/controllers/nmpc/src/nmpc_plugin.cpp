// The shared-library entry point of the "nmpc" controller.
#include "furrow/nmpc/nmpc_controller.hpp"
#include "furrow/runtime/abi.hpp"

FURROW_PLUGIN(furrow::nmpc::NmpcController, furrow::runtime::PluginKind::controller, "nmpc",
              "1.0.0", "Nonlinear MPC of the paper (eq. 9): Gauss-Newton RTI or Ipopt")
