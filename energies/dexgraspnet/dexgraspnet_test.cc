// DexGraspNet's energies: E_fc on grasps whose value is derived by hand and against the
// matrix formula of DexGraspNet's energy.py, the contact sample's proposals, and the kit's
// conformance checks of the three energies.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dexgraspnet_energies.h"
#include "dexgraspnet_kernels.cuh"
#include "dexwrench/cuda.h"
#include "dexwrench/random.h"
#include "force_closure.h"
#include "in_tree_plugins.h"
#include "link_points.h"
#include "test_util.h"

namespace dexwrench {
namespace {

// energy.py's E_fc, written as its source computes it: the 3 x 9 matrix that turns x into the
// row-stacked skew matrix [x]x, g = [I_3 | [x_i]x] stacked over the contacts (3k x 6), the
// normals as one row (1 x 3k), E_fc = |n g|^2.
double dexgraspnet_formula(int k, const std::vector<double>& x, const std::vector<double>& n) {
  const double transformation[3][9] = {{0, 0, 0, 0, 0, -1, 0, 1, 0}, {0, 0, 1, 0, 0, 0, -1, 0, 0}, {0, -1, 0, 1, 0, 0, 0, 0, 0}};
  std::vector<double> g(3 * k * 6, 0.0);  // [3k][6]
  for (int i = 0; i < k; ++i) {
    double skew[9] = {};
    for (int c = 0; c < 9; ++c)
      for (int r = 0; r < 3; ++r) skew[c] += x[3 * i + r] * transformation[r][c];
    for (int r = 0; r < 3; ++r) {
      g[(3 * i + r) * 6 + r] = 1;
      for (int c = 0; c < 3; ++c) g[(3 * i + r) * 6 + 3 + c] = skew[3 * r + c];
    }
  }
  double norm2 = 0;
  for (int c = 0; c < 6; ++c) {
    double v = 0;
    for (int j = 0; j < 3 * k; ++j) v += n[j] * g[j * 6 + c];
    norm2 += v * v;
  }
  return norm2;
}

TEST(DexGraspNetForceClosure, HandDerivedGrasps) {
  const double r = 0.03, h = 0.01, a = 0.02, c = 0.04;
  // An antipodal pinch through the origin: forces and torques cancel, E_fc = 0.
  EXPECT_NEAR(dgn::force_closure(2, std::vector<double>{r, 0, 0, -r, 0, 0}.data(),
                                 std::vector<double>{-1, 0, 0, 1, 0, 0}.data(), nullptr),
              0.0, 1e-15);
  // The same pinch with the fingers offset by +-h along y: the forces cancel, each contact's
  // torque n x x is (0, 0, -h), so E_fc = |(0, 0, -2h)|^2 = 4 h^2.
  EXPECT_NEAR(dgn::force_closure(2, std::vector<double>{r, h, 0, -r, -h, 0}.data(),
                                 std::vector<double>{-1, 0, 0, 1, 0, 0}.data(), nullptr),
              4 * h * h, 1e-15);
  // Four contacts on the sides of a box, one per face +-x, +-y, along the axes: E_fc = 0.
  EXPECT_NEAR(dgn::force_closure(4, std::vector<double>{a, 0, 0, -a, 0, 0, 0, a, 0, 0, -a, 0}.data(),
                                 std::vector<double>{-1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0}.data(), nullptr),
              0.0, 1e-15);
  // Four fingers pressing down on the top face at (+-a, +-a, c): the torques (y, -x, 0)
  // cancel by symmetry, the force is (0, 0, -4): E_fc = 16.
  EXPECT_NEAR(dgn::force_closure(4, std::vector<double>{a, a, c, -a, a, c, a, -a, c, -a, -a, c}.data(),
                                 std::vector<double>{0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1}.data(), nullptr),
              16.0, 1e-12);
  // Flipping every normal (DexGraspNet's point outward, ours inward) leaves E_fc unchanged.
  EXPECT_NEAR(dgn::force_closure(2, std::vector<double>{r, h, 0, -r, -h, 0}.data(),
                                 std::vector<double>{1, 0, 0, -1, 0, 0}.data(), nullptr),
              4 * h * h, 1e-15);
}

TEST(DexGraspNetForceClosure, MatchesTheSourcesMatrixFormulaAndItsGradient) {
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const int k = 1 + trial % 6;
    std::vector<double> x(3 * k), n(3 * k);
    for (int i = 0; i < k; ++i) {
      double len = 0;
      for (int c = 0; c < 3; ++c) x[3 * i + c] = 0.05 * rng.normal(), n[3 * i + c] = rng.normal(), len += n[3 * i + c] * n[3 * i + c];
      for (int c = 0; c < 3; ++c) n[3 * i + c] /= std::sqrt(len);
    }
    const double ours = dgn::force_closure(k, x.data(), n.data(), nullptr);
    EXPECT_NEAR(ours, dexgraspnet_formula(k, x, n), 1e-12 * std::max(1.0, ours)) << "trial " << trial;
    // dE/dx with the normals held fixed, against central differences.
    const testing::GradientCheck check = testing::check_gradient(
        [&](const std::vector<double>& p, std::vector<double>* g) {
          return dgn::force_closure(k, p.data(), n.data(), g ? g->data() : nullptr);
        },
        x, 1e-4, 1e-6);  // E_fc is quadratic in x: central differences are exact up to rounding
    EXPECT_LT(check.max_rel_error, 1e-6) << check.describe();
  }
}

TEST(DexGraspNetContactSample, ProposalsAreSettledPerPose) {
  dgn::ContactSample sample(4, 140, 0.5, 9);
  const std::int64_t B = 50;
  std::vector<int> start;
  for (std::int64_t p = 0; p < B; ++p) start.insert(start.end(), sample.of(p), sample.of(p) + 4);
  int changed = 0;
  for (int t = 0; t < 20; ++t) {
    sample.propose(t, B);
    std::vector<unsigned char> keep(B);
    for (std::int64_t p = 0; p < B; ++p) {
      for (int i = 0; i < 4; ++i) {
        EXPECT_GE(sample.of(p)[i], 0);
        EXPECT_LT(sample.of(p)[i], 140);
        changed += sample.of(p)[i] != start[4 * p + i];
      }
      keep[p] = p % 2;
    }
    sample.settle(keep.data(), B);
    // Rejected poses are back where they were; kept ones start from their proposal.
    for (std::int64_t p = 0; p < B; ++p) {
      if (p % 2 == 0)
        for (int i = 0; i < 4; ++i) EXPECT_EQ(sample.of(p)[i], start[4 * p + i]);
      else
        std::copy_n(sample.of(p), 4, &start[4 * p]);
    }
  }
  // Each index is redrawn with probability 0.5 (and then lands on a new value 139/140 of
  // the time): about 0.5 x 4 x 50 x 20 = 2000 changes.
  EXPECT_GT(changed, 1700);
  EXPECT_LT(changed, 2300);
}

// The grid-pruned farthest-point sampling picks exactly what the plain loop (DexGraspNet's
// sample_farthest_points: every point's nearest squared distance updated each pick, the next
// pick the first of the largest) picks: random and surface-like clouds, a flat one, many
// coincident points (ties), and more picks than distinct points.
TEST(DexGraspNetSurfaceSamples, FarthestPointsEqualThePlainLoop) {
  const auto plain = [](const std::vector<double>& x, int count) {
    const std::int64_t N = static_cast<std::int64_t>(x.size() / 3);
    std::vector<double> nearest(N, std::numeric_limits<double>::infinity());
    std::vector<std::int64_t> picks;
    std::int64_t pick = 0;
    for (int k = 0; k < count; ++k) {
      picks.push_back(pick);
      std::int64_t next = 0;
      for (std::int64_t i = 0; i < N; ++i) {
        double d = 0;
        for (int c = 0; c < 3; ++c) d += (x[3 * i + c] - x[3 * pick + c]) * (x[3 * i + c] - x[3 * pick + c]);
        nearest[i] = std::min(nearest[i], d);
        if (nearest[i] > nearest[next]) next = i;
      }
      pick = next;
    }
    return picks;
  };
  Rng rng(11);
  std::vector<std::pair<std::string, std::vector<double>>> clouds;
  std::vector<double> cube, sphere, flat, coincident;
  for (int i = 0; i < 3000; ++i) {
    for (int c = 0; c < 3; ++c) cube.push_back(0.1 * rng.uniform());
    double v[3] = {rng.normal(), rng.normal(), rng.normal()};
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (const double c : v) sphere.push_back(0.05 * c / n);
    flat.insert(flat.end(), {rng.uniform(), 0.25, 2 * rng.uniform()});
    const int which = i % 7;  // 7 distinct points, each many times
    coincident.insert(coincident.end(), {0.01 * which, 0.02 * (which % 3), 0.0});
  }
  clouds = {{"cube", cube}, {"sphere", sphere}, {"flat", flat}, {"coincident", coincident},
            {"one point", {0.3, 0.2, 0.1}}};
  for (const auto& [name, x] : clouds)
    for (const int count : {1, 2, 50, 400}) {
      const std::int64_t N = static_cast<std::int64_t>(x.size() / 3);
      EXPECT_EQ(dgn::farthest_points(x.data(), N, count), plain(x, count)) << name << ", " << count << " picks";
    }
}

// The CPU loop's grid (each sample against its cell's spheres) gives surface_penetration_cost's
// numbers bit for bit: random hands and clouds, samples on sphere surfaces and at centres,
// coincident spheres (ties), one sphere, and a flat hand.
TEST(DexGraspNetSurfacePenetration, TheCpuGridEqualsTheFullLoop) {
  Rng rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const int S = trial % 10 == 0 ? 1 : 48, N = 600;
    std::vector<double> c(3 * S), r(S), x(3 * N);
    for (int s = 0; s < S; ++s) {
      r[s] = 0.005 + 0.015 * rng.uniform();
      for (int a = 0; a < 3; ++a) c[3 * s + a] = (trial % 7 == 3 && a == 2) ? 0.01 : 0.1 * rng.uniform();
    }
    if (S > 1 && trial % 5 == 1)
      for (int a = 0; a < 3; ++a) c[3 * 1 + a] = c[a], r[1] = r[0];  // two equal spheres: a tie
    for (int j = 0; j < N; ++j) {
      const int s = static_cast<int>(rng.uniform() * S) % S;
      double v[3] = {rng.normal(), rng.normal(), rng.normal()};
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      // On a sphere's surface, at its centre, or anywhere near it.
      const double at = j % 3 == 0 ? r[s] : (j % 3 == 1 ? 0.0 : 2.5 * r[s] * rng.uniform());
      for (int a = 0; a < 3; ++a) x[3 * j + a] = c[3 * s + a] + at * v[a] / n;
    }
    std::vector<double> g_full(3 * S, 0.5), g_grid(3 * S, 0.5);
    const double full = dgn::surface_penetration_cost(S, N, x.data(), r.data(), c.data(), g_full.data());
    const double grid = dgn::surface_penetration_cost_cpu(S, N, x.data(), r.data(), c.data(), g_grid.data());
    ASSERT_EQ(grid, full) << "trial " << trial;
    ASSERT_EQ(g_grid, g_full) << "trial " << trial;
    if (trial == 0) EXPECT_GT(full, 0);
  }
}

