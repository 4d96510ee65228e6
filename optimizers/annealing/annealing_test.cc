// optimizer.annealing: DexGraspNet's schedule and Metropolis test, on the shared test
// problems and on a problem with a random state of its own.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../greedy_gd/optimizer_test_problems.h"
#include "annealing.h"

namespace dexwrench {
namespace {

TEST(Annealing, AtZeroTemperatureNoPoseEverRises) {
  AnnealingOptions o;
  o.iterations = 300;
  o.temperature = 0;
  o.step_size = 0.05;
  testing::PoseAlignment problem(6, 2, 4);
  std::vector<double> q = problem.start;
  // A problem that records each pose's accepted cost through evaluate's results.
  const OptimizerReport report = Annealing(o).minimize(problem, q.data(), {});
  ASSERT_EQ(report.mean_cost.size(), 301u);
  for (std::size_t t = 1; t < report.mean_cost.size(); ++t) EXPECT_LE(report.mean_cost[t], report.mean_cost[t - 1] + 1e-15);
  EXPECT_LT(report.final_cost(), 0.5 * report.initial_cost());
  EXPECT_EQ(report.evaluations, 301 * 6);
  EXPECT_EQ(report.poses_by_termination[static_cast<int>(Termination::kIterationLimit)], 6);
}

// One coordinate x with cost (x - 1)^2 + state, where the state is a per-pose integer in
// [0, 9] that the problem proposes at random: the optimizer must settle it with the pose.
class DiscreteStateProblem final : public BatchProblem, public Resampling {
 public:
  explicit DiscreteStateProblem(std::int64_t batch) : state_(batch, 9), previous_(batch, 9) {}
  std::int64_t batch() const override { return static_cast<std::int64_t>(state_.size()); }
  int ambient_dim() const override { return 1; }
  int tangent_dim() const override { return 1; }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    for (std::int64_t b = 0; b < batch(); ++b) {
      if (active && !active[b]) continue;
      cost[b] = (q[b] - 1) * (q[b] - 1) + state_[b];
      if (grad) grad[b] = 2 * (q[b] - 1);
    }
  }
  void retract(const double* q, const double* delta, double* out, std::int64_t count) const override {
    for (std::int64_t b = 0; b < count; ++b) out[b] = q[b] + delta[b];
  }
  Resampling* resampling() override { return this; }
  void propose(std::uint64_t seed, std::int64_t batch) override {
    ++proposals;
    previous_ = state_;
    for (std::int64_t b = 0; b < batch; ++b) state_[b] = static_cast<int>(mix_seed(seed, b) % 10);
  }
  void settle(const unsigned char* keep, std::int64_t batch) override {
    for (std::int64_t b = 0; b < batch; ++b)
      if (!keep[b]) state_[b] = previous_[b];
  }
  std::vector<int> state_, previous_;
  int proposals = 0;
};

TEST(Annealing, SettlesTheProblemsRandomStateWithThePose) {
  DiscreteStateProblem problem(16);
  std::vector<double> q(16, 0.5);
  AnnealingOptions o;
  o.iterations = 2000;
  const OptimizerReport report = Annealing(o).minimize(problem, q.data(), {});
  EXPECT_EQ(problem.proposals, 2000);
  // The cost the optimizer ends with is the cost of the final pose with the final state.
  std::vector<double> cost(16);
  problem.evaluate(q.data(), cost.data(), nullptr, nullptr);
  double mean = 0;
  for (std::int64_t b = 0; b < 16; ++b) mean += cost[b] / 16;
  EXPECT_NEAR(mean, report.final_cost(), 1e-12);
  // Cooled to a temperature of 18 x 0.95^66 = 0.6, most poses end in state 0 near x = 1.
  int at_zero = 0;
  for (std::int64_t b = 0; b < 16; ++b) {
    at_zero += problem.state_[b] == 0;
    EXPECT_NEAR(q[b], 1.0, 0.05);
  }
  EXPECT_GE(at_zero, 8);
}

TEST(Annealing, StepsFollowTheRmsPropRuleWithTheBatchSharedMean) {
  // Cost x^2 per pose: the first step is -s g / (sqrt(mu mean(g^2)) + eps) for every pose.
  DiscreteStateProblem problem(2);
  std::vector<double> q = {2.0, 3.0};  // gradients 2, 4 (of (x - 1)^2)
  AnnealingOptions o;
  o.iterations = 1;
  o.temperature = 1e9;  // accept anything
  Annealing(o).minimize(problem, q.data(), {});
  const double ema = 0.98 * (4.0 + 16.0) / 2;
  EXPECT_NEAR(q[0], 2.0 - 0.005 * 2 / (std::sqrt(ema) + 1e-6), 1e-12);
  EXPECT_NEAR(q[1], 3.0 - 0.005 * 4 / (std::sqrt(ema) + 1e-6), 1e-12);
}

}  // namespace
}  // namespace dexwrench
