#pragma once
// A plugin's parameters declared once: each key with its range, choices, unit and doc, bound to
// where its value lives in the plugin's own settings struct. The default is the struct's own
// (a default-constructed Settings, or the one given), so the struct's member initialisers are
// the single place a default is written. From the one declaration come the schema the config
// loader validates against, the defaults, the typed reading of a parameter set into the struct,
// and the same checks on a struct built in code.
//
//   const ParameterBinding<MyOptions>& binding() {
//     static const ParameterBinding<MyOptions> bound = [] {
//       ParameterBinding<MyOptions> b;
//       b.real("horizon_s", &MyOptions::horizon_s, {.minimum = 0.1}, "s", "window length");
//       b.choice("mode", &MyOptions::mode, {{"fast", Mode::fast}, {"exact", Mode::exact}}, "...");
//       return b;
//     }();
//     return bound;
//   }
//
// A field is a member pointer (&MyOptions::horizon_s) or a callable taking the struct (const
// or not) and returning a reference into it ([](auto& o) -> auto& { return o.lags[0]; }).

#include <algorithm>
#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "furrow/runtime/parameter_checks.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::runtime {

template <class Settings>
class ParameterBinding {
 public:
  /// The type a field refers to (the member's type).
  template <class Field>
  using FieldValue = std::remove_cvref_t<std::invoke_result_t<Field, Settings&>>;

  explicit ParameterBinding(Settings defaults = Settings{}) : defaults_(std::move(defaults)) {}

  /// A double member.
  template <class Field>
  ParameterBinding& real(std::string key, Field field, ParameterRange range, std::string unit,
                         std::string doc) {
    const double value = std::invoke(field, defaults_);
    return bind(
        real_spec(key, value, range, std::move(unit), std::move(doc)),
        [key, field](const ParameterSet& set, Settings& s) {
          std::invoke(field, s) = set.real(key);
        },
        [field](const Settings& s) { return ParameterValue(double{std::invoke(field, s)}); });
  }

  /// An integral member (int, std::int64_t, ...); the range keeps it representable.
  template <class Field>
  ParameterBinding& integer(std::string key, Field field, ParameterRange range, std::string doc) {
    const auto value = static_cast<std::int64_t>(std::invoke(field, defaults_));
    return bind(
        integer_spec(key, value, range, std::move(doc)),
        [key, field](const ParameterSet& set, Settings& s) {
          auto& target = std::invoke(field, s);
          target = static_cast<std::remove_cvref_t<decltype(target)>>(set.integer(key));
        },
        [field](const Settings& s) {
          return ParameterValue(static_cast<std::int64_t>(std::invoke(field, s)));
        });
  }

  /// A bool member.
  template <class Field>
  ParameterBinding& boolean(std::string key, Field field, std::string doc) {
    const bool value = std::invoke(field, defaults_);
    return bind(
        boolean_spec(key, value, std::move(doc)),
        [key, field](const ParameterSet& set, Settings& s) {
          std::invoke(field, s) = set.boolean(key);
        },
        [field](const Settings& s) { return ParameterValue(bool{std::invoke(field, s)}); });
  }

  /// A std::string member taking any text (`choices` empty) or one of `choices`.
  template <class Field>
  ParameterBinding& text(std::string key, Field field, std::vector<std::string> choices,
                         std::string doc) {
    const std::string value = std::invoke(field, defaults_);
    return bind(
        choice_spec(key, value, std::move(choices), std::move(doc)),
        [key, field](const ParameterSet& set, Settings& s) {
          std::invoke(field, s) = set.string(key);
        },
        [field](const Settings& s) { return ParameterValue(std::string(std::invoke(field, s))); });
  }

  /// A member of any type with ==, chosen by name: an enum, or a bool spelled as two words.
  template <class Field>
  ParameterBinding& choice(std::string key, Field field,
                           std::vector<std::pair<std::string, FieldValue<Field>>> named,
                           std::string doc) {
    std::vector<std::string> names;
    for (const auto& [name, value] : named) names.push_back(name);
    const std::string default_name = name_of(named, std::invoke(field, defaults_));
    if (default_name.empty()) {
      throw std::invalid_argument("parameter '" + key + "': the default is none of its choices");
    }
    return bind(
        choice_spec(key, default_name, std::move(names), std::move(doc)),
        [key, field, named](const ParameterSet& set, Settings& s) {
          const std::string& text = set.string(key);
          for (const auto& [name, value] : named) {
            if (name == text) std::invoke(field, s) = value;
          }
        },
        [field, named](const Settings& s) {
          return ParameterValue(name_of(named, std::invoke(field, s)));
        });
  }

