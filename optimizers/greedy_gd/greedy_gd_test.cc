#include "greedy_gd.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/registry.h"
#include "optimizer_test_problems.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_greedy_gd(Registry& registry);
}

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing::PoseAlignment;
using testing::ShiftedQuadratics;

// Runs `optimizer` from `start`; returns the result.
std::vector<double> run(const Optimizer& optimizer, BatchProblem& problem,
                        std::vector<double> start, OptimizerReport* report = nullptr) {
  OptimizerReport r = optimizer.minimize(problem, start.data(), {});
  if (report) *report = r;
  return start;
}

std::unique_ptr<Optimizer> make_greedy(const std::string& json_text) {
  Registry registry;
  plugins::register_greedy_gd(registry);
  nlohmann::json block = nlohmann::json::parse(json_text);
  block["type"] = "optimizer.greedy_gd";
  return registry.create<Optimizer>(block, "p.json: optimizer");
}

// Geometric multipliers 1, 1/2, ..., 2^-(n-1).
std::vector<double> halvings(int n) {
  std::vector<double> m;
  for (int i = 0; i < n; ++i) m.push_back(std::ldexp(1.0, -i));
  return m;
}

// ---- the test problems themselves ----------------------------------------------

TEST(OptimizerTestProblems, GradientsAreTangentGradientsOfTheRetraction) {
  ShiftedQuadratics quadratics(3, 4, 1);
  testing::Rosenbrocks rosenbrocks(3, 2);
  PoseAlignment alignment(3, 2, 3);
  const std::vector<std::pair<BatchProblem*, std::vector<double>>> cases = {
      {&quadratics, quadratics.start}, {&rosenbrocks, rosenbrocks.start},
      {&alignment, alignment.start}};
  for (const auto& [problem, start] : cases) {
    const std::int64_t B = problem->batch();
    const int D = problem->ambient_dim(), T = problem->tangent_dim();
    for (std::int64_t b = 0; b < B; ++b) {
      // f(delta) = cost of pose b at q ⊕ delta; its gradient at delta = 0.
      const auto f = [&](const std::vector<double>& delta, std::vector<double>* grad) {
        std::vector<double> q(B * D), d(B * T, 0.0), cost(B), g(B * T);
        std::copy(delta.begin(), delta.end(), d.begin() + b * T);
        problem->retract(start.data(), d.data(), q.data(), B);
        problem->evaluate(q.data(), cost.data(), grad ? g.data() : nullptr, nullptr);
        if (grad) std::copy(g.begin() + b * T, g.begin() + (b + 1) * T, grad->begin());
        return cost[b];
      };
      const auto check = testing::check_gradient(f, std::vector<double>(T, 0.0), 1e-6, 1e-4);
      EXPECT_LT(check.max_rel_error, 1e-5) << "component " << check.worst;
    }
  }
}

// ---- convergence ---------------------------------------------------------------

TEST(GreedyGd, ConvergesOnShiftedQuadratics) {
  ShiftedQuadratics problem(8, 5, 7);
  // Raw gradient: the step is a learning rate (weights go up to 10).
  GreedyGdOptions o;
  o.normalize = false;
  o.step_other = 0.2;
  o.decay = 1.0;
  o.iterations = 300;
  o.patience = 3;
  OptimizerReport report;
  const auto q = run(GreedyGd(o), problem, problem.start, &report);
  EXPECT_LT(problem.error(q), 1e-6);
  EXPECT_LT(report.mean_cost.back(), 1e-12);
  EXPECT_EQ(report.mean_cost.size(), static_cast<std::size_t>(report.iterations + 1));
  EXPECT_THAT(report.message, HasSubstr("no pose improved"));
  EXPECT_EQ(report.termination, Termination::kNoProgress);
  std::printf("[ greedy   ] quadratics: %lld iterations, %lld evaluations, %lld calls\n",
              static_cast<long long>(report.iterations), static_cast<long long>(report.evaluations),
              static_cast<long long>(report.calls));
}

TEST(GreedyGd, ConvergesOnPoseAlignmentWithClampedJoints) {
  PoseAlignment problem(8, 3, 11);
  // Normalized directions move each group by base · multiplier: the decay lets the
  // steps shrink towards the minimum; patience outlasts a decay period.
  GreedyGdOptions o;
  o.step_translation = 0.05;
  o.step_rotation = 0.5;
  o.step_joints = 0.5;
  o.multipliers = halvings(8);
  o.decay = 0.5;
  o.decay_every = 20;
  o.iterations = 400;
  o.patience = 21;
  OptimizerReport report;
  const auto q = run(GreedyGd(o), problem, problem.start, &report);
  EXPECT_LT(problem.error(q), 1e-6);
  std::printf("[ greedy   ] alignment: %lld iterations, %lld evaluations, %lld calls, error %.2g\n",
              static_cast<long long>(report.iterations), static_cast<long long>(report.evaluations),
              static_cast<long long>(report.calls), problem.error(q));
}

