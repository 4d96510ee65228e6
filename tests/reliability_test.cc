// Bad input and faults as a user meets them (docs/reliability.md): each gives a message
// that says what to fix and a documented exit code, and loses nothing on disk.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unistd.h>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "dexwrench/mesh.h"
#include "dexwrench/pipeline.h"
#include "test_util.h"

namespace dexwrench {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using namespace dexwrench::testing;

const std::string kTask = std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/knob_turn.json";
const char* kTiny = " -q --set batch=2 --set optimizer.iterations=5";

#define SKIP_WITHOUT_SYNTHESIS_PLUGINS()                                                                  \
  if (!plugin_built("geometry_embree") || !plugin_built("geometry_fcl") || !plugin_built("hand_urdf")) \
  GTEST_SKIP() << "this build has no CPU-only plugins (geometry, penetration, hand loader)"

TEST(Reliability, OutputThatIsNotARunFolderIsRefusedAndKept) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-rel");
  write_text(dir + "/mine/notes.txt", "hi");
  auto r = run_cli("run " + kTask + kTiny + " --set output=" + dir + "/mine");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("mine: exists and is not a dexwrench run folder (no .dexwrench-run marker)"));
  EXPECT_EQ(read_text(dir + "/mine/notes.txt"), "hi");
  // A plain file at the path is not replaced either.
  write_text(dir + "/file", "data");
  r = run_cli("run " + kTask + kTiny + " --set output=" + dir + "/file");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("file: exists and is not a folder"));
  EXPECT_EQ(read_text(dir + "/file"), "data");
  // The working folder (and so any folder above it).
  r = run_command("cd " + dir + " && " + DEXWRENCH_CLI + " run " + kTask + kTiny + " --set output=.");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(".: is the working folder or above it"));
  EXPECT_TRUE(fs::exists(dir + "/file"));
}

TEST(Reliability, RunFolderOfOursIsReplacedAndStaleTemporariesGo) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-rel");
  auto r = run_cli("run " + kTask + kTiny + " --set output=" + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir + "/run/" + kRunFolderMarker));
  // Left by runs that were killed: the older naming, and a process id that cannot exist
  // (above Linux's largest pid); a temporary folder of a live process (ours) stays.
  fs::create_directories(dir + "/run.tmp-123456");
  fs::create_directories(dir + "/run.tmp-99999999-7");
  const std::string live = dir + "/run.tmp-" + std::to_string(::getpid()) + "-7";
  fs::create_directories(live);
  fs::create_directories(dir + "/run.tmpx");  // not ours: never touched
  r = run_cli("run " + kTask + kTiny + " --set output=" + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/run.tmp-123456"));
  EXPECT_FALSE(fs::exists(dir + "/run.tmp-99999999-7"));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(dir + "/run.tmpx"));
  EXPECT_TRUE(fs::exists(dir + "/run/summary.json"));
}

TEST(Reliability, MessagesSayWhatToFix) {
  const std::string dir = make_temp_dir("dw-rel");
  write_text(dir + "/big.json", "{\"extends\": \"" + kTask + "\",\n \"energies\": [{}, {\"weight\": 1e999}]}");
  struct Case {
    std::string arguments;
    int exit_code;
    std::string message;
  };
  const Case cases[] = {
      {"run " + dir + "/big.json", 1,
       "big.json: energies[1].weight: number overflow parsing '1e999' (larger than a double can hold) at line 2"},
      {"rnu " + dir + "/big.json", 2, "unknown command 'rnu'; did you mean 'run'?"},
      {"gws --contacts c.json --mu 0.5 --samples 1e9 --out o.json", 2,
       "--samples: expected a whole number written in digits (e.g. 100000), got '1e9'"},
      {"run " + kTask + " --set 'energies=[1,'", 1, "--set energies=[1,: the value: malformed JSON at line 1"},
      {"run " + kTask + " --set optimizer..iterations=3", 1,
       "--set optimizer..iterations=3: empty key in 'optimizer..iterations'"},
      {"run " + dir, 1, ": is a folder, not a JSON file"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli(c.arguments);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.arguments << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.arguments;
    EXPECT_THAT(r.output, Not(HasSubstr("internal"))) << c.arguments;
  }
}

TEST(Reliability, MemoryIsEstimatedBeforeTheWork) {
  const std::string dir = make_temp_dir("dw-rel");
  write_text(dir + "/c.json", R"({"points": [[0,0,0]], "normals": [[0,0,1]]})");
  auto r = run_cli("gws --contacts " + dir + "/c.json --mu 0.5 --samples 100000000000 --out " + dir + "/o.json");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--samples 100000000000 needs about 52000.0 GB of memory, but"));
  EXPECT_FALSE(fs::exists(dir + "/o.json"));
  if (!plugin_built("geometry_embree") || !plugin_built("geometry_fcl") || !plugin_built("hand_urdf")) return;
#if defined(__SANITIZE_ADDRESS__)
  return;  // AddressSanitizer reserves terabytes of address space: no ulimit -v under it
#endif
  // A million poses under a 3 GB address-space limit: refused at once, not after a minute.
  r = run_command("ulimit -v 3000000 && " + std::string(DEXWRENCH_CLI) + " run " + kTask +
                  " -q --set batch=1000000 --set output=" + dir + "/run");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("batch 1000000 needs about"));
  EXPECT_THAT(r.output, HasSubstr("use a smaller batch"));
  EXPECT_FALSE(fs::exists(dir + "/run"));
}

