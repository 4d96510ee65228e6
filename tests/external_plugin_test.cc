// A plugin written outside the tree (examples/palm_direction) as a user builds it:
// dexwrench installed into a temporary prefix, the example configured with
// find_package(dexwrench) against it and built, then loaded by the installed CLI through
// DEXWRENCH_PLUGIN_PATH and run in a pipeline. The same library, loaded into this process,
// has its cost checked against forward kinematics and its gradient against finite
// differences through Kinematics::retract, on every hand in hands/.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/energy.h"
#include "dexwrench/hand_source.h"
#include "dexwrench/plugin_loader.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Cost and tangent gradient of one pose q [D] for an energy prepared on `kinematics`.
double pose_cost(const Energy& energy, const Kinematics& kinematics, const std::vector<double>& q,
                 std::vector<double>* grad) {
  const int T = kinematics.tangent_size();
  PoseBatch poses;
  poses.batch = 1;
  poses.tangent = T;
  poses.q = q.data();
  std::vector<double> tangent(T, 0.0);
  PoseBatchGradient gradient;
  gradient.tangent = tangent.data();
  double cost = 0;
  energy.evaluate(poses, &cost, grad ? &gradient : nullptr);
  if (grad) *grad = tangent;
  return cost;
}

// Loads the built example into a registry with the tree's plugins and checks it.
void check_energy_in_process(const std::string& library) {
  Registry registry;
  load_plugins(registry, {DEXWRENCH_TEST_PLUGIN_DIR});
  const LoadedLibrary loaded = load_plugin_library(registry, library);
  ASSERT_THAT(loaded.plugins, ::testing::ElementsAre("energy.palm_direction"));

  // Key checks: `towards` is required, 3 numbers, not zero.
  const nlohmann::json bad_blocks[] = {
      {{"type", "energy.palm_direction"}},
      {{"type", "energy.palm_direction"}, {"towards", {0, 1}}},
      {{"type", "energy.palm_direction"}, {"towards", {0, 0, 0}}}};
  const char* messages[] = {"towards", "towards", "towards: expected a non-zero direction"};
  for (int i = 0; i < 3; ++i) {
    try {
      registry.create<Energy>(bad_blocks[i], "p.json: energies[5]");
      ADD_FAILURE() << "accepted " << bad_blocks[i].dump();
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(messages[i])) << bad_blocks[i].dump();
    }
  }

  const nlohmann::json block = {{"type", "energy.palm_direction"}, {"towards", {0.3, -0.2, -1.0}}};
  // The testing kit's conformance check, as an outside project would run it.
  const Conformance conformance = check_energy(registry, block);
  EXPECT_TRUE(conformance.ok()) << conformance.report();
  const double t_norm = std::sqrt(0.09 + 0.04 + 1.0);
  const double towards[3] = {0.3 / t_norm, -0.2 / t_norm, -1.0 / t_norm};
  const auto contact = registry.create<ContactModel>(nlohmann::json{{"type", "contact.pcf"}}, "t: contact");
  const Directions directions = sample_directions(8, 1);
  const TaskWrenchSpace tws = make_tws({0, 0, 1, 0, 0, 0}, 30);

  for (const auto& folder : std::filesystem::directory_iterator(std::string(DEXWRENCH_SOURCE_DIR) + "/hands")) {
    if (!folder.is_directory()) continue;
    const std::string name = folder.path().filename().string();
    SCOPED_TRACE(name);
    const Kinematics kinematics(
        registry.create<HandSource>(nlohmann::json{{"type", "hand.urdf"},
                                                   {"path", folder.path().string() + "/" + name + ".json"}},
                                    "t: hand")->load());
    const HandModel& hand = kinematics.model();
    const SynthesisSetup setup{hand, kinematics, {}, tws, {0.5}, *contact, directions, true};
    auto energy = registry.create<Energy>(block, "t: energies[5]");
    energy->prepare(setup);

    Rng rng(7);
    const int T = kinematics.tangent_size();
    for (int trial = 0; trial < 5; ++trial) {
      // A random pose; the quaternion deliberately not of unit norm.
      std::vector<double> q = seed_pose(hand);
      for (int i = 0; i < 3; ++i) q[i] = 0.1 * rng.normal();
      for (int i = 3; i < 7; ++i) q[i] = 1.5 * rng.normal();

      // Cost against the palm normal of forward kinematics: root link rotation x normal.
      KinematicsState state;
      kinematics.forward(q.data(), 1, {}, state);
      const double* r = &state.link_poses[12 * hand.palm.link];
      const auto& p = hand.palm.pose.rotation;
      double expected = 1;
      for (int i = 0; i < 3; ++i)
        expected -= (r[3 * i] * p[0] + r[3 * i + 1] * p[3] + r[3 * i + 2] * p[6]) * towards[i];
      EXPECT_NEAR(pose_cost(*energy, kinematics, q, nullptr), expected, 1e-12);

      // Gradient in tangent coordinates: f(δ) = E(q ⊕ δ) by central differences.
      const GradientCheck check = check_gradient(
          [&](const std::vector<double>& delta, std::vector<double>* grad) {
            std::vector<double> moved(q.size());
            kinematics.retract(q.data(), delta.data(), 1, moved.data());
            return pose_cost(*energy, kinematics, moved, grad);
          },
          std::vector<double>(T, 0.0), 1e-6, 1e-6);
      EXPECT_LT(check.max_abs_error, 1e-8) << "worst component " << check.worst;
    }

    // A palm frame off the root link is refused at prepare.
    HandModel moved_palm = hand;
    moved_palm.palm.link = 1;
    const SynthesisSetup bad{moved_palm, kinematics, {}, tws, {0.5}, *contact, directions, true};
    auto other = registry.create<Energy>(block, "t: energies[5]");
    try {
      other->prepare(bad);
      ADD_FAILURE() << "a palm frame off the root link was accepted";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("not on the root link '" + hand.links[0].name + "'"));
    }
  }
}

