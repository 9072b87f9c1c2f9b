// ConfigDocument's accessors, its TOML rendering, and ConfigError's text.
#include <sstream>
#include <system_error>

#include "config_document_impl.hpp"
#include "config_node.hpp"
#include "config_override.hpp"
#include "config_toml_writer.hpp"

namespace furrow::runtime {

using config_detail::ConfigNode;

std::string ConfigError::to_string() const {
  std::string text = where.file;
  if (where.line > 0) {
    text += ':' + std::to_string(where.line);
    if (where.column > 0) text += ':' + std::to_string(where.column);
  }
  text += ": ";
  if (!key_path.empty()) text += key_path + ": ";
  return text + message;
}

const ConfigNode* ConfigDocument::Impl::find(std::string_view dotted_key) const {
  const ConfigNode* node = &root;
  if (dotted_key.empty()) return node;
  for (const std::string_view part : config_detail::split_dotted(dotted_key)) {
    if (!node->is_table()) return nullptr;
    node = node->find(part);
    if (node == nullptr) return nullptr;
  }
  return node;
}

ConfigDocument::ConfigDocument(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ConfigDocument::~ConfigDocument() = default;

const std::filesystem::path& ConfigDocument::path() const noexcept {
  return impl_->path;
}

const std::vector<std::string>& ConfigDocument::files() const noexcept {
  return impl_->files;
}

bool ConfigDocument::contains(std::string_view dotted_key) const {
  return impl_->find(dotted_key) != nullptr;
}

bool ConfigDocument::is_table(std::string_view dotted_key) const {
  const ConfigNode* node = impl_->find(dotted_key);
  return node != nullptr && node->is_table();
}

std::optional<std::string> ConfigDocument::string_at(std::string_view dotted_key) const {
  const ConfigNode* node = impl_->find(dotted_key);
  if (node == nullptr || node->kind != config_detail::NodeKind::string) return std::nullopt;
  return node->string_value;
}

SourceLocation ConfigDocument::location_of(std::string_view dotted_key) const {
  const ConfigNode* node = impl_->find(dotted_key);
  if (node == nullptr || dotted_key.empty()) return impl_->main_file_start();
  return node->key_location;
}

std::filesystem::path ConfigDocument::directory_of(std::string_view dotted_key) const {
  const SourceLocation where = location_of(dotted_key);
  if (where.file == config_detail::kCommandLine) {
    // Paths given with --set are relative to where the command runs.
    std::error_code error;
    std::filesystem::path working_directory = std::filesystem::current_path(error);
    return error ? std::filesystem::path(".") : working_directory;
  }
  std::filesystem::path directory = std::filesystem::path(where.file).parent_path();
  return directory.empty() ? std::filesystem::path(".") : directory;
}

const ConfigNode& ConfigDocument::tree() const noexcept {
  return impl_->root;
}

std::string ConfigDocument::to_toml() const {
  // Provenance as comments; control characters would end a comment line early.
  auto comment_safe = [](std::string text) {
    for (char& c : text) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    }
    return text;
  };
  std::ostringstream out;
  out << "# Merged configuration from: ";
  for (std::size_t i = 0; i < impl_->files.size(); ++i) {
    out << (i ? ", " : "") << comment_safe(impl_->files[i]);
  }
  out << '\n';
  for (const std::string& override_text : impl_->overrides) {
    out << "# --set " << comment_safe(override_text) << '\n';
  }
  out << '\n' << config_detail::render_toml(impl_->root);
  return out.str();
}

}  // namespace furrow::runtime
