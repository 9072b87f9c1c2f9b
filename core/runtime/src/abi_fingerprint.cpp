// The SDK's own fingerprint, compiled into libfurrow_runtime so that code built elsewhere can
// compare its view against it (check_sdk_abi()).

#include "furrow/runtime/abi_fingerprint.hpp"

namespace furrow::runtime {

const char* sdk_abi_fingerprint() noexcept {
  return FURROW_ABI_FINGERPRINT;
}

}  // namespace furrow::runtime
