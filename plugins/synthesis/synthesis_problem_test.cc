// The whole chain rule of synthesis: tangent gradient of the weighted energies through
// kinematics and object queries, against finite differences through the retraction.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "dexwrench/energy.h"
#include "dexwrench/geometry.h"
#include "dexwrench/hand_source.h"
#include "dexwrench/object_source.h"
#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include "initialization.h"
#include "synthesis_problem.h"
#include "test_util.h"

namespace dexwrench {
namespace {

struct Fixture {
  Registry registry;
  std::unique_ptr<Kinematics> kinematics;
  TriangleMesh mesh;
  std::unique_ptr<ObjectGeometry> geometry;
  std::vector<WeightedEnergy> energies;
  std::vector<int> fingers;
  std::unique_ptr<ContactModel> contact;
  Directions directions;
  TaskWrenchSpace tws = make_tws({0, 0, 1, 0, 0, 0}, 30);

  Fixture() {
    load_plugins(registry, {DEXWRENCH_TEST_PLUGIN_DIR});
    const std::string hand = std::string(DEXWRENCH_SOURCE_DIR) + "/hands/allegro/allegro.json";
    kinematics = std::make_unique<Kinematics>(
        registry.create<HandSource>(nlohmann::json{{"type", "hand.urdf"}, {"path", hand}}, "t: hand")->load());
    mesh = registry.create<ObjectSource>(
        nlohmann::json{{"type", "object.shape"}, {"shape", "sphere"}, {"radius", 0.04}}, "t: object")->meshes()[0];
    geometry = registry.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.embree"}}, "t: geometry")->build(mesh);
    fingers = find_fingers(kinematics->model(), {"thumb", "index", "middle"}, "t");
    contact = registry.create<ContactModel>(nlohmann::json{{"type", "contact.pcf"}, {"delta_deg", 15}}, "t: contact");
    directions = sample_directions(64, 3);
    const std::vector<std::pair<std::string, double>> terms = {
        {"energy.task_cosine", 1.0}, {"energy.distance", 1000.0}, {"energy.penetration", 10.0},
        {"energy.self_penetration", 10.0}, {"energy.joint_limits", 1.0}};
    const SynthesisSetup setup{kinematics->model(), *kinematics, fingers, tws, {0.5}, *contact, directions, true};
    for (const auto& [name, weight] : terms) {
      WeightedEnergy e{name, weight, registry.create<Energy>(nlohmann::json{{"type", name}}, "t: energy")};
      e.energy->prepare(setup);
      energies.push_back(std::move(e));
    }
  }

