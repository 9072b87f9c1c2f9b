#pragma once
// The `key_file` / `insecure` pair that both ends of the link take (the udp driver's
// [hardware] table, the emulator's [emulator] table and its --key / --insecure flags):
// version 2 with the key in `key_file`, or version 1 when `insecure = true` and no key.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/status.hpp"
#include "furrow/udp/link_key.hpp"

namespace furrow::udp {

/// What the link runs: a key (version 2) or none (version 1, insecure).
struct LinkSecurity {
  std::optional<LinkKey> key;
  bool insecure() const noexcept { return !key.has_value(); }
};

/// Adds `key_file` (string, default "") and `insecure` (boolean, default false) to `schema`.
void add_link_security_parameters(runtime::ParameterSchema& schema);

/// Loads the key (or selects v1); the error names `<prefix>key_file` or `<prefix>insecure`.
runtime::Status read_link_security(const std::filesystem::path& key_file, bool insecure,
                                   const std::string& prefix, LinkSecurity& security);
/// The same from a table's `key_file` (relative to `config_directory`) and `insecure`.
runtime::Status read_link_security(const runtime::ParameterSet& values,
                                   const std::filesystem::path& config_directory,
                                   const std::string& prefix, LinkSecurity& security);

/// Loads a key file: exactly 32 bytes, a regular file with no group or other permissions.
runtime::Status load_link_key(const std::filesystem::path& file, LinkKey& key);

/// Writes 32 random bytes (libsodium) to a new file created with mode 0600; refuses to
/// overwrite an existing file.
runtime::Status generate_link_key_file(const std::filesystem::path& file);

/// The warning printed when a side of the link starts without authentication.
std::string insecure_link_warning(const std::string& who);

}  // namespace furrow::udp
