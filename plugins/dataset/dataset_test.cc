// The dataset job's pieces that need no whole process: the .npz writer and its reader, and the
// object source's one-at-a-time meshes (the process checks are dataset_check.py).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "npz.h"
#include "object_procedural.h"
#include "test_util.h"

namespace dexwrench {
namespace {

TEST(Npz, MembersComeBackWithTheirBytesAndChecksums) {
  dataset::NpzWriter npz;
  npz.add("a", std::vector<double>{1, 2, 3, 4, 5, 6}, {2, 3});
  npz.add("i", std::vector<std::int32_t>{-1, 7}, {2});
  npz.add_strings("s", {"", "force +x"});
  npz.add_raw("record.json", "{\"index\": 3}\n");
  const std::string path = std::filesystem::temp_directory_path() / "dw_npz_test.npz";
  write_file_atomic(path, npz.bytes());
  const auto members = dataset::read_npz_members(path);
  ASSERT_EQ(members.size(), 4u);
  EXPECT_EQ(members.at("a.npy"), npy_bytes(std::vector<double>{1, 2, 3, 4, 5, 6}, {2, 3}));
  EXPECT_EQ(members.at("record.json"), "{\"index\": 3}\n");
  const std::string& s = members.at("s.npy");
  EXPECT_NE(s.find("'descr': '<U8'"), std::string::npos);
  EXPECT_NE(s.find("'shape': (2,)"), std::string::npos);
  EXPECT_EQ(s.size() % 4, 0u);
  EXPECT_EQ(members.at("i.npy").substr(members.at("i.npy").size() - 8), std::string("\xff\xff\xff\xff\x07\0\0\0", 8));

  // A file cut short (what a kill during a plain write would leave) is refused, not read.
  const std::string bytes = npz.bytes();
  const std::string cut = path + ".cut";
  write_file_atomic(cut, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(dataset::read_npz_members(cut), Error);
  std::string flipped = bytes;
  const std::size_t at = bytes.find("\"index\"");  // inside record.json: the checksum catches it
  ASSERT_NE(at, std::string::npos);
  flipped[at + 1] = 'I';
  write_file_atomic(cut, flipped);
  EXPECT_THROW(dataset::read_npz_members(cut), Error);
  std::remove(path.c_str());
  std::remove(cut.c_str());
}

TEST(ProceduralObjects, OneAtATimeIsTheSameAsAll) {
  const Config config = Config::parse_text(R"({"count": 9, "seed": 4, "decomposition": false})",
                                           objects::ProceduralObjects::keys(), "test");
  const objects::ProceduralObjects source(config);
  const std::vector<TriangleMesh> all = source.meshes();
  ASSERT_EQ(source.count(), 9);
  for (std::int64_t i = 0; i < source.count(); ++i) {
    const TriangleMesh one = source.mesh(i);
    EXPECT_EQ(one.name, all[i].name);
    EXPECT_EQ(one.vertices, all[i].vertices);
    EXPECT_EQ(one.triangles, all[i].triangles);
  }
}

// Refused before any work, and nothing of the user's is touched.
TEST(DatasetCli, OutputsThatAreNotThisDatasetAndBadShardsAreRefused) {
  if (!testing::plugin_built("dataset") || !testing::plugin_built("hand_urdf")) GTEST_SKIP() << "no job.dataset here";
  const std::string dir = testing::make_temp_dir("dw-dataset");
  const std::string pipeline = dir + "/d.json";
  write_file_atomic(pipeline, std::string(R"({"extends": ")") + DEXWRENCH_SOURCE_DIR +
                                  R"(/tasks/box_grasp.json", "type": "job.dataset", "sizes": null,
    "object": {"type": "object.procedural", "count": 3, "shape": null, "size": null, "name": null}})");
  write_file_atomic(dir + "/mine/notes.txt", "hi");
  auto r = testing::run_cli("dataset " + pipeline + " -q --set output=" + dir + "/mine");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("mine exists and is not a dexwrench dataset folder"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/mine/notes.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/mine/objects"));

  // A dataset folder of other settings: refused unless told to start over.
  make_dirs(dir + "/other");
  write_file_atomic(dir + "/other/.dexwrench-dataset", "{\"format\": \"other\"}\n");
  r = testing::run_cli("dataset " + pipeline + " -q --set output=" + dir + "/other");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("holds a dataset made with other settings"));

  for (const char* shard : {"2/2", "x", "1/0", "0/2/3"}) {
    r = testing::run_cli("dataset " + pipeline + " -q --shard " + shard + " --set output=" + dir + "/new");
    EXPECT_EQ(r.exit_code, 1) << shard << ": " << r.output;
    EXPECT_THAT(r.output, ::testing::HasSubstr("shard: expected I/N with 0 <= I < N")) << shard;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/new"));
}

// DexGraspNet's energies query the object themselves: each object of a dataset gets its own
// (the CPU path), so its Table V row runs; the summary has the synthesis' CPU time and the
// printout the pipeline's method.
TEST(DatasetCli, DexGraspNetRowRunsOnSeveralObjectsWithItsCpuTime) {
  if (!testing::plugin_built("dataset") || !testing::plugin_built("hand_urdf") ||
      !testing::plugin_built("geometry_embree") || !testing::plugin_built("geometry_fcl"))
    GTEST_SKIP() << "no job.dataset or CPU-only plugins here";
  const std::string dir = testing::make_temp_dir("dw-dataset-dgn");
  const auto r = testing::run_cli(std::string("dataset ") + DEXWRENCH_SOURCE_DIR +
                                  "/tasks/baselines/table5_dexgraspnet.json --set object.count=2 --set batch=2"
                                  " --set objects_per_batch=2 --set optimizer.iterations=20 --set energies[1].points=500"
                                  " --set evaluator=null"
                                  " --set gws.metric_samples=2000 --set backend=cpu --set output=" + dir + "/d");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("| DexGraspNet (this build) | 4 | 2 |"));
  EXPECT_THAT(r.output, ::testing::HasSubstr("| DexGraspNet (paper) | 100000 | 5000 | 37.0 | 7.9 | 0.67 |"));
  const auto summary = nlohmann::json::parse(testing::read_text(dir + "/d/summary.json"));
  EXPECT_EQ(summary["objects"], 2);
  EXPECT_EQ(summary["grasps"], 4);
  EXPECT_GT(summary["synthesis_cpu_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(summary["synthesis_cpu_seconds_per_valid_grasp"].is_null());  // nothing simulated
  const auto manifest = nlohmann::json::parse(testing::read_text(dir + "/d/manifest.json"));
  ASSERT_EQ(manifest["objects"].size(), 2u);
  double shares = 0;
  for (const auto& o : manifest["objects"]) shares += o["synthesis_cpu_seconds_share"].get<double>();
  EXPECT_NEAR(shares, summary["synthesis_cpu_seconds"].get<double>(), 1e-9);
}

// Evaluator settings that change only the time (threads, cull) go on with the same dataset;
// one that changes the results does not.
TEST(DatasetCli, SettingsOfTheTimeAloneGoOnWithTheSameDataset) {
  if (!testing::plugin_built("dataset") || !testing::plugin_built("hand_urdf") || !testing::plugin_built("eval_mujoco"))
    GTEST_SKIP() << "no job.dataset or evaluator.mujoco here";
  const std::string dir = testing::make_temp_dir("dw-dataset");
  const std::string pipeline = dir + "/d.json";
  write_file_atomic(pipeline, std::string(R"({"extends": ")") + DEXWRENCH_SOURCE_DIR +
                                  R"(/tasks/box_grasp.json", "type": "job.dataset", "sizes": null, "batch": 1,
    "restarts": 0, "optimizer": {"iterations": 5},
    "object": {"type": "object.procedural", "count": 1, "shape": null, "size": null, "name": null}})");
  const std::string run = "dataset " + pipeline + " -q --set output=" + dir + "/d";
  auto r = testing::run_cli(run);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = testing::run_cli(run + " --set evaluator.cull=false --set evaluator.threads=2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = testing::run_cli(run + " --set evaluator.steps=7");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("holds a dataset made with other settings"));
}

}  // namespace
}  // namespace dexwrench
