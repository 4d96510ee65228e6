// `dexwrench new energy|optimizer|contact NAME` as a user runs it: dexwrench installed into
// a temporary prefix, one scaffold of each kind written by the installed CLI, built against
// the installed package (one outside project holding the three folders as written), and
// their tests run: the testing kit's checks and each scaffold's pipeline. The doc's
// examples (docs/writing_plugins.md) are the scaffold's files, checked verbatim below.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

TEST(Scaffold, EveryKindBuildsAndPassesAgainstTheInstalledPackage) {
  if (!plugin_built("geometry_embree") || !plugin_built("hand_urdf"))
    GTEST_SKIP() << "this build has no CPU-only plugins: the scaffolds' pipelines cannot run";
  const std::string dir = std::filesystem::weakly_canonical(make_temp_dir("dw-scaffold")).string();
  const std::string prefix = dir + "/prefix", cmake = quoted(DEXWRENCH_CMAKE_COMMAND);
  auto r = run_command(cmake + " --install " + quoted(DEXWRENCH_BINARY_DIR) + " --prefix " + quoted(prefix));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const std::string cli = quoted(prefix + "/bin/dexwrench");
  const char* kinds[] = {"energy", "optimizer", "contact"};
  std::string parent = "cmake_minimum_required(VERSION 3.20)\nproject(scaffolds LANGUAGES CXX)\nenable_testing()\n";
  for (const char* kind : kinds) {
    const std::string name = std::string("my_") + kind;
    r = run_command("cd " + quoted(dir) + " && " + cli + " new " + kind + " " + name);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* file : {"CMakeLists.txt", "register.cc", "README.md"})
      EXPECT_TRUE(std::filesystem::exists(dir + "/" + name + "/" + file)) << name << "/" << file;
    for (const std::string suffix : {".h", ".cc", "_test.cc", ".json"})
      EXPECT_TRUE(std::filesystem::exists(dir + "/" + name + "/" + name + suffix)) << name << suffix;
    EXPECT_THAT(read_text(dir + "/" + name + "/" + name + ".json"), HasSubstr(prefix + "/share/dexwrench/tasks/"));
    parent += "add_subdirectory(" + name + ")\n";
  }
  // A second `new` into the same folder is refused; a bad name too.
  r = run_command("cd " + quoted(dir) + " && " + cli + " new energy my_energy");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("my_energy: already exists"));
  r = run_command("cd " + quoted(dir) + " && " + cli + " new energy My-Energy");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("NAME: expected a lower-case name"));

  write_text(dir + "/CMakeLists.txt", parent);
  r = run_command(cmake + " -S " + quoted(dir) + " -B " + quoted(dir + "/build") + " -DCMAKE_PREFIX_PATH=" +
                  quoted(prefix) + " -DCMAKE_CXX_COMPILER=" + quoted(DEXWRENCH_CXX_COMPILER));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(cmake + " --build " + quoted(dir + "/build") + " -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command("cd " + quoted(dir + "/build") + " && ctest --output-on-failure");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("100% tests passed, 0 tests failed out of 6"));
  std::filesystem::remove_all(dir);
}

// The CLI of a build tree takes its templates and tasks from the source tree.
TEST(Scaffold, TheBuildTreeCliWritesItFromTheSourceTree) {
  const std::string dir = make_temp_dir("dw-scaffold-tree");
  const CommandResult r = run_cli("new optimizer my_opt --out " + quoted(dir + "/opt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(read_text(dir + "/opt/my_opt.json"), HasSubstr(std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/knob_turn.json"));
  EXPECT_THAT(read_text(dir + "/opt/register.cc"), HasSubstr("\"optimizer.my_opt\""));
  EXPECT_THAT(read_text(dir + "/opt/CMakeLists.txt"), HasSubstr("dexwrench_add_external_plugin(NAME my_opt"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/opt.tmp-new"));
  std::filesystem::remove_all(dir);
}

// The doc's energy, register.cc and CMakeLists.txt are the scaffold's (with NAME = my_energy),
// so what the page shows is what the test above compiles.
TEST(Scaffold, TheDocShowsTheScaffoldVerbatim) {
  const std::string doc = read_text(std::string(DEXWRENCH_SOURCE_DIR) + "/docs/writing_plugins.md");
  for (const char* file : {"NAME.cc", "register.cc", "NAME_test.cc"}) {
    std::string text = read_text(std::string(DEXWRENCH_SOURCE_DIR) + "/tools/scaffold/energy/" + file);
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"@NAME@", "my_energy"}, {"@CLASS@", "MyEnergy"}})
      for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    EXPECT_THAT(doc, HasSubstr(text)) << "docs/writing_plugins.md does not show tools/scaffold/energy/" << file;
  }
}

}  // namespace
}  // namespace dexwrench
