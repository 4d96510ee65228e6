#include "dexwrench/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dexwrench/plugin_loader.h"
#include "dexwrench/testing.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A tiny interface and plugin for the registry's own tests.
class Greeter {
 public:
  static constexpr const char* kKind = "greeter";
  virtual ~Greeter() = default;
  virtual double value() const = 0;
};
class FixedGreeter final : public Greeter {
 public:
  explicit FixedGreeter(double v) : v_(v) {}
  double value() const override { return v_; }

 private:
  double v_;
};

PluginDescriptor<Greeter> fixed_descriptor() {
  return {"greeter.fixed", "returns a number", {number_key("value", 1.0, 0.0, 10.0, "the number")},
          [](const Config& c) { return std::make_unique<FixedGreeter>(c.number("value")); }};
}

TEST(Registry, CreatesValidatedPlugins) {
  Registry registry;
  registry.add<Greeter>(fixed_descriptor());
  auto g = registry.create<Greeter>(nlohmann::json{{"type", "greeter.fixed"}, {"value", 3}}, "p.json: greeter");
  EXPECT_DOUBLE_EQ(g->value(), 3.0);
  ASSERT_NE(registry.find("greeter.fixed"), nullptr);
  EXPECT_EQ(registry.find("greeter.fixed")->kind, "greeter");
  EXPECT_EQ(registry.names_of_kind("greeter"), std::vector<std::string>{"greeter.fixed"});
}

TEST(Registry, RegisteringTwiceIsHarmlessButAnotherPluginUnderTheSameNameIsRefused) {
  Registry registry;
  registry.add<Greeter>(fixed_descriptor());
  registry.add<Greeter>(fixed_descriptor());
  registry.set_current_library("/other/libdexwrench_x.so");
  EXPECT_THAT([&] { registry.add<Greeter>(fixed_descriptor()); },
              ThrowsMessage<Error>(HasSubstr("already registered")));
}

TEST(Registry, NamesMustStartWithTheirKind) {
  Registry registry;
  auto d = fixed_descriptor();
  d.name = "fixed";
  EXPECT_THAT([&] { registry.add<Greeter>(d); }, ThrowsMessage<Error>(HasSubstr("must start with its kind 'greeter.'")));
}

TEST(Registry, UnknownPluginsAndKeysNameTheJsonPath) {
  Registry registry;
  registry.add<Greeter>(fixed_descriptor());
  EXPECT_THAT([&] { registry.create<Greeter>(nlohmann::json{{"type", "greeter.nope"}}, "p.json: greeter"); },
              ThrowsMessage<Error>(HasSubstr("p.json: greeter.type: unknown greeter plugin 'greeter.nope' (available: greeter.fixed)")));
  EXPECT_THAT([&] { registry.create<Greeter>(nlohmann::json{{"type", "greeter.fixed"}, {"valu", 1}}, "p.json: greeter"); },
              ThrowsMessage<Error>(HasSubstr("p.json: greeter.valu: unknown key")));
  EXPECT_THAT([&] { registry.create<Greeter>(nlohmann::json{{"value", 1}}, "p.json: greeter"); },
              ThrowsMessage<Error>(HasSubstr("p.json: greeter.type: expected a plugin name")));
}

TEST(PluginLoader, RefusesFilesThatAreNotPlugins) {
  Registry registry;
  EXPECT_THAT([&] { load_plugin_library(registry, "/nonexistent/libdexwrench_x.so"); },
              ThrowsMessage<Error>(HasSubstr("/nonexistent/libdexwrench_x.so: cannot load plugin library")));
  // A real shared library without the entry point.
  EXPECT_THAT([&] { load_plugin_library(registry, "libm.so.6"); },
              ThrowsMessage<Error>(HasSubstr("not a dexwrench plugin")));
}

// A library of another ABI whose registration would crash: the check must come first.
TEST(PluginLoader, RefusesAnotherAbiBeforeTheEntryPointRuns) {
  const std::string dir = testing::make_temp_dir("dw-abi");
  testing::write_text(dir + "/old.cc", R"(
extern "C" int dexwrench_plugin_abi_version() { return 1; }
extern "C" int dexwrench_register_plugins(void*) { __builtin_trap(); }
)");
  testing::write_text(dir + "/older.cc", "extern \"C\" int dexwrench_register_plugins(void*) { __builtin_trap(); }\n");
  for (const char* name : {"old", "older"}) {
    const testing::CommandResult built = testing::run_command(std::string(DEXWRENCH_CXX_COMPILER) + " -shared -fPIC -o " +
                                                              dir + "/libdexwrench_" + name + ".so " + dir + "/" + name + ".cc");
    ASSERT_EQ(built.exit_code, 0) << built.output;
  }
  Registry registry;
  EXPECT_THAT([&] { load_plugin_library(registry, dir + "/libdexwrench_old.so"); },
              ThrowsMessage<Error>(HasSubstr("libdexwrench_old.so: plugin built for ABI version 1, this dexwrench has ABI version " +
                                             std::to_string(kAbiVersion) + "; rebuild the plugin")));
  EXPECT_THAT([&] { load_plugin_library(registry, dir + "/libdexwrench_older.so"); },
              ThrowsMessage<Error>(HasSubstr("ABI version 3 or older")));
  EXPECT_TRUE(registry.list().empty());
}

}  // namespace
}  // namespace dexwrench