TEST(Reliability, GwsOutputIsAllOrNothing) {
  const std::string dir = make_temp_dir("dw-rel");
  write_text(dir + "/c.json", R"({"points": [[0.05,0,0],[-0.05,0,0],[0,0.05,0],[0,-0.05,0],[0,0,0.05]],
    "normals": [[-1,0,0],[1,0,0],[0,-1,0],[0,1,0],[0,0,-1]]})");
  // The JSON cannot be put in place (a folder holds its name): no .npy file is left.
  write_text(dir + "/o.json/keep", "x");
  const auto r = run_cli("gws --contacts " + dir + "/c.json --mu 0.5 --samples 100 --npy --out " + dir + "/o.json");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("o.json: cannot rename temporary file"));
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir)) left.push_back(entry.path().filename().string());
  EXPECT_THAT(left, ::testing::UnorderedElementsAre("c.json", "o.json"));
}

TEST(Reliability, TableResumesFromItsFinishedCells) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-rel");
  const nlohmann::json table = {
      {"type", "job.task_table"},
      {"name", "t"},
      {"output", dir + "/table"},
      {"set", {"batch=2", "optimizer.iterations=5"}},
      {"tasks", {{{"name", "knob"}, {"path", kTask}}}},
      {"methods", {{{"name", "a"}}, {{"name", "b"}, {"set", {"seed=1"}}}}}};
  write_text(dir + "/table.json", table.dump());
  auto r = run_cli("run " + dir + "/table.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, Not(HasSubstr("reused")));
  // A table stopped in its second cell: that cell's run folder is not there.
  fs::remove_all(dir + "/table/knob/b");
  r = run_cli("run " + dir + "/table.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("knob / a (1 of 2): finished earlier, reused"));
  EXPECT_THAT(r.output, HasSubstr("== knob / b (2 of 2)\n"));
  EXPECT_THAT(r.output, HasSubstr("1 cells reused from an earlier run"));
  // Other settings are other cells: nothing is reused.
  r = run_cli("run " + dir + "/table.json --set 'set=[\"batch=3\",\"optimizer.iterations=5\"]'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, Not(HasSubstr("reused")));
  EXPECT_EQ(nlohmann::json::parse(read_text(dir + "/table/knob/a/summary.json"))["batch"], 3);
}

TEST(Reliability, Utf16MeshesAreNamedAsSuch) {
  const std::u16string text = u"\ufeffv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string bytes(reinterpret_cast<const char*>(text.data()), 2 * text.size());
  EXPECT_THAT([&] { parse_mesh(bytes, ".obj", "u.obj"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("u.obj: the file is UTF-16 text (little-endian, with a byte-order mark)")));
  // Without a byte-order mark too.
  EXPECT_THAT([&] { parse_mesh(bytes.substr(2), ".ply", "u.ply"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("u.ply: the file is UTF-16 text")));
}

TEST(Reliability, ContextKeepsInternalErrorsInternal) {
  EXPECT_THAT([] {
    try {
      throw Error("expected a number");
    } catch (...) {
      rethrow_with_context("p.json: batch");
    }
  }, ::testing::ThrowsMessage<Error>(HasSubstr("p.json: batch: expected a number")));
  // A defect (an out-of-range index in our code) is no user error: exit 3, not 1.
  try {
    try {
      throw std::out_of_range("vector::at");
    } catch (...) {
      rethrow_with_context("p.json: energies[0]");
    }
    FAIL() << "nothing thrown";
  } catch (const Error&) {
    FAIL() << "an internal error became a user error";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("p.json: energies[0]: vector::at"));
  }
}

}  // namespace
}  // namespace dexwrench
