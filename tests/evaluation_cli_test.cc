// Physics evaluation end to end through the CLI: a synthesis run with an evaluator,
// `dexwrench eval` and `dexwrench mjcf` on its folder, bad evaluator settings, and a
// small Table III run that writes its table.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;

const std::string kSource = DEXWRENCH_SOURCE_DIR;

#define SKIP_WITHOUT_EVALUATION_PLUGINS()                                                                    \
  if (!plugin_built("geometry_embree") || !plugin_built("geometry_fcl") || !plugin_built("hand_urdf") ||   \
      !plugin_built("eval_mujoco"))                                                                         \
  GTEST_SKIP() << "this build has no CPU-only plugins (geometry, hand loader, MuJoCo evaluator)"

// A few poses of the knob task, evaluated with short tests.
std::string tiny_knob(const std::string& out) {
  return "run " + kSource + "/tasks/table3/knob2.json -q --set batch=3 --set optimizer.iterations=30" +
         " --set gws.metric_samples=2000 --set evaluator.steps=30 --set output=" + out;
}

TEST(EvaluationCli, SynthesisWithAnEvaluatorThenEvalAndMjcf) {
  SKIP_WITHOUT_EVALUATION_PLUGINS();
  const std::string dir = make_temp_dir("dw-eval");
  const auto r = run_cli(tiny_knob(dir + "/run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("simulation success"));
  auto summary = nlohmann::json::parse(read_text(dir + "/run/summary.json"));
  ASSERT_TRUE(summary["metrics"].contains("simulation_success"));
  EXPECT_EQ(summary["per_pose"]["sim_success"].size(), 3u);
  EXPECT_EQ(summary["settings"]["task"]["articulation"]["type"], "hinge");
  for (const char* file : {"sim_success.npy", "sim_translation.npy", "sim_rotation.npy", "sim_penetration.npy"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/run/" + file)) << file;

  // Re-evaluation with a load no pinch holds: every pose fails, and the summary says so.
  const auto e = run_cli("eval " + dir + "/run -q --set evaluator.torque=50 --set evaluator.steps=30");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  summary = nlohmann::json::parse(read_text(dir + "/run/summary.json"));
  EXPECT_EQ(summary["metrics"]["simulation_success"].get<double>(), 0.0);
  EXPECT_EQ(summary["evaluation"]["evaluator"]["torque"], 50);
  int failures = 0;  // the failure classes add up to the failures
  for (const auto& f : summary["evaluation"]["failures"].items()) failures += f.value().get<int>();
  EXPECT_EQ(failures, 3);
  EXPECT_THAT(e.output, HasSubstr("failed: "));

  // One pose as MJCF, from another working folder.
  const auto x = run_command("cd / && " + std::string(DEXWRENCH_CLI) + " mjcf " + dir + "/run --pose 2 --out " + dir +
                             "/pose2.xml");
  ASSERT_EQ(x.exit_code, 0) << x.output;
  const std::string xml = read_text(dir + "/pose2.xml");
  EXPECT_THAT(xml, HasSubstr("<mujoco"));
  EXPECT_THAT(xml, HasSubstr("mocap=\"true\""));
  EXPECT_THAT(xml, HasSubstr("<key name=\"grasp\""));
  EXPECT_THAT(xml, HasSubstr("<key name=\"pregrasp\""));
  EXPECT_THAT(xml, HasSubstr("protocol settled"));  // a knob: the task-oriented protocol
  const auto bad_pose = run_cli("mjcf " + dir + "/run --pose 3 --out " + dir + "/pose3.xml");
  EXPECT_NE(bad_pose.exit_code, 0);
  EXPECT_THAT(bad_pose.output, HasSubstr("out of range"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/pose3.xml"));
}

TEST(EvaluationCli, BadEvaluatorSettingsAreRefusedWithTheirPath) {
  SKIP_WITHOUT_EVALUATION_PLUGINS();
  const std::string dir = make_temp_dir("dw-eval");
  const struct {
    std::string set, expected;
  } cases[] = {{"evaluator.condim=2", "evaluator.condim: expected 1, 3, 4 or 6"},
               {"evaluator.steps=-1", "evaluator.steps"},
               {"evaluator.force=-1", "evaluator.force"},
               {"evaluator.squeeze=hard", "evaluator.squeeze"},
               {"evaluator.gravity=1", "gravity"},
               {"task.articulation.type=ball", "task.articulation.type"}};
  for (const auto& c : cases) {
    const auto r = run_cli(tiny_knob(dir + "/bad") + " --set " + c.set);
    EXPECT_NE(r.exit_code, 0) << c.set;
    EXPECT_THAT(r.output, HasSubstr(c.expected)) << c.set;
    EXPECT_THAT(r.output, HasSubstr("knob2.json")) << c.set;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad")) << c.set;
  }
  const auto none = run_cli("eval " + dir + " -q");
  EXPECT_NE(none.exit_code, 0);
  EXPECT_THAT(none.output, HasSubstr("summary.json does not exist"));
}

TEST(EvaluationCli, SmallTableThreeRunWritesItsTableBesideThePapers) {
  SKIP_WITHOUT_EVALUATION_PLUGINS();
  const std::string dir = make_temp_dir("dw-table3");
  const auto r = run_cli("run " + kSource + "/tasks/paper/table3.json -q --set size=quick --set output=" + dir +
                         " --set 'set=[\"size=quick\",\"batch=2\",\"optimizer.iterations=10\",\"evaluator.steps=20\","
                         "\"gws.metric_samples=1000\"]'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = read_text(dir + "/table3.md");
  EXPECT_THAT(md, HasSubstr("| Ours (paper) | 75 | 73 | 58 | 51 | 97 | 97 | 99 | 74 | 62 | 40 | 72.6 |"));
  EXPECT_THAT(md, HasSubstr("| Baseline |"));
  const auto table = nlohmann::json::parse(read_text(dir + "/table3.json"));
  EXPECT_EQ(table["rows"].size(), 40u);
  for (const auto& row : table["rows"]) {
    EXPECT_GE(row["ss"].get<double>(), 0.0);
    EXPECT_LE(row["ss"].get<double>(), 100.0);
    EXPECT_EQ(row["batch"], 2);
  }
}

}  // namespace
}  // namespace dexwrench
