// The core's session gate: the first authentic packet echoing this run's nonce locks the
// gateway's session; afterwards only that session, echoing this run's nonce, is current.
#include "furrow/udp/sensor_session_gate.hpp"

#include <gtest/gtest.h>

namespace furrow::udp {
namespace {

SensorPacket packet_of(std::uint64_t session, std::uint64_t peer_session) {
  SensorPacket packet;
  packet.session = session;
  packet.peer_session = peer_session;
  return packet;
}

TEST(SensorSessionGate, LocksOntoTheFirstPacketAnsweringThisRunsHello) {
  SensorSessionGate gate;
  gate.start(0xC0);
  EXPECT_EQ(gate.classify(packet_of(0x61, 0)), SessionVerdict::unconfirmed);
  EXPECT_EQ(gate.classify(packet_of(0x61, 0xB0)), SessionVerdict::unconfirmed);  // another run's
  EXPECT_FALSE(gate.locked());
  EXPECT_EQ(gate.classify(packet_of(0x61, 0xC0)), SessionVerdict::current);
  EXPECT_TRUE(gate.locked());
  EXPECT_EQ(gate.gateway_session(), 0x61u);
  EXPECT_EQ(gate.classify(packet_of(0x61, 0xC0)), SessionVerdict::current);
}

TEST(SensorSessionGate, AfterTheLockOtherSessionsAndStaleEchoesAreForeign) {
  SensorSessionGate gate;
  gate.start(0xC0);
  ASSERT_EQ(gate.classify(packet_of(0x61, 0xC0)), SessionVerdict::current);
  EXPECT_EQ(gate.classify(packet_of(0x62, 0xC0)), SessionVerdict::foreign);  // restarted gateway
  EXPECT_EQ(gate.classify(packet_of(0x61, 0xB0)), SessionVerdict::foreign);  // earlier run
  EXPECT_EQ(gate.classify(packet_of(0x61, 0)), SessionVerdict::foreign);     // before any hello
  EXPECT_EQ(gate.gateway_session(), 0x61u);
  gate.start(0xD0);  // the next activation forgets the gateway
  EXPECT_FALSE(gate.locked());
  EXPECT_EQ(gate.classify(packet_of(0x61, 0xC0)), SessionVerdict::unconfirmed);
}

}  // namespace
}  // namespace furrow::udp
