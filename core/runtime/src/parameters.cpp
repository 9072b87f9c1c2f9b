#include "furrow/runtime/parameters.hpp"

#include <stdexcept>

#include "config_text.hpp"
#include "furrow/text/text_format.hpp"

namespace furrow::runtime {

std::string_view parameter_type_name(ParameterType type) noexcept {
  switch (type) {
    case ParameterType::boolean:
      return "boolean";
    case ParameterType::integer:
      return "integer";
    case ParameterType::real:
      return "real";
    case ParameterType::string:
      return "string";
    case ParameterType::real_array:
      return "array of reals";
    case ParameterType::table_array:
      return "array of tables";
  }
  return "unknown";
}

ParameterSchema& ParameterSchema::add(ParameterSpec spec) {
  if (find(spec.key) != nullptr) {
    throw std::invalid_argument("parameter '" + spec.key + "' declared twice");
  }
  if (spec.type == ParameterType::table_array && !spec.element_schema) {
    throw std::invalid_argument("parameter '" + spec.key +
                                "' is an array of tables without an element schema");
  }
  specs_.push_back(std::move(spec));
  return *this;
}

const ParameterSpec* ParameterSchema::find(std::string_view key) const noexcept {
  for (const auto& spec : specs_) {
    if (spec.key == key) return &spec;
  }
  return nullptr;
}

void ParameterSet::set(std::string key, ParameterValue value) {
  values_.insert_or_assign(std::move(key), std::move(value));
}

bool ParameterSet::contains(std::string_view key) const noexcept {
  return values_.find(key) != values_.end();
}

const ParameterValue& ParameterSet::at(std::string_view key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) {
    throw std::out_of_range("parameter '" + std::string(key) + "' is not set");
  }
  return it->second;
}

namespace {
template <class T>
const T& get_as(const ParameterValue& value, std::string_view key, std::string_view expected) {
  if (const T* typed = std::get_if<T>(&value)) return *typed;
  throw std::out_of_range("parameter '" + std::string(key) + "' is not a " + std::string(expected));
}
}  // namespace

bool ParameterSet::boolean(std::string_view key) const {
  return get_as<bool>(at(key), key, "boolean");
}

std::int64_t ParameterSet::integer(std::string_view key) const {
  return get_as<std::int64_t>(at(key), key, "integer");
}

double ParameterSet::real(std::string_view key) const {
  const ParameterValue& value = at(key);
  if (const auto* integer_value = std::get_if<std::int64_t>(&value)) {
    return static_cast<double>(*integer_value);
  }
  return get_as<double>(value, key, "real");
}

const std::string& ParameterSet::string(std::string_view key) const {
  return get_as<std::string>(at(key), key, "string");
}

const std::vector<double>& ParameterSet::reals(std::string_view key) const {
  return get_as<std::vector<double>>(at(key), key, "array of reals");
}

const std::vector<ParameterSet>& ParameterSet::tables(std::string_view key) const {
  return get_as<std::vector<ParameterSet>>(at(key), key, "array of tables");
}

namespace {
std::string real_text(double value) {
  return furrow::text::number_text(value, furrow::text::NumberStyle::toml);
}
}  // namespace

std::string to_toml_text(const ParameterValue& value) {
  struct Visitor {
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return real_text(v); }
    std::string operator()(const std::string& v) const { return config_detail::quoted(v); }
    std::string operator()(const std::vector<double>& v) const {
      std::string text = "[";
      for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + real_text(v[i]);
      return text + "]";
    }
    std::string operator()(const std::vector<ParameterSet>& tables) const {
      std::string text = "[";
      for (std::size_t i = 0; i < tables.size(); ++i) {
        text += i ? ", {" : "{";
        bool first = true;
        for (const auto& [key, element] : tables[i].values()) {
          text += (first ? " " : ", ") + key + " = " + to_toml_text(element);
          first = false;
        }
        text += " }";
      }
      return text + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

}  // namespace furrow::runtime
