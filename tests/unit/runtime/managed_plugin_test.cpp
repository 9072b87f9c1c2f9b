// ManagedPlugin, the core's owner of one plugin instance: hooks run in lifecycle order and
// only from the state they belong to; a failing or throwing setup hook becomes an error that
// names the instance, its type and the hook; shutdown (explicit, on destruction or when the
// owner is assigned over) deactivates before cleaning up and never runs a hook twice.

#include <gtest/gtest.h>

#include "lifecycle_doubles.hpp"

namespace furrow::testing {
namespace {

using Journal = std::vector<std::string>;

rt::Status configure_and_activate(rt::ManagedPlugin<rt::Controller>& plugin) {
  rt::Status status = plugin.configure({}, {});
  return status ? plugin.activate() : status;
}

TEST(ManagedPlugin, RunsTheLifecycleInOrderAndShutsDownOnce) {
  Journal journal;
  LifecycleController controller(&journal);
  {
    auto plugin = managed(controller);
    ASSERT_TRUE(configure_and_activate(plugin));
    EXPECT_EQ(plugin.state(), rt::LifecycleState::active);
    plugin.shutdown();
    EXPECT_EQ(plugin.state(), rt::LifecycleState::finalized);
  }  // The destructor's shutdown finds nothing left to do.
  EXPECT_EQ(journal, (Journal{"configure", "activate", "deactivate", "cleanup"}));
}

TEST(ManagedPlugin, DestroyingAnActiveInstanceDeactivatesAndCleansUp) {
  Journal journal;
  LifecycleController controller(&journal);
  {
    auto plugin = managed(controller);
    ASSERT_TRUE(configure_and_activate(plugin));
  }
  EXPECT_EQ(journal, (Journal{"configure", "activate", "deactivate", "cleanup"}));
}

TEST(ManagedPlugin, AnInstanceConfiguredButNeverActivatedIsOnlyCleanedUp) {
  Journal journal;
  LifecycleController controller(&journal);
  controller.fail_in = "activate";
  {
    auto plugin = managed(controller);
    ASSERT_TRUE(plugin.configure({}, {}));
    const rt::Status status = plugin.activate();
    EXPECT_EQ(status.message(), "controller (recorder): activate failed: refused activate");
    EXPECT_EQ(plugin.state(), rt::LifecycleState::inactive);
  }
  EXPECT_EQ(journal, (Journal{"configure", "activate", "cleanup"}));
}

TEST(ManagedPlugin, AThrowingConfigureBecomesAnErrorNamingTheInstanceAndTheHook) {
  Journal journal;
  LifecycleController controller(&journal);
  controller.throw_in = "configure";
  {
    auto plugin = managed(controller);
    const rt::Status status = plugin.configure({}, {});
    EXPECT_FALSE(status);
    EXPECT_EQ(status.message(), "controller (recorder): configure threw: bad configure");
    EXPECT_EQ(plugin.state(), rt::LifecycleState::unconfigured);
  }
  // Never configured: nothing to deactivate or clean up.
  EXPECT_EQ(journal, (Journal{"configure"}));
}

TEST(ManagedPlugin, HooksCalledOutOfOrderAreRefusedWithoutReachingThePlugin) {
  Journal journal;
  LifecycleController controller(&journal);
  auto plugin = managed(controller);
  EXPECT_EQ(plugin.activate().message(),
            "controller (recorder): activate called in the wrong lifecycle state");
  ASSERT_TRUE(configure_and_activate(plugin));
  EXPECT_EQ(plugin.configure({}, {}).message(),
            "controller (recorder): configure called in the wrong lifecycle state");
  EXPECT_EQ(journal, (Journal{"configure", "activate"}));
}

TEST(ManagedPlugin, AssigningOverAnActiveInstanceShutsItDownFirst) {
  Journal first_journal, second_journal;
  LifecycleController first(&first_journal), second(&second_journal);
  auto owner = managed(first);
  ASSERT_TRUE(configure_and_activate(owner));
  owner = managed(second);
  EXPECT_EQ(first_journal, (Journal{"configure", "activate", "deactivate", "cleanup"}));
  EXPECT_TRUE(second_journal.empty());
  EXPECT_EQ(owner.state(), rt::LifecycleState::unconfigured);
  EXPECT_EQ(&owner.get(), &second);
}

TEST(ManagedPlugin, AMovedFromOwnerHasNothingLeftToShutDown) {
  Journal journal;
  LifecycleController controller(&journal);
  auto source = managed(controller);
  ASSERT_TRUE(configure_and_activate(source));
  {
    rt::ManagedPlugin<rt::Controller> target(std::move(source));
    EXPECT_EQ(target.state(), rt::LifecycleState::active);
    source.shutdown();
    EXPECT_EQ(journal, (Journal{"configure", "activate"}));
  }
  EXPECT_EQ(journal, (Journal{"configure", "activate", "deactivate", "cleanup"}));
}

TEST(ManagedPlugin, AThrowingDeactivateIsContainedAndCleanupStillRuns) {
  Journal journal;
  LifecycleController controller(&journal);
  controller.throw_in = "deactivate";
  auto plugin = managed(controller);
  ASSERT_TRUE(configure_and_activate(plugin));
  const rt::Status stopped = plugin.shutdown();
  EXPECT_EQ(stopped.message(), "controller (recorder): deactivate threw: bad deactivate");
  EXPECT_EQ(plugin.state(), rt::LifecycleState::finalized);
  EXPECT_EQ(journal, (Journal{"configure", "activate", "deactivate", "cleanup"}));
}

TEST(ManagedPlugin, ThrowsInDeactivateAndCleanupAreBothReported) {
  struct BothThrow final : rt::Controller {
    rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
      return rt::Status::ok();
    }
    void deactivate() override { throw std::runtime_error("first"); }
    void cleanup() override { throw std::runtime_error("second"); }
    rt::TickStatus feedback(const rt::ControlRequest&, rt::Command&) noexcept override {
      return rt::TickStatus::ok();
    }
  } both;
  rt::ManagedPlugin<rt::Controller> owner(
      rt::PluginHandle<rt::Controller>(&both, rt::PluginDeleter{}), "controller", "both");
  ASSERT_TRUE(configure_and_activate(owner));
  EXPECT_EQ(owner.shutdown().message(),
            "controller (both): deactivate threw: first; controller (both): cleanup threw: second");
  EXPECT_TRUE(owner.shutdown());  // Nothing left to do.
}

TEST(ManagedPlugin, AShutdownWithoutFaultsIsOk) {
  Journal journal;
  LifecycleController controller(&journal);
  auto plugin = managed(controller);
  ASSERT_TRUE(configure_and_activate(plugin));
  EXPECT_TRUE(plugin.shutdown());
}

}  // namespace
}  // namespace furrow::testing
