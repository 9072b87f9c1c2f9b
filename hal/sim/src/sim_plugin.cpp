// Exports the simulated vehicle as hardware plugin "sim".
#include "furrow/runtime/abi.hpp"
#include "furrow/sim/simulated_vehicle.hpp"

FURROW_PLUGIN(furrow::sim::SimulatedVehicle, furrow::runtime::PluginKind::hardware, "sim", "1.0.0",
              "Simulated tractor-trailer: hitch geometry, varying traction, actuator lag, noisy "
              "sensors")
