#pragma once
// The link key shared by the core and the gateway: 32 secret bytes (crypto_auth_KEYBYTES),
// wiped when the holder goes away. Loading and generating key files is key_file.hpp.

#include <array>
#include <cstddef>
#include <cstdint>

namespace furrow::udp {

inline constexpr std::size_t kLinkKeySize = 32;

class LinkKey {
 public:
  LinkKey() noexcept = default;
  explicit LinkKey(const std::array<std::uint8_t, kLinkKeySize>& bytes) noexcept : bytes_(bytes) {}
  LinkKey(const LinkKey&) noexcept = default;
  LinkKey& operator=(const LinkKey&) noexcept = default;
  ~LinkKey();

  const std::uint8_t* data() const noexcept { return bytes_.data(); }
  std::array<std::uint8_t, kLinkKeySize>& bytes() noexcept { return bytes_; }

 private:
  std::array<std::uint8_t, kLinkKeySize> bytes_{};
};

/// A random session nonce from libsodium, never 0 (0 means "no session" on the wire).
std::uint64_t new_session_nonce() noexcept;

}  // namespace furrow::udp
