// create_instance and PluginDeleter: instances of the right kind are created, called and
// destroyed through their library, which stays loaded exactly as long as they live.

#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "furrow/runtime/plugin_loader.hpp"
#include "loader_test_support.hpp"

namespace furrow::runtime {
namespace {

using testing::fixture;

std::shared_ptr<const PluginLibrary> open_fixture(const std::string& type) {
  auto library = PluginLibrary::open(fixture(type));
  EXPECT_TRUE(library.ok()) << library.error().message;
  return library.ok() ? library.value() : nullptr;
}

/// True while the dynamic loader still has the library mapped (RTLD_NOLOAD never loads it).
bool is_mapped(const std::filesystem::path& path) {
  void* handle = ::dlopen(path.c_str(), RTLD_LAZY | RTLD_NOLOAD);
  if (handle == nullptr) return false;
  ::dlclose(handle);
  return true;
}

ParameterSet with_gain(double gain) {
  ParameterSet parameters;
  parameters.set("gain", gain);
  return parameters;
}

TEST(PluginInstance, EstimatorIsCreatedConfiguredCalledAndDestroyed) {
  const auto library = open_fixture("fixture_estimator");
  ASSERT_NE(library, nullptr);
  auto instance = create_instance<Estimator>(library);
  ASSERT_TRUE(instance.ok()) << instance.error().message;

  PluginHandle<Estimator>& estimator = instance.value();
  ASSERT_TRUE(estimator->configure(with_gain(3.0), PluginContext{}).is_ok());
  Measurement measurement;
  measurement.time_s = 0.6;
  measurement.values[model::output::xt] = 1.5;
  measurement.values[model::output::yt] = -2.0;
  Estimate estimate;
  ASSERT_TRUE(estimator->feedback(measurement, Command{}, estimate).usable());
  // Products of small binary fractions are exact in double: no tolerance needed.
  EXPECT_EQ(estimate.time_s, 0.6);
  EXPECT_EQ(estimate.state[model::state::xt], 4.5);
  EXPECT_EQ(estimate.state[model::state::yt], -6.0);

  EXPECT_EQ(library.use_count(), 2);  // ours and the instance's deleter
  estimator.reset();
  EXPECT_EQ(library.use_count(), 1);  // the deleter let go when it destroyed the instance
}

TEST(PluginInstance, ControllerIsCreatedAndCalledThroughItsInterface) {
  auto instance = create_instance<Controller>(open_fixture("fixture_controller"));
  ASSERT_TRUE(instance.ok()) << instance.error().message;
  PluginHandle<Controller> controller = std::move(instance.value());
  ASSERT_TRUE(controller->configure(with_gain(0.25), PluginContext{}).is_ok());

  Estimate estimate;
  estimate.state[model::state::yt] = 2.0;
  const ControlRequest request{.time_s = 0.0, .estimate = &estimate};
  Command command;
  ASSERT_TRUE(controller->feedback(request, command).usable());
  EXPECT_EQ(command.input[0], -0.5);  // -0.25 rad/m * 2 m, exact in binary
}

TEST(PluginInstance, LibraryOutlivesEveryInstanceCreatedFromIt) {
  const auto path = fixture("fixture_estimator");
  ASSERT_FALSE(is_mapped(path)) << "an earlier test kept the fixture loaded";

  PluginHandle<Estimator> first;
  PluginHandle<Estimator> second;
  std::weak_ptr<const PluginLibrary> watcher;
  {
    auto library = PluginLibrary::open(path);
    ASSERT_TRUE(library.ok()) << library.error().message;
    watcher = library.value();
    auto a = create_instance<Estimator>(library.value());
    auto b = create_instance<Estimator>(library.value());
    ASSERT_TRUE(a.ok() && b.ok());
    first = std::move(a.value());
    second = std::move(b.value());
  }
  // Every reference to the library outside the two deleters is gone.
  EXPECT_EQ(watcher.use_count(), 2);
  EXPECT_TRUE(is_mapped(path));

  // Calling into the plugin's code still works: it is still mapped.
  ASSERT_TRUE(first->configure(with_gain(0.5), PluginContext{}).is_ok());
  Measurement measurement;
  measurement.values[model::output::xt] = 8.0;
  Estimate estimate;
  ASSERT_TRUE(first->feedback(measurement, Command{}, estimate).usable());
  EXPECT_EQ(estimate.state[model::state::xt], 4.0);

  first.reset();
  EXPECT_EQ(watcher.use_count(), 1);
  EXPECT_TRUE(is_mapped(path));
  second.reset();
  EXPECT_TRUE(watcher.expired());
  EXPECT_FALSE(is_mapped(path)) << "the last instance should have unloaded the library";
}

TEST(PluginInstance, RefusesToCreateAnInstanceOfAnotherKind) {
  const auto instance = create_instance<Controller>(open_fixture("fixture_estimator"));
  ASSERT_FALSE(instance.ok());
  EXPECT_EQ(instance.error().kind, LoadErrorKind::wrong_kind);
  EXPECT_EQ(instance.error().message,
            "plugin \"fixture_estimator\" is an estimator, but a controller was requested (" +
                fixture("fixture_estimator").string() + ")");
}

TEST(PluginInstance, TurnsAnExceptionFromCreateIntoCreateFailedWithItsMessage) {
  const auto instance = create_instance<Hardware>(open_fixture("fixture_throwing"));
  ASSERT_FALSE(instance.ok());
  EXPECT_EQ(instance.error().kind, LoadErrorKind::create_failed);
  EXPECT_EQ(instance.error().message,
            "plugin \"fixture_throwing\" failed to create an instance: no vehicle gateway on "
            "/dev/fixture0");
}

TEST(PluginInstance, TurnsANullInstanceIntoCreateFailed) {
  const auto instance = create_instance<Estimator>(open_fixture("fixture_null_create"));
  ASSERT_FALSE(instance.ok());
  EXPECT_EQ(instance.error().kind, LoadErrorKind::create_failed);
  EXPECT_EQ(instance.error().message,
            "plugin \"fixture_null_create\" failed to create an instance: create() returned null");
}

TEST(PluginInstance, RefusesANullLibrary) {
  const auto instance = create_instance<Hardware>(nullptr);
  ASSERT_FALSE(instance.ok());
  EXPECT_EQ(instance.error().kind, LoadErrorKind::create_failed);
  EXPECT_EQ(instance.error().message, "cannot create a hardware driver: no plugin library given");
}

}  // namespace
}  // namespace furrow::runtime
