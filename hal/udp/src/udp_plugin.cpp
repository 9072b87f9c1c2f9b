// Exports the UDP vehicle gateway driver as hardware plugin "udp".
#include "furrow/runtime/abi.hpp"
#include "furrow/udp/udp_vehicle.hpp"

FURROW_PLUGIN(furrow::udp::UdpVehicle, furrow::runtime::PluginKind::hardware, "udp", "1.0.0",
              "Real vehicle over UDP: sensor packets in, command packets out (wire protocol v2, "
              "authenticated; v1 with insecure = true)")