TEST(DexGraspNetEnergies, PassTheKitsConformanceChecks) {
  const Registry registry = testing::registry_with({plugins::register_energy_dexgraspnet, plugins::register_contact_pcf});
  for (const nlohmann::json& block :
       {nlohmann::json{{"type", "energy.dgn_contact"}}, nlohmann::json{{"type", "energy.dgn_contact"}, {"distance_weight", 0}},
        nlohmann::json{{"type", "energy.dgn_penetration"}, {"points", 500}},
        nlohmann::json{{"type", "energy.dgn_self_penetration"}, {"threshold", 0.05}}}) {
    const testing::Conformance result = testing::check_energy(registry, block);
    EXPECT_TRUE(result.ok()) << block.dump() << ":\n" << result.report();
  }
}

TEST(DexGraspNetEnergies, SelfPenetrationCountsOrderedPairs) {
  const Registry registry = testing::registry_with({plugins::register_energy_dexgraspnet, plugins::register_contact_pcf});
  const testing::EnergyCase setting(registry);
  const double threshold = 0.05;
  auto energy = registry.create<Energy>(nlohmann::json{{"type", "energy.dgn_self_penetration"}, {"threshold", threshold}}, "test");
  energy->prepare(setting.setup());
  const std::vector<double> q = setting.poses(4, 2);
  const PoseBatch poses = setting.batch(q);
  std::vector<double> cost;
  setting.evaluate(*energy, q, cost);
  double any = 0;
  for (std::int64_t b = 0; b < poses.batch; ++b) {
    // The default keypoints are the sphere centres: sum over i != j of max(0, t - |c_i - c_j|).
    double expected = 0;
    const double* c = poses.sphere_centres + 3 * poses.spheres * b;
    for (int i = 0; i < poses.spheres; ++i)
      for (int j = 0; j < poses.spheres; ++j) {
        if (i == j) continue;
        const double d = std::sqrt(std::pow(c[3 * i] - c[3 * j], 2) + std::pow(c[3 * i + 1] - c[3 * j + 1], 2) +
                                   std::pow(c[3 * i + 2] - c[3 * j + 2], 2));
        if (d >= 1e-6) expected += std::max(0.0, threshold - d);
      }
    EXPECT_NEAR(cost[b], expected, 1e-12);
    any += expected;
  }
  EXPECT_GT(any, 0);
}

