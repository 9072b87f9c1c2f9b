#pragma once
// Outcome of a setup-time operation of this library (building a reference, loading or writing a
// CSV file): a value, or an error message meant for the user.

#include <string>
#include <utility>
#include <variant>

namespace furrow::reference {

template <class T>
class [[nodiscard]] Result {
 public:
  static Result success(T value) { return Result(std::in_place_index<0>, std::move(value)); }
  static Result failure(std::string message) {
    return Result(std::in_place_index<1>, std::move(message));
  }

  bool is_ok() const noexcept { return data_.index() == 0; }
  explicit operator bool() const noexcept { return is_ok(); }

  /// Precondition: is_ok().
  const T& value() const& { return std::get<0>(data_); }
  T& value() & { return std::get<0>(data_); }
  T&& value() && { return std::get<0>(std::move(data_)); }

  /// Empty when is_ok().
  const std::string& error() const noexcept {
    static const std::string kNone;
    return is_ok() ? kNone : *std::get_if<1>(&data_);
  }

 private:
  template <std::size_t I, class V>
  Result(std::in_place_index_t<I> index, V&& v) : data_(index, std::forward<V>(v)) {}
  std::variant<T, std::string> data_;
};

}  // namespace furrow::reference
