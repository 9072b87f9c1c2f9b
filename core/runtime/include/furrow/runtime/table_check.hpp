#pragma once
// A plugin's check of its whole validated table, for what the schema's per-key rules cannot
// express: keys that depend on each other, a file a parameter names. A plugin exports one
// with FURROW_PLUGIN_TABLE_CHECK(function); `furrow check` and `furrow run` both call it
// after the table passed its schema, so what configure() would refuse is refused up front,
// with the config's file:line:col. Optional: a plugin without one exports nothing more.

#include <boost/dll/alias.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "furrow/runtime/parameters.hpp"

namespace furrow::runtime {

/// One problem: the key (relative to the plugin's table) and what is wrong with it.
struct ParameterIssue {
  std::string key;
  std::string message;
};

/// Relative paths resolve against `config_directory`, the directory of the config file given
/// on the command line (what the plugin sees as PluginContext::config_directory).
using TableCheckFunction = std::vector<ParameterIssue>(
    const ParameterSet& values, const std::filesystem::path& config_directory);

inline constexpr const char* kTableCheckSymbol = "furrow_plugin_table_check";

}  // namespace furrow::runtime

/// Exports `function` (a TableCheckFunction) as the plugin's table check.
#define FURROW_PLUGIN_TABLE_CHECK(function) BOOST_DLL_ALIAS(function, furrow_plugin_table_check)
