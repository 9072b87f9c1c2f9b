#include "config_toml_writer.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include "config_text.hpp"
#include "furrow/text/text_format.hpp"

namespace furrow::runtime::config_detail {
namespace {

std::string key_text(const std::string& key) {
  return is_bare_key(key) ? key : config_detail::quoted(key);
}

std::string path_text(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key_text(key) : prefix + "." + key_text(key);
}

bool is_table_array(const ConfigNode& node) {
  return node.kind == NodeKind::array && !node.children.empty() &&
         std::all_of(node.children.begin(), node.children.end(),
                     [](const ConfigNode& element) { return element.is_table(); });
}

std::string real_text(double value) {
  return furrow::text::number_text(value, furrow::text::NumberStyle::toml);
}

template <class T>
std::string streamed(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string inline_value(const ConfigNode& node) {
  switch (node.kind) {
    case NodeKind::boolean:
      return node.boolean_value ? "true" : "false";
    case NodeKind::integer:
      return number_text(node.integer_value);
    case NodeKind::real:
      return real_text(node.real_value);
    case NodeKind::string:
      return config_detail::quoted(node.string_value);
    case NodeKind::date:
      return streamed(node.date_value);
    case NodeKind::time:
      return streamed(node.time_value);
    case NodeKind::date_time:
      return streamed(node.date_time_value);
    case NodeKind::array: {
      std::string text = "[";
      for (std::size_t i = 0; i < node.children.size(); ++i) {
        text += (i ? ", " : "") + inline_value(node.children[i]);
      }
      return text + "]";
    }
    case NodeKind::table: {
      if (node.children.empty()) return "{}";
      std::string text = "{ ";
      for (std::size_t i = 0; i < node.children.size(); ++i) {
        const ConfigNode& member = node.children[i];
        text += (i ? ", " : "") + key_text(member.key) + " = " + inline_value(member);
      }
      return text + " }";
    }
  }
  return "";
}

// Writes the members of `table` (whose header, if any, is already written): plain values
// first, as TOML requires, then sub-tables and arrays of tables under their own headers.
void write_table(std::ostringstream& out, const ConfigNode& table, const std::string& path) {
  for (const ConfigNode& member : table.children) {
    if (member.is_table() || is_table_array(member)) continue;
    out << key_text(member.key) << " = " << inline_value(member) << '\n';
  }
  for (const ConfigNode& member : table.children) {
    const std::string member_path = path_text(path, member.key);
    if (member.is_table()) {
      out << "\n[" << member_path << "]\n";
      write_table(out, member, member_path);
    } else if (is_table_array(member)) {
      for (const ConfigNode& element : member.children) {
        out << "\n[[" << member_path << "]]\n";
        write_table(out, element, member_path);
      }
    }
  }
}

}  // namespace

std::string render_inline_value(const ConfigNode& node) {
  return inline_value(node);
}

std::string render_toml(const ConfigNode& root) {
  std::ostringstream out;
  write_table(out, root, "");
  std::string text = std::move(out).str();
  if (!text.empty() && text.front() == '\n')
    text.erase(0, 1);  // No blank line before the first header.
  return text;
}

}  // namespace furrow::runtime::config_detail
