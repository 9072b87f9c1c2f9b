// Exports the UDP vehicle gateway driver as hardware plugin "udp".
#include "furrow/runtime/abi.hpp"
#include "furrow/runtime/table_check.hpp"
#include "furrow/udp/link_security.hpp"
#include "furrow/udp/udp_vehicle.hpp"

FURROW_PLUGIN(furrow::udp::UdpVehicle, furrow::runtime::PluginKind::hardware, "udp", "1.0.0",
              "Real vehicle over UDP: sensor packets in, command packets out (wire protocol v2, "
              "authenticated; v1 with insecure = true)")

// `furrow check` refuses a missing, unprotected or wrong-size key file as `furrow run` does.
FURROW_PLUGIN_TABLE_CHECK(furrow::udp::check_link_security)
