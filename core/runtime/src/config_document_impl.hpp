#pragma once
// The state behind ConfigDocument, shared by the loader, the accessors and the validator.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "config_node.hpp"
#include "furrow/runtime/config.hpp"

namespace furrow::runtime {

struct ConfigDocument::Impl {
  std::filesystem::path path;          ///< The main file, as given.
  std::vector<std::string> files;      ///< Main file first, then its scenarios in order.
  std::vector<std::string> overrides;  ///< As given on the command line.
  config_detail::ConfigNode root;      ///< The merged tree (without `scenario`).

  /// The node at `dotted_key` ("" is the root), or null.
  const config_detail::ConfigNode* find(std::string_view dotted_key) const;
  /// The main file at 1:1.
  SourceLocation main_file_start() const { return SourceLocation{path.string(), 1, 1}; }
};

}  // namespace furrow::runtime