// Keypoints on one rigid body (link l2, and l3 fixed to it) keep their distances: their pairs
// add the same constant at every pose and no gradient at all (in float, the rigid motions'
// round-off would be one: the CUDA comparison failed on it at threshold 0.02).
TEST(DexGraspNetEnergies, SelfPenetrationOfOneRigidBodyIsAConstant) {
  const Registry registry = testing::registry_with({plugins::register_energy_dexgraspnet, plugins::register_contact_pcf});
  const testing::EnergyCase setting(registry);
  const nlohmann::json keypoints = {{"l2", {{0, 0, 0}, {0, 0, 0.005}}}, {"l3", {{0, 0, 0}}}};
  auto energy = registry.create<Energy>(
      nlohmann::json{{"type", "energy.dgn_self_penetration"}, {"threshold", 0.03}, {"keypoints", keypoints}}, "test");
  energy->prepare(setting.setup());
  // l3's origin in l2 is (0, 0.01, 0.02) (test_hand.h's fixed joint "tip").
  const double expected = 2 * ((0.03 - 0.005) + (0.03 - std::sqrt(0.01 * 0.01 + 0.02 * 0.02)) +
                               (0.03 - std::sqrt(0.01 * 0.01 + 0.015 * 0.015)));
  const std::vector<double> q = setting.poses(6, 4);
  std::vector<double> cost, grad;
  setting.evaluate(*energy, q, cost, &grad);
  for (const double c : cost) EXPECT_NEAR(c, expected, 1e-12);
  for (const double g : grad) EXPECT_EQ(g, 0.0);
}

