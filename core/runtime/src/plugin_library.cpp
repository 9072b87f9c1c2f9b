// PluginLibrary: opens one library with Boost.DLL and validates its descriptor before any
// other field of it is read.

#include <boost/dll/shared_library.hpp>
#include <boost/system/system_error.hpp>
#include <cstring>
#include <string>
#include <system_error>
#include <utility>

#include "furrow/runtime/plugin_loader.hpp"
#include "plugin_loader_text.hpp"

namespace furrow::runtime {

struct PluginLibrary::Impl {
  boost::dll::shared_library library;
};

namespace {

constexpr const char* kRebuildAdvice = "; rebuild the plugin against this SDK";

LoadError error(LoadErrorKind kind, std::string message) {
  return {kind, std::move(message)};
}

/// Boost.DLL wraps the dynamic loader's own message as
/// "<context> (dlerror system message: <text>): <error code text>"; the <text> part is what a
/// user needs. Falls back to the whole message when the wording differs.
std::string dynamic_loader_message(const boost::system::system_error& failure) {
  const std::string what = failure.what();
  constexpr std::string_view kOpening = "(dlerror system message: ";
  const std::string closing = "): " + failure.code().message();
  const auto begin = what.find(kOpening);
  if (begin == std::string::npos || what.size() < closing.size() ||
      what.compare(what.size() - closing.size(), closing.size(), closing) != 0) {
    return what;
  }
  const auto text_begin = begin + kOpening.size();
  const auto text_end = what.size() - closing.size();
  if (text_end <= text_begin) return what;
  return what.substr(text_begin, text_end - text_begin);
}

bool is_known_kind(PluginKind kind) {
  return kind == PluginKind::estimator || kind == PluginKind::controller ||
         kind == PluginKind::hardware;
}

/// The ABI handshake: only struct_size is read before it is known to match, and only the
/// three ABI fields are read before all of them match.
std::optional<LoadError> check_abi(const PluginDescriptor& descriptor, const std::string& file) {
  if (descriptor.struct_size != sizeof(PluginDescriptor)) {
    return error(LoadErrorKind::abi_mismatch,
                 file + ": ABI mismatch: plugin descriptor is " +
                     std::to_string(descriptor.struct_size) + " bytes but this furrow's is " +
                     std::to_string(sizeof(PluginDescriptor)) + " bytes" + kRebuildAdvice);
  }
  if (descriptor.abi_version != kAbiVersion) {
    return error(LoadErrorKind::abi_mismatch,
                 file + ": ABI mismatch: plugin built for ABI version " +
                     std::to_string(descriptor.abi_version) + " but this furrow is ABI version " +
                     std::to_string(kAbiVersion) + kRebuildAdvice);
  }
  if (descriptor.abi_fingerprint == nullptr) {
    return error(LoadErrorKind::bad_descriptor,
                 file + ": invalid plugin descriptor: abi_fingerprint is null (expected " +
                     detail::quoted(kAbiFingerprint) + ")");
  }
  if (std::strcmp(descriptor.abi_fingerprint, kAbiFingerprint) != 0) {
    return error(LoadErrorKind::abi_mismatch, file + ": ABI mismatch: plugin built for " +
                                                  detail::quoted(descriptor.abi_fingerprint) +
                                                  " but this furrow is " +
                                                  detail::quoted(kAbiFingerprint) + kRebuildAdvice);
  }
  return std::nullopt;
}

std::optional<LoadError> check_fields(const PluginDescriptor& descriptor, const std::string& file) {
  const auto invalid = [&file](const std::string& what) {
    return error(LoadErrorKind::bad_descriptor, file + ": invalid plugin descriptor: " + what);
  };
  if (descriptor.type_name == nullptr || descriptor.type_name[0] == '\0') {
    return invalid("type_name is null or empty (expected the plugin's type, e.g. \"ekf\")");
  }
  const std::string type = detail::quoted(descriptor.type_name);
  if (!is_known_kind(descriptor.kind)) {
    return invalid("plugin " + type + " declares unknown kind " +
                   std::to_string(static_cast<std::uint32_t>(descriptor.kind)) +
                   " (expected estimator, controller or hardware)");
  }
  if (descriptor.version == nullptr) return invalid("plugin " + type + " has a null version");
  if (descriptor.summary == nullptr) return invalid("plugin " + type + " has a null summary");
  if (descriptor.schema == nullptr) {
    return invalid("plugin " + type + " has no schema() function");
  }
  if (descriptor.create == nullptr) {
    return invalid("plugin " + type + " has no create() function");
  }
  if (descriptor.destroy == nullptr) {
    return invalid("plugin " + type + " has no destroy() function");
  }
  return std::nullopt;
}

/// The descriptor's schema(), called once and guarded: the plugin's code may throw.
LoadResult<ParameterSchema> read_schema(const PluginDescriptor& descriptor,
                                        const std::string& file) {
  const auto failed = [&](const std::string& reason) {
    return error(
        LoadErrorKind::bad_descriptor,
        file + ": plugin " + detail::quoted(descriptor.type_name) + ": schema() threw " + reason);
  };
  try {
    return descriptor.schema();
  } catch (const std::exception& failure) {
    return failed(std::string("\"") + failure.what() + "\"");
  } catch (...) {
    return failed("an unknown exception (not derived from std::exception)");
  }
}

}  // namespace

std::string_view load_error_kind_name(LoadErrorKind kind) noexcept {
  switch (kind) {
    case LoadErrorKind::not_found:
      return "not_found";
    case LoadErrorKind::open_failed:
      return "open_failed";
    case LoadErrorKind::not_a_plugin:
      return "not_a_plugin";
    case LoadErrorKind::abi_mismatch:
      return "abi_mismatch";
    case LoadErrorKind::wrong_kind:
      return "wrong_kind";
    case LoadErrorKind::create_failed:
      return "create_failed";
    case LoadErrorKind::type_mismatch:
      return "type_mismatch";
    case LoadErrorKind::bad_descriptor:
      return "bad_descriptor";
  }
  return "unknown";
}

LoadResult<std::shared_ptr<const PluginLibrary>> PluginLibrary::open(
    const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path absolute_path = std::filesystem::absolute(path, ec);
  const std::filesystem::path& file_path = ec ? path : absolute_path;
  const std::string file = file_path.string();

  const auto status = std::filesystem::status(file_path, ec);
  if (!std::filesystem::exists(status)) {
    return error(LoadErrorKind::not_found, "plugin library " + file + " not found");
  }
  if (!std::filesystem::is_regular_file(status)) {
    return error(LoadErrorKind::open_failed,
                 file + ": cannot open plugin library: not a regular file");
  }

  auto impl = std::make_unique<Impl>();
  try {
    impl->library.load(boost::dll::fs::path(file),
                       boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
  } catch (const boost::system::system_error& failure) {
    return error(LoadErrorKind::open_failed,
                 file + ": cannot open plugin library: " + dynamic_loader_message(failure));
  } catch (const std::exception& failure) {
    return error(LoadErrorKind::open_failed,
                 file + ": cannot open plugin library: " + failure.what());
  }

  if (!impl->library.has(kDescriptorSymbol)) {
    return error(LoadErrorKind::not_a_plugin,
                 file + ": not a furrow plugin: it exports no " + kDescriptorSymbol +
                     " (a plugin declares itself with FURROW_PLUGIN(...))");
  }

  const PluginDescriptor* descriptor = nullptr;
  try {
    descriptor = impl->library.get_alias<DescriptorFunction>(kDescriptorSymbol)();
  } catch (const std::exception& failure) {
    return error(LoadErrorKind::bad_descriptor,
                 file + ": reading the plugin descriptor failed: " + failure.what());
  } catch (...) {
    return error(LoadErrorKind::bad_descriptor,
                 file + ": reading the plugin descriptor failed: unknown exception");
  }
  if (descriptor == nullptr) {
    return error(LoadErrorKind::bad_descriptor,
                 file + ": invalid plugin descriptor: " + kDescriptorSymbol + "() returned null");
  }
  if (auto abi_error = check_abi(*descriptor, file)) return std::move(*abi_error);
  if (auto field_error = check_fields(*descriptor, file)) return std::move(*field_error);
  auto schema = read_schema(*descriptor, file);
  if (!schema) return schema.error();

  return std::shared_ptr<const PluginLibrary>(
      new PluginLibrary(std::move(impl), descriptor, std::move(schema.value()), file_path));
}

PluginLibrary::PluginLibrary(std::unique_ptr<Impl> impl, const PluginDescriptor* descriptor,
                             ParameterSchema schema, std::filesystem::path path)
    : impl_(std::move(impl)),
      descriptor_(descriptor),
      schema_(std::move(schema)),
      path_(std::move(path)) {}

PluginLibrary::~PluginLibrary() = default;

PluginInfo PluginLibrary::info() const {
  return PluginInfo{descriptor_->type_name, descriptor_->kind, descriptor_->version,
                    descriptor_->summary, path_};
}

}  // namespace furrow::runtime
