#pragma once
// Writes the merged tree back as TOML text, in document order, with reals in their shortest
// round-trip form (TOML++'s writer prints 17 significant digits: 0.029999999999999999).

#include <string>

#include "config_node.hpp"

namespace furrow::runtime::config_detail {

/// `root` (a table) as a TOML document that parses back to the same tree.
std::string render_toml(const ConfigNode& root);
/// One value as TOML inline text (`1.2`, `"drawbar"`, `[{ mu = 0.7 }]`).
std::string render_inline_value(const ConfigNode& node);

}  // namespace furrow::runtime::config_detail
