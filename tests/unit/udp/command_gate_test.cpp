// The emulated gateway's command gate: which commands it obeys under wire protocol v2
// (hello, session, echo, sequence, freshness) and under v1 (sequence only).
#include "command_gate.hpp"

#include <gtest/gtest.h>

namespace furrow::emulator {
namespace {

constexpr std::uint64_t kGateway = 0xAAAA;
constexpr std::uint64_t kCore = 0xC0C0;

udp::CommandPacket command(std::uint32_t sequence, std::uint32_t echo,
                           udp::WireCommandMode mode = udp::WireCommandMode::run,
                           std::uint64_t session = kCore, std::uint64_t peer = kGateway) {
  udp::CommandPacket packet;
  packet.sequence = sequence;
  packet.sensor_sequence_echo = echo;
  packet.mode = mode;
  packet.session = session;
  packet.peer_session = peer;
  return packet;
}

udp::CommandPacket hello(std::uint32_t sequence, std::uint64_t session = kCore) {
  return command(sequence, 0, udp::WireCommandMode::hello, session, 0);
}

TEST(CommandGate, ObeysAnAuthenticCommandOfTheAnnouncedSessionAnsweringAFreshPacket) {
  CommandGate gate(kGateway, 6);
  EXPECT_EQ(gate.classify(hello(1), 10), CommandVerdict::hello);
  EXPECT_EQ(gate.core_session(), kCore);
  EXPECT_EQ(gate.classify(command(2, 9), 10), CommandVerdict::obey);
  EXPECT_EQ(gate.classify(command(3, 10), 11), CommandVerdict::obey);
}

TEST(CommandGate, RefusesCommandsBeforeAHelloOfAnotherSessionOrNotEchoingThisGateway) {
  CommandGate gate(kGateway, 6);
  EXPECT_EQ(gate.classify(command(2, 9), 10), CommandVerdict::wrong_session);
  ASSERT_EQ(gate.classify(hello(1), 10), CommandVerdict::hello);
  EXPECT_EQ(gate.classify(command(2, 9, udp::WireCommandMode::run, kCore + 1), 10),
            CommandVerdict::wrong_session);
  EXPECT_EQ(gate.classify(command(3, 9, udp::WireCommandMode::run, kCore, kGateway + 1), 10),
            CommandVerdict::wrong_session);
  EXPECT_EQ(gate.classify(command(4, 9), 10), CommandVerdict::obey);  // the control
}

TEST(CommandGate, RefusesReplaysAndRunCommandsAnsweringOldPackets) {
  CommandGate gate(kGateway, 6);
  ASSERT_EQ(gate.classify(hello(1), 10), CommandVerdict::hello);
  ASSERT_EQ(gate.classify(command(5, 10), 10), CommandVerdict::obey);
  EXPECT_EQ(gate.classify(command(5, 10), 10), CommandVerdict::old);
  EXPECT_EQ(gate.classify(command(4, 10), 10), CommandVerdict::old);
  EXPECT_EQ(gate.classify(command(6, 3), 10), CommandVerdict::stale);  // 7 packets old
  EXPECT_EQ(gate.classify(command(7, 4), 10), CommandVerdict::obey);   // 6: still fresh
  // A safe stop of the driving core is obeyed whatever it answers.
  EXPECT_EQ(gate.classify(command(8, 1, udp::WireCommandMode::safe_stop), 10),
            CommandVerdict::obey);
}

TEST(CommandGate, LetsANewCoreTakeOverOnlyWhenNoCoreDrives) {
  CommandGate gate(kGateway, 6);
  ASSERT_EQ(gate.classify(hello(1), 10), CommandVerdict::hello);
  ASSERT_EQ(gate.classify(command(2, 10), 10), CommandVerdict::obey);
  EXPECT_EQ(gate.classify(hello(1, kCore + 1), 11), CommandVerdict::wrong_session);
  EXPECT_EQ(gate.core_session(), kCore);
  gate.reopen();  // command timeout or safe stop
  EXPECT_EQ(gate.classify(hello(1, kCore + 1), 12), CommandVerdict::hello);
  EXPECT_EQ(gate.core_session(), kCore + 1);
  // The new core counts from 1 again; the old one's commands are now another session's.
  EXPECT_EQ(gate.classify(command(2, 12, udp::WireCommandMode::run, kCore + 1), 12),
            CommandVerdict::obey);
  EXPECT_EQ(gate.classify(command(3, 12), 12), CommandVerdict::wrong_session);
}

TEST(CommandGate, VersionOneChecksOnlyTheSequenceAndForgetsItWhenNoCoreDrives) {
  CommandGate gate(0, 6);
  EXPECT_EQ(gate.classify(command(5, 0, udp::WireCommandMode::run, 0, 0), 0), CommandVerdict::obey);
  EXPECT_EQ(gate.classify(command(5, 0, udp::WireCommandMode::run, 0, 0), 0), CommandVerdict::old);
  gate.reopen();
  EXPECT_EQ(gate.classify(command(1, 0, udp::WireCommandMode::run, 0, 0), 0), CommandVerdict::obey);
}

}  // namespace
}  // namespace furrow::emulator
