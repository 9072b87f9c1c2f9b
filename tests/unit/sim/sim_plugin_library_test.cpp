// libfurrow_sim.so: the descriptor a loader sees, and an instance created through it that runs.
#include <gtest/gtest.h>

#include <boost/dll/shared_library.hpp>
#include <string>

#include "furrow/runtime/abi.hpp"
#include "sim_test_support.hpp"

namespace furrow::sim {
namespace {

TEST(SimPluginLibrary, ExportsAHardwareDescriptorNamedSimThatCreatesARunnableInstance) {
  const boost::dll::shared_library library(std::string(FURROW_PLUGIN_DIR) + "/libfurrow_sim.so");
  ASSERT_TRUE(library.has(runtime::kDescriptorSymbol));
  const auto descriptor_function =
      library.get_alias<runtime::DescriptorFunction>(runtime::kDescriptorSymbol);
  const runtime::PluginDescriptor* descriptor = descriptor_function();
  ASSERT_NE(descriptor, nullptr);
  EXPECT_EQ(descriptor->struct_size, sizeof(runtime::PluginDescriptor));
  EXPECT_EQ(descriptor->abi_version, runtime::kAbiVersion);
  EXPECT_STREQ(descriptor->abi_fingerprint, runtime::kAbiFingerprint);
  EXPECT_EQ(descriptor->kind, runtime::PluginKind::hardware);
  EXPECT_STREQ(descriptor->type_name, "sim");
  EXPECT_EQ(descriptor->schema().specs().size(), 33u);  // 28 plant and sensor keys, 5 fault arrays.

  runtime::Plugin* plugin = descriptor->create();
  auto* hardware = dynamic_cast<runtime::Hardware*>(plugin);
  ASSERT_NE(hardware, nullptr);
  const testing::StraightLineReference reference(0.0, 0.0, 0.0, 1.0);
  ASSERT_TRUE(hardware->configure(runtime::ParameterSet{}, testing::make_context(reference)));
  runtime::Measurement measurement;
  EXPECT_EQ(hardware->read(0.0, measurement).code, runtime::TickCode::ok);
  EXPECT_TRUE(measurement.gnss_valid());
  runtime::TruthSample truth;
  EXPECT_TRUE(hardware->truth(truth));
  descriptor->destroy(plugin);
}

}  // namespace
}  // namespace furrow::sim
