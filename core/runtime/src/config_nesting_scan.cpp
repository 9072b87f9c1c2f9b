#include "config_nesting_scan.hpp"

#include <vector>

namespace furrow::runtime::config_detail {
namespace {

class NestingScanner {
 public:
  NestingScanner(std::string_view text, int max_depth) : text_(text), max_depth_(max_depth) {}

  std::optional<NestingViolation> run() {
    while (pos_ < text_.size() && !violation_) statement();
    return violation_;
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }
  char peek(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }

  void skip_blank() {
    while (!at_end() && (peek() == ' ' || peek() == '\t')) ++pos_;
  }
  void skip_to_line_end() {
    while (!at_end() && peek() != '\n') ++pos_;
  }

  // Skips a basic, literal or multi-line string starting at pos_ (a quote).
  void skip_string() {
    const char quote = peek();
    const bool multi_line = peek(1) == quote && peek(2) == quote;
    pos_ += multi_line ? 3 : 1;
    while (!at_end()) {
      const char c = peek();
      if (c == '\\' && quote == '"') {
        pos_ += 2;
        continue;
      }
      if (!multi_line && c == '\n') return;  // Unterminated: the parser will say so.
      if (c == quote && (!multi_line || (peek(1) == quote && peek(2) == quote))) {
        pos_ += multi_line ? 3 : 1;
        // A multi-line string may end in up to two extra quotes that belong to its content.
        for (int extra = 0; multi_line && extra < 2 && peek() == quote; ++extra) ++pos_;
        return;
      }
      ++pos_;
    }
  }

  // Scans a (dotted) key up to '=', ']', '}', ',' or the line end; returns its part count.
  int key_parts() {
    int parts = 1;
    while (!at_end()) {
      const char c = peek();
      if (c == '=' || c == ']' || c == '}' || c == ',' || c == '\n' || c == '#') break;
      if (c == '"' || c == '\'') {
        skip_string();
        continue;
      }
      if (c == '.') ++parts;
      ++pos_;
    }
    return parts;
  }

  void check(int depth, std::size_t offset) {
    if (depth > max_depth_ && !violation_) violation_ = NestingViolation{offset, depth};
  }

  void statement() {
    skip_blank();
    if (at_end()) return;
    const char c = peek();
    if (c == '\n' || c == '\r') {
      ++pos_;
      return;
    }
    if (c == '#') {
      skip_to_line_end();
      return;
    }
    if (c == '[') {
      const std::size_t start = pos_;
      pos_ += peek(1) == '[' ? 2 : 1;
      header_depth_ = key_parts();
      check(header_depth_, start);
      skip_to_line_end();
      return;
    }
    const std::size_t start = pos_;
    const int depth = header_depth_ + key_parts();
    check(depth, start);
    if (peek() != '=') {
      skip_to_line_end();
      return;
    }
    ++pos_;
    value(depth);
  }

  // Scans one value (with nested arrays and inline tables) whose own depth is `depth`.
  void value(int depth) {
    struct Frame {
      bool inline_table;
      int depth;  // Depth of the container itself.
    };
    std::vector<Frame> frames;
    auto current_depth = [&] { return frames.empty() ? depth : frames.back().depth; };
    auto enter_inline_key = [&] {
      skip_blank();
      const std::size_t start = pos_;
      const int key_depth = frames.back().depth + key_parts();
      check(key_depth, start);
      if (peek() == '=') ++pos_;
      // The value of this member nests relative to the key's depth.
      member_depth_ = key_depth;
    };
    member_depth_ = depth;
    while (!at_end() && !violation_) {
      const char c = peek();
      if (c == '"' || c == '\'') {
        skip_string();
      } else if (c == '#') {
        skip_to_line_end();
      } else if (c == '\n') {
        if (frames.empty()) return;
        ++pos_;
      } else if (c == '[') {
        const int container_depth =
            frames.empty() || frames.back().inline_table ? member_depth_ : current_depth() + 1;
        check(container_depth, pos_);
        frames.push_back(Frame{false, container_depth});
        ++pos_;
      } else if (c == '{') {
        const int container_depth =
            frames.empty() || frames.back().inline_table ? member_depth_ : current_depth() + 1;
        check(container_depth, pos_);
        frames.push_back(Frame{true, container_depth});
        ++pos_;
        enter_inline_key();
      } else if (c == ',') {
        ++pos_;
        if (!frames.empty() && frames.back().inline_table) enter_inline_key();
      } else if (c == ']' || c == '}') {
        ++pos_;
        if (frames.empty()) return;  // Stray closer: invalid, the parser reports it.
        frames.pop_back();
        if (frames.empty()) return;
        if (frames.back().inline_table) member_depth_ = frames.back().depth;
      } else {
        ++pos_;
      }
    }
  }

  std::string_view text_;
  int max_depth_;
  std::size_t pos_ = 0;
  int header_depth_ = 0;
  int member_depth_ = 0;
  std::optional<NestingViolation> violation_;
};

}  // namespace

std::optional<NestingViolation> find_excessive_nesting(std::string_view text, int max_depth) {
  return NestingScanner(text, max_depth).run();
}

}  // namespace furrow::runtime::config_detail
