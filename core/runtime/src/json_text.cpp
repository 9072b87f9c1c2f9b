#include "json_text.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "furrow/text/text_format.hpp"

namespace furrow::runtime {

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string json_string(const std::string& value) {
  return furrow::text::quoted(value, furrow::text::QuoteStyle::json);
}

namespace {

/// A recursive-descent reader that keeps only what json_numeric_leaves reports. Depth is
/// bounded so a hostile file cannot exhaust the stack.
class LeafReader {
 public:
  explicit LeafReader(std::string_view text) : text_(text) {}

  bool read_document(std::vector<JsonLeaf>& leaves) {
    skip_blanks();
    if (!peek('{')) return false;
    if (!read_value("", leaves, 0)) return false;
    skip_blanks();
    return at_ == text_.size();
  }

 private:
  static constexpr int kMaxDepth = 64;

  bool read_value(const std::string& path, std::vector<JsonLeaf>& leaves, int depth) {
    skip_blanks();
    if (at_ >= text_.size() || depth > kMaxDepth) return false;
    const char c = text_[at_];
    if (c == '{') return read_object(path, leaves, depth);
    if (c == '[') return read_array(depth);
    if (c == '"') return read_string(nullptr);
    if (take_word("true")) return leaves.push_back({path, "1"}), true;
    if (take_word("false")) return leaves.push_back({path, "0"}), true;
    if (take_word("null")) return leaves.push_back({path, ""}), true;
    return read_number(path, leaves);
  }

  bool read_object(const std::string& path, std::vector<JsonLeaf>& leaves, int depth) {
    ++at_;  // '{'
    skip_blanks();
    if (take('}')) return true;
    do {
      skip_blanks();
      std::string key;
      if (!read_string(&key)) return false;
      skip_blanks();
      if (!take(':')) return false;
      if (!read_value(path.empty() ? key : path + "." + key, leaves, depth + 1)) return false;
      skip_blanks();
    } while (take(','));
    return take('}');
  }

  bool read_array(int depth) {
    ++at_;  // '['
    skip_blanks();
    if (take(']')) return true;
    std::vector<JsonLeaf> ignored;
    do {
      if (!read_value("", ignored, depth + 1)) return false;
      skip_blanks();
    } while (take(','));
    return take(']');
  }

  bool read_string(std::string* out) {
    if (!take('"')) return false;
    while (at_ < text_.size() && text_[at_] != '"') {
      char c = text_[at_++];
      if (c == '\\') {
        if (at_ >= text_.size()) return false;
        c = text_[at_++];
        if (c == 'u') {
          at_ += 4;  // Keys furrow writes are ASCII; the escape is kept out of the key.
          continue;
        }
        c = c == 'n' ? '\n' : c == 't' ? '\t' : c;
      }
      if (out) *out += c;
    }
    return take('"');
  }

  bool read_number(const std::string& path, std::vector<JsonLeaf>& leaves) {
    const std::size_t begin = at_;
    while (at_ < text_.size() &&
           (std::isdigit(static_cast<unsigned char>(text_[at_])) ||
            std::string_view("+-.eE").find(text_[at_]) != std::string_view::npos)) {
      ++at_;
    }
    if (at_ == begin) return false;
    leaves.push_back({path, std::string(text_.substr(begin, at_ - begin))});
    return true;
  }

  void skip_blanks() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  bool peek(char c) const { return at_ < text_.size() && text_[at_] == c; }
  bool take(char c) {
    if (!peek(c)) return false;
    ++at_;
    return true;
  }
  bool take_word(std::string_view word) {
    if (text_.substr(at_, word.size()) != word) return false;
    at_ += word.size();
    return true;
  }

  std::string_view text_;
  std::size_t at_ = 0;
};

}  // namespace

std::optional<std::vector<JsonLeaf>> json_numeric_leaves(std::string_view text) {
  std::vector<JsonLeaf> leaves;
  LeafReader reader(text);
  if (!reader.read_document(leaves)) return std::nullopt;
  return leaves;
}

}  // namespace furrow::runtime