  /// A std::array<double, N> or std::vector<double> member; its default fixes the length.
  template <class Field>
  ParameterBinding& reals(std::string key, Field field, ParameterRange range, std::string unit,
                          std::string doc) {
    const auto& value = std::invoke(field, defaults_);
    return bind(
        reals_spec(key, std::vector<double>(value.begin(), value.end()), range, std::move(unit),
                   std::move(doc)),
        [key, field](const ParameterSet& set, Settings& s) {
          auto& target = std::invoke(field, s);
          const std::vector<double>& values = set.reals(key);
          if constexpr (requires { target.assign(values.begin(), values.end()); }) {
            target.assign(values.begin(), values.end());
          } else {
            std::copy_n(values.begin(), std::min(values.size(), target.size()), target.begin());
          }
        },
        [field](const Settings& s) {
          const auto& values = std::invoke(field, s);
          return ParameterValue(std::vector<double>(values.begin(), values.end()));
        });
  }

  /// A parameter the struct does not hold (read by the plugin itself, e.g. an array of tables).
  ParameterBinding& unbound(ParameterSpec spec) { return bind(std::move(spec), nullptr, nullptr); }

  const ParameterSchema& schema() const noexcept { return schema_; }
  const Settings& default_settings() const noexcept { return defaults_; }
  ParameterSet defaults() const { return runtime::defaults(schema_); }

  /// Checks `parameters` against the schema (parameter_issues) and, when they pass, reads every
  /// bound key into `settings` (an absent key: its default). `settings` is untouched on issues.
  std::vector<ParameterIssue> read(const ParameterSet& parameters, Settings& settings) const {
    std::vector<ParameterIssue> issues = parameter_issues(schema_, parameters);
    if (!issues.empty()) return issues;
    const ParameterSet values = with_defaults(schema_, parameters);
    for (const Entry& entry : entries_) {
      if (entry.read) entry.read(values, settings);
    }
    return issues;
  }

  /// read() into default settings, then `relations(read)`: the checks between keys (and anything
  /// the caller sets from outside the table, such as the period). `settings` is set only when
  /// both find no issue.
  template <class Relations>
  std::vector<ParameterIssue> read_checked(const ParameterSet& parameters, Settings& settings,
                                           Relations&& relations) const {
    Settings read_settings = defaults_;
    std::vector<ParameterIssue> issues = read(parameters, read_settings);
    if (issues.empty()) issues = relations(read_settings);
    if (issues.empty()) settings = std::move(read_settings);
    return issues;
  }

  /// The bound values of `settings` as a parameter set that reads back as them.
  ParameterSet write(const Settings& settings) const {
    ParameterSet values;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      if (entries_[i].write) values.set(schema_.specs()[i].key, entries_[i].write(settings));
    }
    return values;
  }

  /// The schema's checks (ranges, choices, lengths) on a struct built in code.
  std::vector<ParameterIssue> issues(const Settings& settings) const {
    return parameter_issues(schema_, write(settings));
  }

 private:
  struct Entry {
    std::function<void(const ParameterSet&, Settings&)> read;
    std::function<ParameterValue(const Settings&)> write;
  };

  template <class Value>
  static std::string name_of(const std::vector<std::pair<std::string, Value>>& named,
                             const Value& value) {
    for (const auto& [name, candidate] : named) {
      if (candidate == value) return name;
    }
    return {};
  }

  ParameterBinding& bind(ParameterSpec spec,
                         std::function<void(const ParameterSet&, Settings&)> read,
                         std::function<ParameterValue(const Settings&)> write) {
    schema_.add(std::move(spec));
    entries_.push_back({std::move(read), std::move(write)});
    return *this;
  }

  Settings defaults_;
  ParameterSchema schema_;
  std::vector<Entry> entries_;  ///< Parallel to schema_.specs().
};

}  // namespace furrow::runtime
