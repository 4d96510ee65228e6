#include "nlopt_optimizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/registry.h"
#include "optimizer_test_problems.h"

namespace dexwrench::plugins {
void register_nlopt_optimizer(Registry& registry);
}

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing::PoseAlignment;

std::unique_ptr<Optimizer> make_nlopt(const std::string& json_text) {
  Registry registry;
  plugins::register_nlopt_optimizer(registry);
  nlohmann::json block = nlohmann::json::parse(json_text);
  block["type"] = "optimizer.nlopt";
  return registry.create<Optimizer>(block, "p.json: optimizer");
}

NloptOptions with(const std::string& algorithm) {
  NloptOptions o;
  o.algorithm = algorithm;
  o.ftol_rel = 1e-14;
  o.xtol_abs = 1e-10;
  o.max_evaluations = 3000;
  return o;
}

std::vector<double> run(const NloptOptions& o, BatchProblem& problem, std::vector<double> q,
                        const std::string& label, OptimizerReport* report = nullptr) {
  const OptimizerReport r = NloptOptimizer(o).minimize(problem, q.data(), {});
  std::printf("[ nlopt    ] %s %s: %lld evaluations (most per pose %lld); %s\n", o.algorithm.c_str(),
              label.c_str(), static_cast<long long>(r.evaluations),
              static_cast<long long>(r.iterations), r.message.c_str());
  if (report) *report = r;
  return q;
}

TEST(NloptOptimizer, EveryAlgorithmConvergesOnShiftedQuadratics) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"LD_LBFGS", 1e-7}, {"LD_MMA", 1e-6},        {"LD_SLSQP", 1e-7},
      {"LN_BOBYQA", 1e-6}, {"LN_NELDERMEAD", 1e-4}, {"LN_COBYLA", 1e-4}};
  for (const auto& [algorithm, tolerance] : cases) {
    SCOPED_TRACE(algorithm);
    testing::ShiftedQuadratics problem(4, 5, 7);
    const auto q = run(with(algorithm), problem, problem.start, "quadratics");
    EXPECT_LT(problem.error(q), tolerance);
  }
}

TEST(NloptOptimizer, QuasiNewtonAlgorithmsConvergeOnRosenbrock) {
  // Not LD_MMA: its conservative approximations crawl along the valley (0.01 off after
  // 3000 evaluations).
  for (const std::string algorithm : {"LD_LBFGS", "LD_SLSQP"}) {
    SCOPED_TRACE(algorithm);
    testing::Rosenbrocks problem(4, 3);
    const auto q = run(with(algorithm), problem, problem.start, "rosenbrock");
    EXPECT_LT(testing::Rosenbrocks::error(q), 1e-5);
  }
}

TEST(NloptOptimizer, LbfgsConvergesOnPoseAlignmentByRecentringTheChart) {
  PoseAlignment problem(8, 3, 11);
  NloptOptions o = with("LD_LBFGS");
  o.chart_radius = 0.3;
  OptimizerReport report;
  const auto q = run(o, problem, problem.start, "alignment", &report);
  EXPECT_LT(problem.error(q), 1e-5);
  EXPECT_THAT(report.message, ::testing::Not(HasSubstr("; 0 re-centrings")));
}

TEST(NloptOptimizer, DerivativeFreeConvergesOnPoseAlignment) {
  // No gradient, so the chart q0 ⊕ x is exact and never re-centred.
  PoseAlignment problem(4, 0, 11);
  OptimizerReport report;
  const auto q = run(with("LN_BOBYQA"), problem, problem.start, "alignment", &report);
  EXPECT_LT(problem.error(q), 1e-4);
  EXPECT_THAT(report.message, HasSubstr("; 0 re-centrings"));
}

TEST(NloptOptimizer, ReturnsTheBestPoseAndReportsBestCostPerEvaluation) {
  PoseAlignment problem(3, 2, 2);
  std::vector<double> q = problem.start, start_cost(3), end_cost(3);
  problem.evaluate(q.data(), start_cost.data(), nullptr, nullptr);
  std::vector<OptimizerProgress> seen;
  const OptimizerReport report = NloptOptimizer(with("LD_MMA")).minimize(
      problem, q.data(), [&](const OptimizerProgress& p) { seen.push_back(p); });
  problem.evaluate(q.data(), end_cost.data(), nullptr, nullptr);
  EXPECT_DOUBLE_EQ(report.mean_cost.front(), mean_of(start_cost));
  EXPECT_DOUBLE_EQ(report.mean_cost.back(), mean_of(end_cost));
  for (std::size_t i = 1; i < report.mean_cost.size(); ++i)
    EXPECT_LE(report.mean_cost[i], report.mean_cost[i - 1]);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen.back().done, 3);
}

TEST(NloptOptimizer, IsDeterministic) {
  PoseAlignment problem(3, 2, 8);
  OptimizerReport a, b;
  const auto qa = run(NloptOptions{}, problem, problem.start, "determinism 1", &a);
  const auto qb = run(NloptOptions{}, problem, problem.start, "determinism 2", &b);
  EXPECT_EQ(qa, qb);
  EXPECT_EQ(a.mean_cost, b.mean_cost);
}

TEST(NloptOptimizer, RethrowsErrorsOfTheProblem) {
  class Failing final : public testing::EuclideanProblems {
   public:
    Failing() : EuclideanProblems(2, 2) {}
    double pose_cost(std::int64_t, const double* x, double* grad) const override {
      if (++calls_ > 3) throw Error("mesh.obj: query failed");
      if (grad) grad[0] = grad[1] = 2 * x[0];
      return x[0] * x[0] + 1;
    }
    mutable int calls_ = 0;
  } problem;
  std::vector<double> q = {1, 1, 1, 1};
  EXPECT_THAT([&] { NloptOptimizer(NloptOptions{}).minimize(problem, q.data(), {}); },
              ThrowsMessage<Error>(HasSubstr("mesh.obj: query failed")));
}

TEST(NloptOptimizer, ConfigKeysReachTheOptions) {
  auto optimizer = make_nlopt(
      R"({"algorithm": "LN_COBYLA", "max_evaluations": 50, "step_rotation": 0.2, "chart_radius": 1})");
  const auto& o = dynamic_cast<const NloptOptimizer&>(*optimizer).options();
  EXPECT_EQ(o.algorithm, "LN_COBYLA");
  EXPECT_EQ(o.max_evaluations, 50);
  EXPECT_EQ(o.step_rotation, 0.2);
  EXPECT_EQ(o.chart_radius, 1.0);
}

TEST(NloptOptimizer, RejectsBadKeysWithTheirPath) {
  EXPECT_THAT([] { make_nlopt(R"({"algorithm": "GN_DIRECT"})"); },
              ThrowsMessage<Error>(HasSubstr(
                  "p.json: optimizer.algorithm: expected a string (one of \"LD_LBFGS\", \"LD_MMA\"")));
  EXPECT_THAT([] { make_nlopt(R"({"max_evaluations": 0})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.max_evaluations: expected an integer in [1, ")));
  EXPECT_THAT([] { make_nlopt(R"({"chart_radius": 5})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.chart_radius: expected a number in [0.01, 3], got 5")));
  EXPECT_THAT([] { make_nlopt(R"({"iterations": 10})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.iterations: unknown key")));
}

}  // namespace
}  // namespace dexwrench
