// Instances of a plugin: created through the descriptor, destroyed through it, and holding
// their library loaded until the last one is gone.

#include <exception>
#include <string>
#include <utility>

#include "furrow/runtime/plugin_loader.hpp"
#include "plugin_loader_text.hpp"

namespace furrow::runtime {

void PluginDeleter::operator()(Plugin* plugin) const noexcept {
  if (plugin != nullptr && library != nullptr) library->descriptor().destroy(plugin);
  // The plugin's code ran above; only now may the library be unloaded.
  library.reset();
}

template <class T>
LoadResult<PluginHandle<T>> create_instance(const std::shared_ptr<const PluginLibrary>& library) {
  constexpr PluginKind requested = detail::kind_of<T>();
  if (library == nullptr) {
    return LoadError{
        LoadErrorKind::create_failed,
        "cannot create " + detail::kind_with_article(requested) + ": no plugin library given"};
  }
  const PluginDescriptor& descriptor = library->descriptor();
  const std::string type = detail::quoted(descriptor.type_name);
  if (descriptor.kind != requested) {
    return LoadError{LoadErrorKind::wrong_kind,
                     "plugin " + type + " is " + detail::kind_with_article(descriptor.kind) +
                         ", but " + detail::kind_with_article(requested) + " was requested (" +
                         library->path().string() + ")"};
  }

  const auto failed = [&type](const std::string& reason) {
    return LoadError{LoadErrorKind::create_failed,
                     "plugin " + type + " failed to create an instance: " + reason};
  };
  Plugin* plugin = nullptr;
  try {
    plugin = descriptor.create();
  } catch (const std::exception& failure) {
    return failed(failure.what());
  } catch (...) {
    return failed("unknown exception (not derived from std::exception)");
  }
  if (plugin == nullptr) return failed("create() returned null");

  // The descriptor's kind was checked, and create() makes an instance of that kind.
  return PluginHandle<T>(static_cast<T*>(plugin), PluginDeleter{library});
}

template LoadResult<PluginHandle<Estimator>> create_instance<Estimator>(
    const std::shared_ptr<const PluginLibrary>&);
template LoadResult<PluginHandle<Controller>> create_instance<Controller>(
    const std::shared_ptr<const PluginLibrary>&);
template LoadResult<PluginHandle<Hardware>> create_instance<Hardware>(
    const std::shared_ptr<const PluginLibrary>&);

}  // namespace furrow::runtime
