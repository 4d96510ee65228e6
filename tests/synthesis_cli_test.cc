// Synthesis end to end through the CLI: a tiny run whose energies fall, determinism,
// and bad pipelines (clear message, non-zero exit, no run folder).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <nlohmann/json.hpp>

#include "dexwrench/cuda.h"
#include "dexwrench/io.h"
#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;

const std::string kTask = std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/box_grasp.json";

// Synthesis needs the CPU-only geometry plugins and urdfdom's hand loader.
#define SKIP_WITHOUT_SYNTHESIS_PLUGINS()                                                   \
  if (!plugin_built("geometry_embree") || !plugin_built("geometry_fcl") || !plugin_built("hand_urdf")) \
  GTEST_SKIP() << "this build has no CPU-only plugins (geometry, penetration, hand loader)"

// The task evaluates in MuJoCo; a build without it (the GPU machine's) runs the synthesis alone.
std::string tiny(const std::string& out) {
  return std::string(plugin_built("eval_mujoco") ? "" : " --set evaluator=null") +
         " -q --set batch=3 --set optimizer.iterations=25 --set gws.metric_samples=2000 --set output=" + out;
}

TEST(SynthesisCli, TinyRunLowersTheEnergyAndWritesTheRunFolder) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-synth");
  const auto r = run_cli("run " + kTask + tiny(dir + "/run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read_text(dir + "/run/summary.json"));
  EXPECT_LT(summary["metrics"]["energy_end"].get<double>(), summary["metrics"]["energy_start"].get<double>());
  EXPECT_EQ(summary["batch"], 3);
  EXPECT_EQ(summary["energies"].size(), 5u);
  for (const char* file : {"poses.npy", "pregrasp.npy", "squeeze.npy", "contact_points.npy", "contact_normals.npy",
                           "energies.npy", "epsilon.npy", "epsilon_t.npy", "penetration_depth.npy",
                           "energy_per_iteration.npy"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/run/" + file)) << file;
  // No temporary folder is left beside the run.
  for (const auto& item : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(item.path().filename().string().find(".tmp"), std::string::npos) << item.path();
}

// gws.epsilon_support adds Eq. 3's epsilon by the support function: one value a pose, never
// above the paper's estimate (the smallest sampled |w_k|) nor the unrefined support bound
// epsilon_t (force closure: the cap is the whole sphere), and in the summary; off, no file.
TEST(SynthesisCli, EpsilonBySupportFunctionIsWrittenWhenAsked) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-synth");
  const auto r = run_cli("run " + kTask + tiny(dir + "/on") +
                         " --set batch=6 --set optimizer.iterations=150 --set evaluator=null --set gws.epsilon_support=true");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read_text(dir + "/on/summary.json"));
  const auto support = summary["per_pose"]["epsilon_support"].get<std::vector<double>>();
  const auto epsilon = summary["per_pose"]["epsilon"].get<std::vector<double>>();
  const auto epsilon_t = summary["per_pose"]["epsilon_t"].get<std::vector<double>>();
  ASSERT_EQ(support.size(), 6u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/on/epsilon_support.npy"));
  double lower = 0;
  for (std::size_t b = 0; b < support.size(); ++b) {
    EXPECT_GE(support[b], 0.0);
    EXPECT_LE(support[b], epsilon[b] + 1e-9) << b;
    EXPECT_LE(support[b], epsilon_t[b] * (1 + 1e-6) + 1e-9) << b;
    lower += epsilon[b] - support[b];
  }
  EXPECT_GT(lower, 0.0);  // the paper's estimate lies above it (docs/gws.md)
  EXPECT_NEAR(summary["metrics"]["epsilon_support_mean"].get<double>(),
              std::accumulate(support.begin(), support.end(), 0.0) / support.size(), 1e-12);
  // Its epsilon_t, written beside it: with the whole sphere as the TWS the job reuses the
  // walk (support_epsilon_t's own equality with support_epsilon there: SupportEpsilonT).
  EXPECT_EQ(summary["per_pose"]["epsilon_t_support"].get<std::vector<double>>(), support);
  EXPECT_TRUE(std::filesystem::exists(dir + "/on/epsilon_t_support.npy"));
  ASSERT_EQ(run_cli("run " + kTask + tiny(dir + "/off")).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/off/epsilon_support.npy"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/off/epsilon_t_support.npy"));
  // A 40-degree cap: its own walk, never above the samples' epsilon_t, never (beyond the
  // walks' precision) below epsilon, since the cap's rays are some of all rays.
  const auto cap = run_cli("run " + kTask + tiny(dir + "/cap") +
                           " --set batch=6 --set optimizer.iterations=150 --set evaluator=null"
                           " --set gws.epsilon_support=true --set task.tws.gamma_deg=40 --set restarts=0");
  ASSERT_EQ(cap.exit_code, 0) << cap.output;
  const auto capped = nlohmann::json::parse(read_text(dir + "/cap/summary.json"))["per_pose"];
  const auto eps = capped["epsilon_support"].get<std::vector<double>>();
  const auto eps_t = capped["epsilon_t_support"].get<std::vector<double>>();
  const auto sampled_t = capped["epsilon_t"].get<std::vector<double>>();
  ASSERT_EQ(eps_t.size(), 6u);
  for (std::size_t b = 0; b < eps_t.size(); ++b) {
    EXPECT_LE(eps_t[b], sampled_t[b] * (1 + 1e-6) + 1e-9) << b;
    EXPECT_GE(eps_t[b], 0.99 * eps[b] - 1e-9) << b;
  }
}

TEST(SynthesisCli, SameSeedSamePoses) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-synth");
  ASSERT_EQ(run_cli("run " + kTask + tiny(dir + "/a")).exit_code, 0);
  ASSERT_EQ(run_cli("run " + kTask + tiny(dir + "/b")).exit_code, 0);
  ASSERT_EQ(run_cli("run " + kTask + tiny(dir + "/c") + " --set seed=7").exit_code, 0);
  EXPECT_EQ(read_text(dir + "/a/poses.npy"), read_text(dir + "/b/poses.npy"));
  EXPECT_NE(read_text(dir + "/a/poses.npy"), read_text(dir + "/c/poses.npy"));
}

TEST(SynthesisCli, BadPipelinesAreRefusedWithTheirPath) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-synth");
  // A broken URDF beside a copy of the Allegro sidecar; an empty and an open mesh.
  const std::string hands = std::string(DEXWRENCH_SOURCE_DIR) + "/hands/allegro/";
  write_text(dir + "/broken/allegro.json", read_text(hands + "allegro.json"));
  write_text(dir + "/broken/allegro.urdf", "<robot name='allegro'><link name='base_link'></robot");
  write_text(dir + "/empty.obj", "# nothing\n");
  write_text(dir + "/open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  struct Case {
    std::string set, message;
  };
  const std::vector<Case> cases = {
      {"'energies[1].type=energy.nope'", "energies[1].type: unknown energy plugin 'energy.nope'"},
      {"'energies[2].weight=-1'", "energies[2].weight: expected a number >= 0, got -1"},
      {"'task.fingers=[\"thumb\",\"pinky\"]'", "task.fingers[1]: unknown finger 'pinky' for allegro"},
      {"hand.path=" + dir + "/missing.json", "missing.json"},
      {"hand.path=" + dir + "/broken/allegro.json", "allegro.urdf"},
      {"'object={\"type\":\"object.mesh\",\"path\":\"" + dir + "/empty.obj\"}'", "empty.obj"},
      {"'object={\"type\":\"object.mesh\",\"path\":\"" + dir + "/open.obj\",\"repair\":false}'", "not watertight"},
      {"'task.mu=-0.5'", "task.mu: expected a number in"},
      {"'optimizer.iterations=-3'", "optimizer.iterations: expected an integer"},
      {"'task.tws.w=[0,0,0,0,0,0]'", "task.tws"},
      {"task.tws.gamma_deg=30 --set restarts=1", "restarts: restarts need a force-closure task"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli("run " + kTask + " -q --set " + c.set + " --set output=" + dir + "/out");
    EXPECT_EQ(r.exit_code, 1) << c.set << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.set;
    EXPECT_THAT(r.output, HasSubstr("box_grasp.json")) << "the message names the pipeline file: " << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << c.set;
  }
}

// Restarts start again the poses whose balanced squeeze leaves a net wrench, and only those.
TEST(SynthesisCli, RestartsRedoThePosesThatCannotHoldThemselves) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-synth");
  const std::string common = " -q --set batch=6 --set optimizer.iterations=80 --set gws.metric_samples=2000"
                             " --set evaluator=null --set squeeze_force=5";
  ASSERT_EQ(run_cli("run " + kTask + common + " --set restarts=0 --set output=" + dir + "/none").exit_code, 0);
  const auto r = run_cli("run " + kTask + common + " --set restarts=1 --set restart_imbalance=0.1 --set output=" +
                         dir + "/one");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read_text(dir + "/one/summary.json"));
  const auto restarted = summary["optimizer"]["restarted_per_round"];
  ASSERT_EQ(restarted.size(), 1u);
  const std::int64_t redone = restarted[0].get<std::int64_t>();
  // At 80 iterations some poses cannot hold themselves yet (2 of 6 here); these, and only these, changed.
  EXPECT_GT(redone, 0);
  EXPECT_LT(redone, 6);
  const std::vector<double> a = read_npy(dir + "/none/poses.npy"), b = read_npy(dir + "/one/poses.npy");
  ASSERT_EQ(a.size(), b.size());
  const std::size_t D = a.size() / 6;
  std::int64_t changed = 0;
  for (std::size_t p = 0; p < 6; ++p)
    changed += !std::equal(a.begin() + p * D, a.begin() + (p + 1) * D, b.begin() + p * D);
  EXPECT_EQ(changed, redone);
}

