#pragma once
// Outcomes of plugin calls. Setup returns a Status that can carry any message; the tick path
// returns a TickStatus whose message is a string literal, so producing one never allocates.

#include <string>
#include <string_view>
#include <utility>

namespace furrow::runtime {

/// Result of a setup call (configure, activate). Allocation is allowed here.
class [[nodiscard]] Status {
 public:
  static Status ok() { return Status(true, {}); }
  static Status error(std::string message) { return Status(false, std::move(message)); }

  bool is_ok() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const std::string& message() const noexcept { return message_; }

 private:
  Status(bool ok, std::string message) : ok_(ok), message_(std::move(message)) {}
  bool ok_;
  std::string message_;
};

enum class TickCode : int {
  ok = 0,        ///< Result is good.
  degraded = 1,  ///< Result is usable, with a warning (e.g. solver hit its iteration limit).
  failed = 2,    ///< Result must not be used; the core applies the fallback.
};

/// Result of a tick-path call (read, feedback, prepare, write). Never allocates.
struct [[nodiscard]] TickStatus {
  TickCode code = TickCode::ok;
  /// A string literal (static storage), e.g. "qp infeasible". Empty when ok.
  std::string_view message{};

  static constexpr TickStatus ok() noexcept { return {TickCode::ok, {}}; }
  static constexpr TickStatus degraded(std::string_view literal) noexcept {
    return {TickCode::degraded, literal};
  }
  static constexpr TickStatus failed(std::string_view literal) noexcept {
    return {TickCode::failed, literal};
  }
  constexpr bool usable() const noexcept { return code != TickCode::failed; }
};

}  // namespace furrow::runtime