TEST(GreedyGd, DefaultsLowerThePaperLikeProblem) {
  // BODex-like defaults (1 mm, 0.01 rad, x0.95 every 50) over 500 iterations.
  PoseAlignment problem(4, 3, 5);
  OptimizerReport report;
  run(GreedyGd(GreedyGdOptions{}), problem, problem.start, &report);
  EXPECT_EQ(report.iterations, 500);
  EXPECT_LT(report.mean_cost.back(), 0.01 * report.mean_cost.front());
}

// ---- the algorithm's promises ----------------------------------------------------

// Records the cost of every pose at each gradient evaluation (the accepted points).
class Recorder final : public BatchProblem {
 public:
  explicit Recorder(BatchProblem& inner) : costs(inner.batch()), inner_(inner) {}
  std::int64_t batch() const override { return inner_.batch(); }
  int ambient_dim() const override { return inner_.ambient_dim(); }
  int tangent_dim() const override { return inner_.tangent_dim(); }
  std::vector<TangentGroup> tangent_groups() const override { return inner_.tangent_groups(); }
  void retract(const double* q, const double* d, double* out, std::int64_t n) const override {
    inner_.retract(q, d, out, n);
  }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    inner_.evaluate(q, cost, grad, active);
    for (std::int64_t b = 0; grad && b < batch(); ++b)
      if (!active || active[b]) costs[b].push_back(cost[b]);
  }
  std::vector<std::vector<double>> costs;

 private:
  BatchProblem& inner_;
};

TEST(GreedyGd, CostNeverIncreasesPerPose) {
  PoseAlignment inner(6, 3, 21);
  Recorder problem(inner);
  OptimizerReport report;
  run(GreedyGd(GreedyGdOptions{}), problem, inner.start, &report);
  for (const auto& costs : problem.costs) {
    ASSERT_GT(costs.size(), 10u);
    for (std::size_t i = 1; i < costs.size(); ++i) EXPECT_LE(costs[i], costs[i - 1]);
  }
  for (std::size_t i = 1; i < report.mean_cost.size(); ++i)
    EXPECT_LE(report.mean_cost[i], report.mean_cost[i - 1]);
}

TEST(GreedyGd, MonotoneKeepsThePoseWhenEveryCandidateIsWorse) {
  // One quadratic 0.05 from its centre; raw steps of 10 and 5 times the gradient overshoot.
  ShiftedQuadratics problem(1, 1, 3);
  const std::vector<double> start = {problem.centre[0] + 0.05};
  GreedyGdOptions o;
  o.normalize = false;
  o.step_other = 10;
  o.multipliers = {1, 0.5};
  o.iterations = 1;
  EXPECT_EQ(run(GreedyGd(o), problem, start), start);
  o.monotone = false;  // takes the better of the two overshoots: centre - 0.2
  EXPECT_NEAR(run(GreedyGd(o), problem, start)[0], problem.centre[0] - 0.2, 1e-12);
}

TEST(GreedyGd, StepsUseEachKindsBaseStepNormalizationAndDecay) {
  // A linear cost: the largest candidate always wins, so each step is exactly
  // base · decay^floor((it - 1) / decay_every) along the normalized gradient.
  class Linear final : public testing::EuclideanProblems {
   public:
    Linear() : EuclideanProblems(1, 5, {{TangentKind::kTranslation, 2}, {TangentKind::kJoints, 3}}) {}
    double pose_cost(std::int64_t, const double* x, double* grad) const override {
      const double g[5] = {3, 4, 1, 2, 2};
      double f = 0;
      for (int k = 0; k < 5; ++k) {
        f += g[k] * x[k];
        if (grad) grad[k] = g[k];
      }
      return f;
    }
  } problem;
  GreedyGdOptions o;
  o.step_translation = 0.001;
  o.step_joints = 0.03;
  o.decay = 0.5;
  o.decay_every = 2;
  o.iterations = 5;
  const auto q = run(GreedyGd(o), problem, std::vector<double>(5, 0.0));
  const double travelled = 1 + 1 + 0.5 + 0.5 + 0.25;
  const double expected[5] = {-0.001 * 0.6, -0.001 * 0.8, -0.03 / 3, -0.03 * 2 / 3, -0.03 * 2 / 3};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(q[k], travelled * expected[k], 1e-15) << k;
}

