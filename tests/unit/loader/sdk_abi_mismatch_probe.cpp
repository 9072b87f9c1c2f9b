// A program built with one ABI setting other than the SDK's (tests/unit/loader/CMakeLists.txt
// compiles it once per setting). It passes only when check_sdk_abi() refuses it with a message
// naming the differing part, FURROW_EXPECTED_PART, as its own compiler sees it.

#include <cstdio>
#include <cstring>

#include "furrow/runtime/abi_fingerprint.hpp"

int main() {
  const furrow::runtime::Status status = furrow::runtime::check_sdk_abi();
  if (status) {
    std::fprintf(stderr, "check_sdk_abi() accepted \"%s\"\n", FURROW_ABI_FINGERPRINT);
    return 1;
  }
  if (std::strstr(status.message().c_str(), FURROW_EXPECTED_PART) == nullptr) {
    std::fprintf(stderr, "the refusal does not name %s: %s\n", FURROW_EXPECTED_PART,
                 status.message().c_str());
    return 1;
  }
  std::printf("%s\n", status.message().c_str());
  return 0;
}