TEST(ExternalPlugin, BuildsAgainstTheInstalledPackageLoadsAndRuns) {
  if (!plugin_built("geometry_embree") || !plugin_built("hand_urdf"))
    GTEST_SKIP() << "this build has no CPU-only plugins: the example pipeline cannot run";
  const std::string dir = std::filesystem::weakly_canonical(make_temp_dir("dw-external")).string();
  const std::string prefix = dir + "/prefix", build = dir + "/build", cmake = quoted(DEXWRENCH_CMAKE_COMMAND);
  const std::string example = std::string(DEXWRENCH_SOURCE_DIR) + "/examples/palm_direction";

  // Install this build (headers, core, plugins, CLI, CMake package).
  auto r = run_command(cmake + " --install " + quoted(DEXWRENCH_BINARY_DIR) + " --prefix " + quoted(prefix));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(prefix + "/lib/cmake/dexwrench/dexwrenchConfig.cmake"));

  // Configure and build the example as an outside project.
  r = run_command(cmake + " -S " + quoted(example) + " -B " + quoted(build) + " -DCMAKE_PREFIX_PATH=" +
                  quoted(prefix) + " -DCMAKE_CXX_COMPILER=" + quoted(DEXWRENCH_CXX_COMPILER));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(cmake + " --build " + quoted(build) + " -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string library = build + "/plugins/libdexwrench_palm_direction.so";
  ASSERT_TRUE(std::filesystem::exists(library)) << r.output;

  // The installed CLI: its own plugins from the prefix, the example from DEXWRENCH_PLUGIN_PATH.
  const std::string cli = "DEXWRENCH_PLUGIN_PATH=" + quoted(build + "/plugins") + " " + quoted(prefix + "/bin/dexwrench");
  r = run_command(cli + " plugins energy.palm_direction");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("from " + library));
  EXPECT_THAT(r.output, HasSubstr("towards"));
  r = run_command(cli + " plugins energy.distance");
  EXPECT_THAT(r.output, HasSubstr("from " + prefix + "/lib/dexwrench/plugins/libdexwrench_energy_distance.so"));

  // The example pipeline at a tiny size (its file names are relative to the pipeline file).
  r = run_command(cli + " run " + quoted(example + "/knob_palm_down.json") +
                  " -q --set batch=2 --set optimizer.iterations=5 --set gws.metric_samples=1000 --set output=" +
                  quoted(dir + "/run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read_text(dir + "/run/summary.json"));
  ASSERT_EQ(summary["energies"].size(), 6u) << summary["energies"].dump();
  EXPECT_EQ(summary["energies"][5]["type"], "energy.palm_direction");
  const double mean = summary["energies"][5]["mean"].get<double>();
  EXPECT_TRUE(mean >= 0 && mean <= 2) << mean;

  // The same library in this process: keys, cost and gradient.
  check_energy_in_process(library);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dexwrench
