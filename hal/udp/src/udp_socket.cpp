#include "furrow/udp/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

namespace furrow::udp {

namespace {

sockaddr_in to_sockaddr(const Ipv4Endpoint& endpoint) noexcept {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(endpoint.port);
  address.sin_addr.s_addr = htonl(endpoint.address);
  return address;
}

std::int64_t clock_ns(clockid_t clock) noexcept {
  timespec now{};
  clock_gettime(clock, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

}  // namespace

std::string Ipv4Endpoint::to_string() const {
  return std::to_string((address >> 24) & 0xFF) + "." + std::to_string((address >> 16) & 0xFF) +
         "." + std::to_string((address >> 8) & 0xFF) + "." + std::to_string(address & 0xFF) + ":" +
         std::to_string(port);
}

std::optional<std::uint32_t> parse_ipv4(std::string_view text) {
  const std::string copy(text);
  in_addr parsed{};
  // inet_pton accepts exactly four decimal octets, each at most 255.
  if (inet_pton(AF_INET, copy.c_str(), &parsed) != 1) return std::nullopt;
  return ntohl(parsed.s_addr);
}

SocketOpenResult UdpSocket::open(const Ipv4Endpoint& local) {
  SocketOpenResult result;
  const int descriptor = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (descriptor < 0) {
    result.error_number = errno;
    result.error = std::string("cannot create a UDP socket: ") + std::strerror(errno);
    return result;
  }
  UdpSocket socket(descriptor);
  const int on = 1;
  // Arrival stamps are a refinement: without them the age is measured from the read.
  (void)setsockopt(descriptor, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
  // So is the kernel's count of datagrams dropped on a full queue (a flood).
  (void)setsockopt(descriptor, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on));
  const sockaddr_in address = to_sockaddr(local);
  if (::bind(descriptor, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    result.error_number = errno;
    result.error = "cannot bind " + local.to_string() + ": " + std::strerror(errno);
    return result;
  }
  result.socket.emplace(std::move(socket));
  return result;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : descriptor_(std::exchange(other.descriptor_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (descriptor_ >= 0) ::close(descriptor_);
    descriptor_ = std::exchange(other.descriptor_, -1);
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

ReceiveOutcome UdpSocket::receive(std::span<std::uint8_t> buffer, Datagram& datagram) noexcept {
  sockaddr_in from{};
  iovec vector{buffer.data(), buffer.size()};
  alignas(cmsghdr)
      std::uint8_t control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr message{};
  message.msg_name = &from;
  message.msg_namelen = sizeof(from);
  message.msg_iov = &vector;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof(control);
  const ssize_t received = ::recvmsg(descriptor_, &message, MSG_DONTWAIT);
  if (received < 0) {
    return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? ReceiveOutcome::empty
                                                                     : ReceiveOutcome::error;
  }
  datagram.size = static_cast<std::size_t>(received);
  datagram.truncated = (message.msg_flags & MSG_TRUNC) != 0;
  datagram.from = {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
  datagram.arrival_realtime_ns = realtime_ns();
  for (cmsghdr* header = CMSG_FIRSTHDR(&message); header != nullptr;
       header = CMSG_NXTHDR(&message, header)) {
    if (header->cmsg_level == SOL_SOCKET && header->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(header), sizeof(stamp));
      datagram.arrival_realtime_ns =
          static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
    } else if (header->cmsg_level == SOL_SOCKET && header->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&datagram.kernel_drops_total, CMSG_DATA(header),
                  sizeof(datagram.kernel_drops_total));
    }
  }
  return ReceiveOutcome::datagram;
}

bool UdpSocket::send_to(std::span<const std::uint8_t> bytes, const Ipv4Endpoint& to) noexcept {
  const sockaddr_in address = to_sockaddr(to);
  const ssize_t sent = ::sendto(descriptor_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                                reinterpret_cast<const sockaddr*>(&address), sizeof(address));
  return sent == static_cast<ssize_t>(bytes.size());
}

bool UdpSocket::wait_readable(double timeout_s) noexcept {
  pollfd entry{descriptor_, POLLIN, 0};
  const auto timeout_ns = static_cast<std::int64_t>(std::max(0.0, timeout_s) * 1e9);
  const timespec timeout{static_cast<time_t>(timeout_ns / 1'000'000'000),
                         static_cast<long>(timeout_ns % 1'000'000'000)};
  const int ready = ::ppoll(&entry, 1, &timeout, nullptr);
  return ready > 0 && (entry.revents & POLLIN) != 0;
}

Ipv4Endpoint UdpSocket::local_endpoint() const noexcept {
  sockaddr_in address{};
  socklen_t length = sizeof(address);
  if (::getsockname(descriptor_, reinterpret_cast<sockaddr*>(&address), &length) != 0) return {};
  return {ntohl(address.sin_addr.s_addr), ntohs(address.sin_port)};
}

std::int64_t monotonic_ns() noexcept {
  return clock_ns(CLOCK_MONOTONIC);
}
std::int64_t realtime_ns() noexcept {
  return clock_ns(CLOCK_REALTIME);
}

}  // namespace furrow::udp
