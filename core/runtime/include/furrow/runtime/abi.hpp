#pragma once
// The plugin ABI: one descriptor per shared library, exported under a fixed alias with
// Boost.DLL. The loader reads only this descriptor before trusting anything else in the
// library, so its layout starts with its own size and an ABI fingerprint.
//
// A plugin writes, in one .cpp file:
//   FURROW_PLUGIN(my_ns::MyController, furrow::runtime::PluginKind::controller,
//                 "my_controller", "1.0.0", "One-line summary")
// where MyController derives from furrow::runtime::Controller and has a static
// `furrow::runtime::ParameterSchema schema()`, and optionally a static
// `std::vector<furrow::runtime::ParameterIssue> validate(const ParameterSet&,
// const PluginContext&)` for the checks a schema cannot express (see PluginDescriptor). The type
// name must match the library's name (libfurrow_my_controller.so, which
// furrow_add_plugin(my_controller ...) produces).
//
// The descriptor is plain data, but what its functions return and take are C++ objects
// (ParameterSchema, Plugin, ParameterSet): they cross the boundary safely only because the
// fingerprint (abi_fingerprint.hpp) is compared first. Every call into the plugin is guarded:
// schema() runs once, when the library is opened, and what it throws is a load error.

#include <boost/dll/alias.hpp>
#include <concepts>
#include <cstdint>
#include <vector>

#include "furrow/runtime/abi_fingerprint.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::runtime {

/// The exported alias under which every plugin library publishes its descriptor function.
inline constexpr const char* kDescriptorSymbol = "furrow_plugin_descriptor";

using ValidateFunction = std::vector<ParameterIssue>(const ParameterSet& parameters,
                                                     const PluginContext& context);

struct PluginDescriptor {
  std::uint32_t struct_size;    ///< sizeof(PluginDescriptor) as the plugin saw it.
  std::uint32_t abi_version;    ///< kAbiVersion as the plugin saw it.
  const char* abi_fingerprint;  ///< kAbiFingerprint as the plugin saw it.
  PluginKind kind;
  const char* type_name;  ///< "ekf", "nmpc", "sim", ...
  const char* version;    ///< The plugin's own version, e.g. "1.0.0".
  const char* summary;    ///< One line for `furrow plugins`.
  /// Declared parameters. The loader calls it once, when it opens the library, and keeps the
  /// result (PluginLibrary::schema()); an exception from it refuses the library.
  ParameterSchema (*schema)();
  Plugin* (*create)();  ///< New instance of the kind above; may throw.
  void (*destroy)(Plugin*) noexcept;
  /// The checks of a validated table that its schema cannot express (a horizon that must be a
  /// whole number of periods, an address, a file's content); null when there are none.
  /// `furrow check` and `furrow run` both call it after the table passed its schema, with the
  /// context configure() will get (stop_requested null), and refuse the config (exit 3) when
  /// it returns issues; it may throw (the core reports that as an issue of the plugin).
  ValidateFunction* validate;
};

using DescriptorFunction = const PluginDescriptor*();

namespace detail {
template <class T>
constexpr PluginKind kind_of() {
  if constexpr (std::is_base_of_v<Estimator, T>) {
    return PluginKind::estimator;
  } else if constexpr (std::is_base_of_v<Controller, T>) {
    return PluginKind::controller;
  } else {
    static_assert(std::is_base_of_v<Hardware, T>,
                  "a Furrow plugin derives from Estimator, Controller or Hardware");
    return PluginKind::hardware;
  }
}

template <class T>
Plugin* create_plugin() {
  return new T();
}

template <class T>
void destroy_plugin(Plugin* plugin) noexcept {
  delete static_cast<T*>(plugin);
}

/// &T::validate when T declares a static validate of the ValidateFunction signature, else null.
template <class T>
constexpr ValidateFunction* validate_of() {
  if constexpr (requires(const ParameterSet& parameters, const PluginContext& context) {
                  { T::validate(parameters, context) } -> std::same_as<std::vector<ParameterIssue>>;
                }) {
    return &T::validate;
  } else {
    return nullptr;
  }
}
}  // namespace detail

template <class T>
PluginDescriptor make_descriptor(PluginKind kind, const char* type_name, const char* version,
                                 const char* summary) {
  static_assert(detail::kind_of<T>() != PluginKind{}, "unknown plugin kind");
  return PluginDescriptor{sizeof(PluginDescriptor),
                          kAbiVersion,
                          kAbiFingerprint,
                          kind,
                          type_name,
                          version,
                          summary,
                          &T::schema,
                          &detail::create_plugin<T>,
                          &detail::destroy_plugin<T>,
                          detail::validate_of<T>()};
}

}  // namespace furrow::runtime

#define FURROW_PLUGIN(PluginClass, Kind, TypeName, Version, Summary)                               \
  namespace {                                                                                      \
  static_assert(::furrow::runtime::detail::kind_of<PluginClass>() == (Kind),                       \
                "FURROW_PLUGIN: the declared kind does not match the class's base");               \
  const ::furrow::runtime::PluginDescriptor* furrow_descriptor_instance() {                        \
    static const ::furrow::runtime::PluginDescriptor descriptor =                                  \
        ::furrow::runtime::make_descriptor<PluginClass>((Kind), (TypeName), (Version), (Summary)); \
    return &descriptor;                                                                            \
  }                                                                                                \
  }                                                                                                \
  BOOST_DLL_ALIAS(furrow_descriptor_instance, furrow_plugin_descriptor)
