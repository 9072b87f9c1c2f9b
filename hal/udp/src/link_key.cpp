#include "furrow/udp/link_key.hpp"

#include <sodium.h>

namespace furrow::udp {

LinkKey::~LinkKey() {
  sodium_memzero(bytes_.data(), bytes_.size());
}

std::uint64_t new_session_nonce() noexcept {
  // sodium_init is idempotent and thread-safe; it seeds randombytes on first use.
  [[maybe_unused]] const int initialised = sodium_init();
  std::uint64_t nonce = 0;
  while (nonce == 0) randombytes_buf(&nonce, sizeof(nonce));
  return nonce;
}

}  // namespace furrow::udp