// tasks/baselines/dexgraspnet.json end to end at a tiny size; then on two objects in one run,
// where each object gets its own energies on the CPU (they query the object themselves): each
// object's energy goes down, and the second object's poses are those of a run on it alone.
TEST(DexGraspNetPipeline, TinyRunLowersTheEnergyAlsoOnSeveralObjects) {
  if (!testing::plugin_built("geometry_embree") || !testing::plugin_built("geometry_fcl") || !testing::plugin_built("hand_urdf"))
    GTEST_SKIP() << "this build has no CPU-only plugins (geometry, penetration, hand loader)";
  const std::string task = std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/baselines/dexgraspnet.json";
  const std::string dir = testing::make_temp_dir("dw-dgn");
  const std::string tiny = " -q --set batch=3 --set optimizer.iterations=60 --set evaluator=null --set gws.metric_samples=2000";
  const auto r = testing::run_cli("run " + task + tiny + " --set output=" + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(testing::read_text(dir + "/run/summary.json"));
  EXPECT_LT(summary["metrics"]["energy_end"].get<double>(), summary["metrics"]["energy_start"].get<double>());
  EXPECT_EQ(summary["energies"].size(), 4u);
  EXPECT_THAT(summary["optimizer"]["message"].get<std::string>(), ::testing::HasSubstr("annealing: 60 steps"));
  const std::string two = " --set 'object={\"type\": \"object.procedural\", \"count\": 2}'";
  const auto several = testing::run_cli("run " + task + tiny + two + " --set object_count=0 --set output=" + dir + "/several");
  ASSERT_EQ(several.exit_code, 0) << several.output;
  const auto index = nlohmann::json::parse(testing::read_text(dir + "/several/objects.json"));
  ASSERT_EQ(index["objects"].size(), 2u);
  for (const auto& o : index["objects"])
    EXPECT_LT(o["metrics"]["energy_end"].get<double>(), o["metrics"]["energy_start"].get<double>()) << o.dump();
  const auto alone = testing::run_cli("run " + task + tiny + two + " --set object_index=1 --set output=" + dir + "/alone");
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const auto one = nlohmann::json::parse(testing::read_text(dir + "/alone/summary.json"));
  EXPECT_DOUBLE_EQ(index["objects"][1]["metrics"]["energy_end"].get<double>(), one["metrics"]["energy_end"].get<double>());
}

// A dataset batch of one object runs DexGraspNet's energies on the GPU (they query the object
// themselves, so each object's launch gets energies of its own): "backend": "cuda" fails if
// any part stays on the CPU.
TEST(DexGraspNetPipeline, OneObjectBatchesRunOnTheGpu) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  if (!testing::plugin_built("geometry_bvh") || !testing::plugin_built("hand_urdf"))
    GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  const std::string task = std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/baselines/table5_dexgraspnet.json";
  const std::string dir = testing::make_temp_dir("dw-dgn-gpu");
  const auto r = testing::run_cli("dataset " + task + " -q --set size=quick --set object.count=2 --set objects_per_batch=1"
                                  " --set batch=3 --set optimizer.iterations=60 --set evaluator=null --set backend=cuda"
                                  " --set gws.metric_samples=2000 --set output=" + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(testing::read_text(dir + "/run/summary.json"));
  EXPECT_EQ(summary["objects"].get<int>(), 2);
  ASSERT_FALSE(summary["this_run"]["processes"].empty());
  for (const auto& p : summary["this_run"]["processes"]) EXPECT_NE(p["device"].get<std::string>(), "cpu") << p.dump();
}

// Dataset batches of two objects run DexGraspNet's energies on the GPU in one launch each
// (SynthesisSetup::objects: each row's candidates and surface samples on its own object):
// "backend": "cuda" fails if any part stays on the CPU, and the launches hold both objects' poses.
TEST(DexGraspNetPipeline, SeveralObjectBatchesRunOnTheGpuInOneLaunch) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  if (!testing::plugin_built("geometry_bvh") || !testing::plugin_built("hand_urdf"))
    GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  const std::string task = std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/baselines/table5_dexgraspnet.json";
  const std::string dir = testing::make_temp_dir("dw-dgn-gpu-several");
  const auto r = testing::run_cli("dataset " + task + " -q --set size=quick --set object.count=4 --set objects_per_batch=2"
                                  " --set batch=3 --set optimizer.iterations=60 --set evaluator=null --set backend=cuda"
                                  " --set gws.metric_samples=2000 --set output=" + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(testing::read_text(dir + "/run/summary.json"));
  EXPECT_EQ(summary["objects"].get<int>(), 4);
  EXPECT_EQ(summary["grasps"].get<int>(), 12);
  for (const auto& p : summary["this_run"]["processes"]) {
    EXPECT_NE(p["device"].get<std::string>(), "cpu") << p.dump();
    EXPECT_EQ(p["last_launch"]["poses_in_batch"].get<int>(), 6) << p.dump();  // two objects x 3 poses
  }
}

}  // namespace
}  // namespace dexwrench
