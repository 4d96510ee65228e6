// optimizer.bodex: its update against the recurrence written out by hand, convergence on
// the shared test problems, bad keys.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "../greedy_gd/optimizer_test_problems.h"
#include "bodex_optimizer.h"
#include "dexwrench/error.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {
void register_optimizer_bodex(Registry& registry);
}

namespace dexwrench {
namespace {

// cost = sum_j (x_j - c_j)^2 in R^2, two groups of one coordinate each (so each moves by
// its own unit direction), every evaluation recorded.
class Recorder final : public BatchProblem {
 public:
  std::int64_t batch() const override { return 1; }
  int ambient_dim() const override { return 2; }
  int tangent_dim() const override { return 2; }
  std::vector<TangentGroup> tangent_groups() const override {
    return {{TangentKind::kTranslation, 1}, {TangentKind::kJoints, 1}};
  }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char*) override {
    seen.emplace_back(q, q + 2);
    cost[0] = std::pow(q[0] - 0.3, 2) + std::pow(q[1] + 0.2, 2);
    if (grad) {
      grad[0] = 2 * (q[0] - 0.3);
      grad[1] = 2 * (q[1] + 0.2);
    }
  }
  void retract(const double* q, const double* delta, double* out, std::int64_t count) const override {
    for (std::int64_t i = 0; i < 2 * count; ++i) out[i] = q[i] + delta[i];
  }
  std::vector<std::vector<double>> seen;
};

TEST(BodexOptimizer, FollowsCuroboUpdate) {
  BodexOptions o;
  o.iterations = 130;
  o.step_translation = 0.004;
  o.step_joints = 0.002;
  Recorder problem;
  std::vector<double> q = {0.0, 0.0};
  const OptimizerReport report = BodexOptimizer(o).minimize(problem, q.data(), {});
  ASSERT_EQ(problem.seen.size(), 130u) << "one evaluation per iteration, the first at the start";
  EXPECT_EQ(report.iterations, 129);
  EXPECT_EQ(report.mean_cost.size(), 130u);
  // The recurrence, by hand: d = -sign(grad), m = (0.9 m + d) / 2, x += 0.95^floor(k/50) step m.
  double x[2] = {0, 0}, m[2] = {0, 0};
  const double step[2] = {0.004, 0.002}, target[2] = {0.3, -0.2};
  for (int k = 1; k <= 129; ++k) {
    for (int j = 0; j < 2; ++j) {
      const double g = 2 * (x[j] - target[j]);
      const double d = g > 0 ? -1.0 : (g < 0 ? 1.0 : 0.0);
      m[j] = (0.9 * m[j] + d) / 2;
      x[j] += std::pow(0.95, k / 50) * step[j] * m[j];
    }
    EXPECT_NEAR(problem.seen[k][0], x[0], 1e-15) << "step " << k;
    EXPECT_NEAR(problem.seen[k][1], x[1], 1e-15) << "step " << k;
  }
  EXPECT_EQ(q[0], x[0]) << "the last iterate is returned";
}

TEST(BodexOptimizer, AlignsPosesOnTheManifold) {
  BodexOptions o;
  o.iterations = 800;
  o.step_translation = 0.01;
  o.step_rotation = 0.05;
  o.step_joints = 0.05;
  testing::PoseAlignment problem(4, 2, 3);
  std::vector<double> q = problem.start;
  const OptimizerReport report = BodexOptimizer(o).minimize(problem, q.data(), {});
  EXPECT_LT(report.final_cost(), 0.02 * report.initial_cost());
  EXPECT_EQ(report.poses_by_termination[static_cast<int>(Termination::kIterationLimit)], 4);
}

TEST(BodexOptimizer, RefusesBadKeys) {
  Registry registry;
  plugins::register_optimizer_bodex(registry);
  EXPECT_THAT([&] {
    try {
      registry.create<Optimizer>(nlohmann::json{{"type", "optimizer.bodex"}, {"momentum", 1.5}}, "p.json: optimizer");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), ::testing::HasSubstr("p.json: optimizer.momentum"));
}

}  // namespace
}  // namespace dexwrench
