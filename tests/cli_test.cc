// The CLI end to end: `dexwrench gws` output and bad inputs (clear message, non-zero exit,
// no output file).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;

const char* kContacts = R"({"points": [[0.05,0,0],[-0.05,0,0],[0,0.05,0],[0,-0.05,0],[0,0,0.05]],
  "normals": [[-1,0,0],[1,0,0],[0,-1,0],[0,1,0],[0,0,-1]]})";

TEST(Cli, GwsWritesTheContractedOutput) {
  const std::string dir = make_temp_dir("dw-cli");
  write_text(dir + "/c.json", kContacts);
  const auto r = run_cli("gws --contacts " + dir + "/c.json --mu 0.5 --samples 1000 --delta 15 --seed 3 --out " + dir + "/o.json --npy");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = nlohmann::json::parse(read_text(dir + "/o.json"));
  ASSERT_EQ(out["directions"].size(), 1000u);
  ASSERT_EQ(out["points"].size(), 1000u);
  ASSERT_EQ(out["points"][0].size(), 6u);
  EXPECT_GT(out["epsilon"].get<double>(), 0.0);
  EXPECT_NEAR(out["center"][0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(out["center"][2].get<double>(), 0.01, 1e-12);
  EXPECT_GT(out["scale"].get<double>(), 0.04);
  EXPECT_TRUE(std::filesystem::exists(dir + "/o.json.points.npy"));
  // Same seed, same output; the soft contact model also runs.
  const auto r2 = run_cli("gws --contacts " + dir + "/c.json --mu 0.5 --samples 1000 --delta 15 --seed 3 --out " + dir + "/o2.json");
  EXPECT_EQ(nlohmann::json::parse(read_text(dir + "/o2.json"))["points"], out["points"]);
  EXPECT_EQ(run_cli("gws --contacts " + dir + "/c.json --model sfc --mu 0.5 --mu2 0.1 --samples 100 --no-normalize --out " + dir + "/o3.json").exit_code, 0);
  // No --tws, no epsilon_t; with one, both of its values, the refined one no larger; with
  // the whole sphere as the TWS, epsilon_t by the support function is epsilon's.
  EXPECT_FALSE(out.contains("epsilon_t"));
  const std::string base = "gws --contacts " + dir + "/c.json --mu 0.5 --samples 2000 --delta 0 --out " + dir;
  ASSERT_EQ(run_cli(base + "/t.json --tws 0,0,2,0,0,0 --gamma 30").exit_code, 0);
  const auto t = nlohmann::json::parse(read_text(dir + "/t.json"));
  EXPECT_EQ(t["tws"], nlohmann::json::parse("[0,0,1,0,0,0]"));
  EXPECT_EQ(t["gamma_deg"].get<double>(), 30.0);
  EXPECT_GT(t["epsilon_t_support"].get<double>(), 0.0);
  EXPECT_LE(t["epsilon_t_support"].get<double>(), t["epsilon_t"].get<double>() * (1 + 1e-9));
  EXPECT_GE(t["epsilon_t_support"].get<double>(), t["epsilon_support"].get<double>() * (1 - 1e-2));
  ASSERT_EQ(run_cli(base + "/s.json --tws 1,0,0,0,0,0").exit_code, 0);
  const auto sphere = nlohmann::json::parse(read_text(dir + "/s.json"));
  EXPECT_EQ(sphere["epsilon_t_support"], sphere["epsilon_support"]);
}

struct BadCase {
  const char* contacts;
  const char* flags;
  const char* message;
};

TEST(Cli, GwsRejectsBadInputWithAClearMessage) {
  const std::string dir = make_temp_dir("dw-cli");
  const BadCase cases[] = {
      {R"({"points": [[0,0,0]], "normals": [[0,0,0]]})", "--mu 0.5", "normals[0]: expected a unit inward normal, got length 0"},
      {R"({"points": [[0,0,0]], "normals": [[NaN,0,1]]})", "--mu 0.5", "malformed JSON"},
      {R"({"points": [[0,0,"x"]], "normals": [[0,0,1]]})", "--mu 0.5", "points[0]: expected 3 finite numbers"},
      {R"({"points": [[0,0,0],[1,0,0]], "normals": [[0,0,1]]})", "--mu 0.5", "points and normals differ in count"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0", "mu: expected a friction coefficient > 0"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu -1", "mu: expected a friction coefficient > 0"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --samples 0", "--samples: expected K >= 1"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --delta 50", "delta_deg: expected a number in [0, 45]"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --model sfc", "mu2: the soft contact needs"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --backend cuda", "--backend cuda"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]],)", "--mu 0.5", "c.json: malformed JSON at line 1"},
      {R"({"normals": [[0,0,1]]})", "--mu 0.5", "points: expected an array"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --tws 0,0,0,0,0,0", "--tws/--gamma: tws.w: expected a non-zero"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --tws 0,0,1,0,0,0 --gamma 200", "tws.gamma_deg: expected a number in [0, 180]"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --tws 0,0,1", "--tws: At least 6 required"},
      {R"({"points": [[0,0,0]], "normals": [[0,0,1]]})", "--mu 0.5 --gamma 30", "--gamma requires --tws"},
  };
  for (const BadCase& c : cases) {
    write_text(dir + "/c.json", c.contacts);
    std::filesystem::remove(dir + "/o.json");
    const auto r = run_cli(std::string("gws --contacts ") + dir + "/c.json " + c.flags + " --out " + dir + "/o.json");
    if (std::string(c.flags).find("cuda") != std::string::npos && r.exit_code == 0) continue;  // a GPU is present
    EXPECT_NE(r.exit_code, 0) << c.flags;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.contacts << " " << c.flags;
    EXPECT_FALSE(std::filesystem::exists(dir + "/o.json")) << "a failed run left an output file";
  }
  EXPECT_THAT(run_cli("gws --contacts " + dir + "/none.json --mu 0.5 --out " + dir + "/o.json").output,
              HasSubstr("none.json: cannot open file"));
}

TEST(Cli, RunRejectsBadPipelines) {
  const std::string dir = make_temp_dir("dw-cli");
  write_text(dir + "/unknown.json", R"({"type": "job.nope"})");
  auto r = run_cli("run " + dir + "/unknown.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("unknown.json: type: unknown job plugin 'job.nope'"));
  write_text(dir + "/broken.json", "{\"type\": ");
  r = run_cli("run " + dir + "/broken.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("broken.json: malformed JSON"));
  r = run_cli("run " + dir + "/missing.json");
  EXPECT_THAT(r.output, HasSubstr("missing.json: cannot open file"));
}

TEST(Cli, PluginsListsKeys) {
  const auto r = run_cli("plugins");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("contact.pcf"));
  EXPECT_THAT(r.output, HasSubstr("delta_deg"));
  EXPECT_THAT(run_cli("plugins contact.nope").output, HasSubstr("unknown plugin 'contact.nope'"));
}

// Nested blocks list their keys as block.key; the default column lines up however long the names.
TEST(Cli, PluginsListsNestedKeysInAlignedColumns) {
  const auto r = run_cli("plugins job.synthesis");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {" task.tws.w ", " task.tws.gamma_deg ", " task.articulation.axis ", " gws.samples ", " gws.touch_threshold "})
    EXPECT_THAT(r.output, HasSubstr(key));
  std::set<std::size_t> columns;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);)
    if (line.find(" default ") != std::string::npos && line.rfind("    ", 0) == 0 && line[4] != ' ')
      columns.insert(line.find(" default "));
  EXPECT_EQ(columns.size(), 1u) << r.output;
}

}  // namespace
}  // namespace dexwrench
