#include "furrow/udp/link_security.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <string.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "furrow/runtime/secret_file.hpp"

namespace furrow::udp {

using runtime::ParameterSet;
using runtime::ParameterType;
using runtime::Status;

void add_link_security_parameters(runtime::ParameterSchema& schema) {
  schema.add({.key = "key_file",
              .type = ParameterType::string,
              .default_value = std::string(""),
              .doc = "Link key for wire protocol v2 (32 bytes, mode 0600; relative to the config "
                     "file's directory); required unless insecure = true"});
  schema.add({.key = "insecure",
              .type = ParameterType::boolean,
              .default_value = false,
              .doc = "true: wire protocol v1, no authentication (anyone on the network can forge "
                     "packets); only without key_file"});
}

Status load_link_key(const std::filesystem::path& file, LinkKey& key) {
  Status status = runtime::read_secret_file(file, key.bytes());
  if (!status && !std::filesystem::exists(file)) {
    return Status::error(status.message() +
                         "; generate one with: furrow-vehicle-emulator --generate-key " +
                         file.string());
  }
  return status;
}

Status read_link_security(const std::filesystem::path& key_file, bool insecure,
                          const std::string& prefix, LinkSecurity& security) {
  security.key.reset();
  if (insecure) {
    if (!key_file.empty()) {
      return Status::error(prefix +
                           "insecure: true turns authentication off, but key_file is also "
                           "given; remove one of them (key_file = \"\" for v1)");
    }
    return Status::ok();
  }
  if (key_file.empty()) {
    return Status::error(prefix +
                         "key_file: missing: wire protocol v2 authenticates every packet with "
                         "a shared key file (or set insecure = true for the unauthenticated v1)");
  }
  LinkKey key;
  if (Status status = load_link_key(key_file, key); !status) {
    return Status::error(prefix + "key_file: " + status.message());
  }
  security.key = key;
  return Status::ok();
}

Status read_link_security(const ParameterSet& values, const std::filesystem::path& config_directory,
                          const std::string& prefix, LinkSecurity& security) {
  const std::string& key_file = values.string("key_file");
  return read_link_security(key_file.empty() ? std::filesystem::path()
                                             : runtime::resolve_against(key_file, config_directory),
                            values.boolean("insecure"), prefix, security);
}

Status generate_link_key_file(const std::filesystem::path& file) {
  if (sodium_init() < 0) return Status::error("libsodium could not be initialised");
  LinkKey key;
  randombytes_buf(key.bytes().data(), key.bytes().size());
  const int descriptor =
      ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (descriptor < 0) {
    return Status::error(file.string() + ": cannot create: " + std::strerror(errno) +
                         (errno == EEXIST ? " (an existing key is never overwritten)" : ""));
  }
  const ssize_t written = ::write(descriptor, key.data(), kLinkKeySize);
  const bool closed = ::close(descriptor) == 0;
  if (written != static_cast<ssize_t>(kLinkKeySize) || !closed) {
    ::unlink(file.c_str());
    return Status::error(file.string() + ": cannot write the key");
  }
  return Status::ok();
}

std::string insecure_link_warning(const std::string& who) {
  return who +
         ": WARNING: insecure = true: wire protocol v1, packets are not authenticated; anyone "
         "who can reach this network can forge sensor data and commands";
}

}  // namespace furrow::udp