// The queries of the GPU path (geometry.bvh, penetration.bvh) on the CPU backend; then the
// backend choice: "cuda" is refused with a reason where there is no GPU, "auto" runs on what
// there is and says which.
TEST(SynthesisCli, BackendsAndTheGpuQueriesOnTheCpu) {
  if (!plugin_built("geometry_bvh") || !plugin_built("hand_urdf")) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  const std::string dir = make_temp_dir("dw-synth");
  const std::string bvh =
      " --set 'geometry={\"type\":\"geometry.bvh\",\"sdf_resolution\":64,\"sdf_padding\":0.03}'"
      " --set 'penetration={\"type\":\"penetration.bvh\"}'";
  const auto r = run_cli("run " + kTask + tiny(dir + "/bvh") + bvh);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read_text(dir + "/bvh/summary.json"));
  EXPECT_LT(summary["metrics"]["energy_end"].get<double>(), summary["metrics"]["energy_start"].get<double>());
  EXPECT_EQ(summary["timing"]["backend"], "cpu");

  const auto automatic = run_cli("run " + kTask + tiny(dir + "/auto") + bvh + " --set backend=auto");
  ASSERT_EQ(automatic.exit_code, 0) << automatic.output;
  const auto chosen = nlohmann::json::parse(read_text(dir + "/auto/summary.json"))["timing"];
  if (cuda_available()) {
    EXPECT_EQ(chosen["backend"], "cuda");
    EXPECT_GT(chosen["cuda"]["gpu_memory_mb"].get<double>(), 0.0);
  } else {
    EXPECT_EQ(chosen["backend"], "cpu");
    const auto refused = run_cli("run " + kTask + tiny(dir + "/cuda") + bvh + " --set backend=cuda");
    EXPECT_EQ(refused.exit_code, 1);
    EXPECT_THAT(refused.output, HasSubstr("backend: \"cuda\" asked for, but"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/cuda"));
  }
}

// Several objects in one batch: one run folder per object and their index; each object's
// poses are those of a run on that object alone (CPU); on a GPU one launch holds them all.
TEST(SynthesisCli, SeveralObjectsInOneBatch) {
  if (!plugin_built("geometry_bvh") || !plugin_built("hand_urdf")) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  const std::string dir = make_temp_dir("dw-synth");
  const std::string objects =
      " --set 'geometry={\"type\":\"geometry.bvh\",\"sdf_resolution\":32,\"sdf_padding\":0.03}'"
      " --set 'penetration={\"type\":\"penetration.bvh\"}'"
      " --set 'object={\"type\":\"object.procedural\",\"count\":3,\"seed\":0}'";
  const auto r = run_cli("run " + kTask + tiny(dir + "/all") + objects + " --set object_count=0" +
                         (plugin_built("eval_mujoco") ? " --set 'evaluator={\"type\":\"evaluator.mujoco\"}'" : ""));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto index = nlohmann::json::parse(read_text(dir + "/all/objects.json"));
  ASSERT_EQ(index["objects"].size(), 3u);
  for (std::int64_t k = 0; k < 3; ++k) {
    const auto& entry = index["objects"][k];
    EXPECT_EQ(entry["object_index"], k);
    const auto summary = nlohmann::json::parse(read_text(dir + "/all/" + entry["folder"].get<std::string>() + "/summary.json"));
    EXPECT_EQ(summary["batch"], 3);
    EXPECT_EQ(summary["object"], entry["object"]);
    EXPECT_EQ(summary["settings"]["object_index"], k) << "eval and view rebuild this object alone";
    EXPECT_EQ(summary["metrics"], entry["metrics"]);
    if (plugin_built("eval_mujoco")) {
      EXPECT_TRUE(entry["metrics"].contains("simulation_success"));
    }
  }
  EXPECT_NE(index["objects"][0]["object"], index["objects"][1]["object"]);
  const auto one = run_cli("run " + kTask + tiny(dir + "/one") + objects + " --set object_index=1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(read_text(dir + "/one/poses.npy"),
            read_text(dir + "/all/" + index["objects"][1]["folder"].get<std::string>() + "/poses.npy"));

  // eval and view name the way to a run folder.
  for (const char* command : {"eval ", "view "}) {
    const auto r = run_cli(command + dir + "/all");
    EXPECT_EQ(r.exit_code, 1) << command;
    EXPECT_THAT(r.output, HasSubstr("holds the run folders of")) << command << r.output;
  }
  const auto too_many = run_cli("run " + kTask + tiny(dir + "/bad") + objects + " --set object_index=1 --set object_count=3");
  EXPECT_EQ(too_many.exit_code, 1);
  EXPECT_THAT(too_many.output, HasSubstr("object_count: objects 1..3 asked for, but the object block yields 3"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad"));

  if (!cuda_available()) return;
  const auto gpu = run_cli("run " + kTask + tiny(dir + "/gpu") + objects + " --set object_count=0 --set backend=cuda");
  ASSERT_EQ(gpu.exit_code, 0) << gpu.output;
  const auto gpu_index = nlohmann::json::parse(read_text(dir + "/gpu/objects.json"));
  ASSERT_EQ(gpu_index["objects"].size(), 3u);
  const auto timing = nlohmann::json::parse(
      read_text(dir + "/gpu/" + gpu_index["objects"][2]["folder"].get<std::string>() + "/summary.json"))["timing"];
  EXPECT_EQ(timing["objects_in_batch"], 3);
  EXPECT_EQ(timing["cuda"]["poses_in_batch"], 9);
  for (std::int64_t k = 0; k < 3; ++k)
    EXPECT_LT(gpu_index["objects"][k]["metrics"]["energy_end"].get<double>(),
              gpu_index["objects"][k]["metrics"]["energy_start"].get<double>());
}

}  // namespace
}  // namespace dexwrench