TEST(GreedyGd, IsDeterministic) {
  PoseAlignment problem(5, 2, 8);
  OptimizerReport a, b;
  const GreedyGd optimizer(GreedyGdOptions{});
  const auto qa = run(optimizer, problem, problem.start, &a);
  const auto qb = run(optimizer, problem, problem.start, &b);
  EXPECT_EQ(qa, qb);
  EXPECT_EQ(a.mean_cost, b.mean_cost);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(GreedyGd, PosesThatCannotImproveCostNoEvaluationsUntilTheStepDecays) {
  // Started at their minima, no pose can improve: after the first iteration nothing is
  // evaluated until a decay, and patience stops the run.
  ShiftedQuadratics problem(4, 3, 2);
  GreedyGdOptions o;
  o.iterations = 100;
  o.decay_every = 10;
  o.patience = 25;
  OptimizerReport report;
  const auto q = run(GreedyGd(o), problem, problem.centre, &report);
  EXPECT_EQ(q, problem.centre);
  // Start, then 4 candidates at iterations 1, 11 and 21 (decays reopen the search).
  EXPECT_EQ(report.evaluations, 4 + 3 * 4 * 4);
  EXPECT_EQ(report.iterations, 25);
  EXPECT_THAT(report.message, HasSubstr("no pose improved for 25 iterations"));
}

TEST(GreedyGd, ReportsProgressEveryIteration) {
  PoseAlignment problem(2, 0, 4);
  GreedyGdOptions o;
  o.iterations = 7;
  std::vector<OptimizerProgress> seen;
  auto q = problem.start;
  const OptimizerReport report =
      GreedyGd(o).minimize(problem, q.data(), [&](const OptimizerProgress& p) { seen.push_back(p); });
  ASSERT_EQ(seen.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(seen[i].done, i + 1);
    EXPECT_EQ(seen[i].total, 7);
    EXPECT_EQ(seen[i].mean_cost, report.mean_cost[i + 1]);
  }
}

// ---- configuration -----------------------------------------------------------------

TEST(GreedyGd, ConfigKeysReachTheOptions) {
  auto optimizer = make_greedy(
      R"({"iterations": 20, "step_translation": 0.002, "multipliers": [2, 1], "normalize": false,
          "decay": 0.9, "decay_every": 5, "monotone": false, "patience": 4})");
  const auto& o = dynamic_cast<const GreedyGd&>(*optimizer).options();
  EXPECT_EQ(o.iterations, 20);
  EXPECT_EQ(o.step_translation, 0.002);
  EXPECT_EQ(o.multipliers, (std::vector<double>{2, 1}));
  EXPECT_FALSE(o.normalize);
  EXPECT_EQ(o.decay, 0.9);
  EXPECT_EQ(o.decay_every, 5);
  EXPECT_FALSE(o.monotone);
  EXPECT_EQ(o.patience, 4);
}

TEST(GreedyGd, RejectsBadKeysWithTheirPath) {
  EXPECT_THAT([] { make_greedy(R"({"multipliers": []})"); },
              ThrowsMessage<Error>(HasSubstr("p.json: optimizer.multipliers: expected a non-empty array")));
  EXPECT_THAT([] { make_greedy(R"({"multipliers": [1, 0]})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.multipliers: expected a non-empty array of numbers each in [1e-06, 100]")));
  EXPECT_THAT([] { make_greedy(R"({"decay": 0})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.decay: expected a number in [0.01, 1], got 0")));
  EXPECT_THAT([] { make_greedy(R"({"iterations": -1})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.iterations")));
  EXPECT_THAT([] { make_greedy(R"({"step_size": 0.1})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.step_size: unknown key")));
}

TEST(GreedyGd, RejectsTangentGroupsThatDoNotTileTheTangentSpace) {
  class Bad final : public testing::EuclideanProblems {
   public:
    Bad() : EuclideanProblems(1, 4, {{TangentKind::kTranslation, 3}}) {}
    double pose_cost(std::int64_t, const double*, double*) const override { return 0; }
  } problem;
  std::vector<double> q(4, 0.0);
  EXPECT_THAT([&] { GreedyGd(GreedyGdOptions{}).minimize(problem, q.data(), {}); },
              ThrowsMessage<Error>(HasSubstr("tangent groups sum to 3, tangent dim is 4")));
}

}  // namespace
}  // namespace dexwrench
