#include "furrow/runtime/secret_file.hpp"

#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace furrow::runtime {

namespace {

std::string octal_mode(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof(text), "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

/// Closes the descriptor on every path out of read_secret_file.
struct Descriptor {
  int value = -1;
  ~Descriptor() {
    if (value >= 0) ::close(value);
  }
};

Status check_opened(int descriptor, const std::string& name, std::size_t size) {
  struct stat info {};
  if (::fstat(descriptor, &info) != 0) {
    return Status::error(name + ": cannot stat: " + std::strerror(errno));
  }
  if (!S_ISREG(info.st_mode)) return Status::error(name + ": not a regular file");
  if ((info.st_mode & 077) != 0) {
    return Status::error(name + ": readable or writable by group or others (mode " +
                         octal_mode(info.st_mode) + "); a key must be private: chmod 600 " + name);
  }
  if (static_cast<std::size_t>(info.st_size) != size) {
    return Status::error(name + ": " + std::to_string(info.st_size) + " bytes, expected " +
                         std::to_string(size) + " (a key of " + std::to_string(size) +
                         " random bytes)");
  }
  return Status::ok();
}

Status read_all(int descriptor, const std::string& name, std::span<std::uint8_t> secret) {
  std::size_t done = 0;
  while (done < secret.size()) {
    const ssize_t got = ::read(descriptor, secret.data() + done, secret.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      return Status::error(name + ": cannot read " + std::to_string(secret.size()) + " bytes" +
                           (got < 0 ? std::string(": ") + std::strerror(errno) : ""));
    }
    done += static_cast<std::size_t>(got);
  }
  return Status::ok();
}

}  // namespace

std::filesystem::path resolve_against(const std::filesystem::path& file,
                                      const std::filesystem::path& base_directory) {
  if (file.is_absolute() || base_directory.empty()) return file;
  return (base_directory / file).lexically_normal();
}

Status read_secret_file(const std::filesystem::path& file, std::span<std::uint8_t> secret) {
  const std::string name = file.string();
  Descriptor descriptor{::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK)};
  Status status = descriptor.value >= 0
                      ? check_opened(descriptor.value, name, secret.size())
                      : Status::error(name + ": cannot open: " + std::strerror(errno));
  if (status) status = read_all(descriptor.value, name, secret);
  if (!status) ::explicit_bzero(secret.data(), secret.size());
  return status;
}

}  // namespace furrow::runtime