  // B initial poses with the palm 0 to `farthest` metres from the object.
  std::vector<double> poses(std::int64_t B, double farthest, std::uint64_t seed) const {
    InitSpec init;
    init.distance[0] = 0.0;
    init.distance[1] = farthest;
    return initial_poses(*kinematics, mesh, init, B, seed);
  }
};

TEST(SynthesisProblem, TangentGradientMatchesFiniteDifferences) {
  if (!testing::plugin_built("geometry_embree") || !testing::plugin_built("hand_urdf"))
    GTEST_SKIP() << "this build has no CPU-only plugins (geometry, hand loader)";
  Fixture f;
  const std::int64_t B = 4;
  const std::vector<double> q0 = f.poses(B, 0.01, 11);
  const int D = f.kinematics->q_size(), T = f.kinematics->tangent_size();
  SynthesisProblem problem(*f.kinematics, f.fingers, *f.geometry, f.energies, B);
  std::vector<double> cost(B), grad(B * T);
  problem.evaluate(q0.data(), cost.data(), grad.data(), nullptr);
  // Central differences of cost(q ⊕ h e_t) for every tangent coordinate.
  const double h = 1e-6;
  int checked = 0, good = 0;
  for (int t = 0; t < T; ++t) {
    std::vector<double> delta(B * T, 0.0), up(B * D), down(B * D), c_up(B), c_down(B);
    for (std::int64_t b = 0; b < B; ++b) delta[b * T + t] = h;
    problem.retract(q0.data(), delta.data(), up.data(), B);
    for (double& x : delta) x = -x;
    problem.retract(q0.data(), delta.data(), down.data(), B);
    problem.evaluate(up.data(), c_up.data(), nullptr, nullptr);
    problem.evaluate(down.data(), c_down.data(), nullptr, nullptr);
    for (std::int64_t b = 0; b < B; ++b) {
      // Joints at their limits are clamped by the retraction: one-sided, skip.
      if (t >= 6) {
        const HandDof& dof = f.kinematics->model().dofs[t - 6];
        const double qj = q0[b * D + 7 + (t - 6)];
        if (qj - dof.lower < 2 * h || dof.upper - qj < 2 * h) continue;
      }
      const double numeric = (c_up[b] - c_down[b]) / (2 * h);
      const double analytic = grad[b * T + t];
      ++checked;
      if (std::abs(numeric - analytic) <= 1e-3 * std::max(1.0, std::abs(numeric))) ++good;
    }
  }
  // Every coordinate of every pose, up to the rare finite difference that straddles a kink
  // (a relaxation band edge, a sphere touching the surface).
  EXPECT_GT(checked, 60);
  EXPECT_GE(good, checked - 2) << good << " of " << checked << " components agree";
}

// An energy that costs nothing and keeps the default horizon: with it in the list every
// sphere distance is exact.
class NeedsEverySphereDistance final : public Energy {
 public:
  void prepare(const SynthesisSetup&) override {}
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient*) const override {
    for (std::int64_t b = 0; b < poses.batch; ++b) cost[b] = 0;
  }
};

// The spheres beyond the energies' horizon get box bounds, not exact distances; costs and
// gradients are the same, bit for bit, and the bounds are used (poses far from the object).
TEST(SynthesisProblem, SphereDistanceHorizonChangesNothing) {
  if (!testing::plugin_built("geometry_embree") || !testing::plugin_built("hand_urdf"))
    GTEST_SKIP() << "this build has no CPU-only plugins (geometry, hand loader)";
  Fixture f;
  const std::int64_t B = 12;
  const std::vector<double> q = f.poses(B, 0.08, 5);
  const int T = f.kinematics->tangent_size(), S = f.kinematics->sphere_count();
  const double horizon = sphere_distance_horizon(f.energies);
  EXPECT_GT(horizon, 0.0);
  EXPECT_LT(horizon, 0.05);
  SynthesisProblem bounded(*f.kinematics, f.fingers, *f.geometry, f.energies, B);
  std::vector<double> c1(B), g1(B * T);
  bounded.evaluate(q.data(), c1.data(), g1.data(), nullptr);
  const std::vector<double> d1 = bounded.sphere_distance();

  f.energies.push_back({"needs every distance", 1.0, std::make_unique<NeedsEverySphereDistance>()});
  EXPECT_EQ(sphere_distance_horizon(f.energies), kNoHorizon);
  SynthesisProblem exact(*f.kinematics, f.fingers, *f.geometry, f.energies, B);
  std::vector<double> c2(B), g2(B * T);
  exact.evaluate(q.data(), c2.data(), g2.data(), nullptr);
  EXPECT_EQ(c1, c2);
  EXPECT_EQ(g1, g2);
  // Where they differ, the bound is below the distance and beyond the horizon.
  const std::vector<double>& d2 = exact.sphere_distance();
  int bounds = 0;
  for (std::int64_t i = 0; i < B * S; ++i) {
    if (d1[i] == d2[i]) continue;
    ++bounds;
    EXPECT_GE(d1[i], horizon) << i;
    EXPECT_LE(d1[i], d2[i]) << i;
  }
  EXPECT_GT(bounds, 0);
}

}  // namespace
}  // namespace dexwrench
