#include "ceres_optimizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/registry.h"
#include "optimizer_test_problems.h"

namespace dexwrench::plugins {
void register_ceres_optimizer(Registry& registry);
}

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing::PoseAlignment;

std::unique_ptr<Optimizer> make_ceres(const std::string& json_text) {
  Registry registry;
  plugins::register_ceres_optimizer(registry);
  nlohmann::json block = nlohmann::json::parse(json_text);
  block["type"] = "optimizer.ceres";
  return registry.create<Optimizer>(block, "p.json: optimizer");
}

// Tight tolerances, so that the tests see the solution and not a tolerance.
CeresOptions tight() {
  CeresOptions o;
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-14;
  return o;
}

std::vector<double> run(const CeresOptions& o, BatchProblem& problem, std::vector<double> q,
                        const std::string& label, OptimizerReport* report = nullptr) {
  const OptimizerReport r = CeresOptimizer(o, "test").minimize(problem, q.data(), {});
  std::printf("[ ceres    ] %s: %lld iterations, %lld evaluations; %s\n", label.c_str(),
              static_cast<long long>(r.iterations), static_cast<long long>(r.evaluations),
              r.message.c_str());
  if (report) *report = r;
  return q;
}

TEST(CeresOptimizer, ConvergesOnShiftedQuadratics) {
  testing::ShiftedQuadratics problem(8, 5, 7);
  const auto q = run(tight(), problem, problem.start, "quadratics");
  EXPECT_LT(problem.error(q), 1e-7);
}

TEST(CeresOptimizer, ConvergesOnRosenbrock) {
  testing::Rosenbrocks problem(6, 3);
  const auto q = run(tight(), problem, problem.start, "rosenbrock");
  EXPECT_LT(testing::Rosenbrocks::error(q), 1e-6);
}

TEST(CeresOptimizer, ConvergesOnPoseAlignment) {
  PoseAlignment problem(8, 0, 11);
  const auto q = run(tight(), problem, problem.start, "alignment");
  EXPECT_LT(problem.error(q), 1e-6);
  // Plus is the problem's retract: quaternions stay unit.
  for (int b = 0; b < 8; ++b) {
    double n = 0;
    for (int k = 3; k < 7; ++k) n += q[b * 7 + k] * q[b * 7 + k];
    EXPECT_NEAR(n, 1.0, 1e-12);
  }
}

TEST(CeresOptimizer, ReachesJointLimitsThroughTheClampingRetract) {
  // Some joint targets lie beyond the limits: the clamped retract stops the joint at the
  // limit, and Ceres' projected-gradient test (|q - q ⊕ -g|) sees a stationary point.
  PoseAlignment problem(8, 3, 11);
  const auto q = run(tight(), problem, problem.start, "alignment with joints");
  EXPECT_LT(problem.error(q), 1e-5);
}

TEST(CeresOptimizer, ReportsMeanCostPerIterationAndProgressPerPose) {
  PoseAlignment problem(3, 0, 2);
  std::vector<double> q = problem.start, cost(3);
  problem.evaluate(q.data(), cost.data(), nullptr, nullptr);
  std::vector<OptimizerProgress> seen;
  const OptimizerReport report = CeresOptimizer(CeresOptions{}, "test").minimize(
      problem, q.data(), [&](const OptimizerProgress& p) { seen.push_back(p); });
  ASSERT_EQ(report.mean_cost.size(), static_cast<std::size_t>(report.iterations + 1));
  EXPECT_DOUBLE_EQ(report.mean_cost.front(), mean_of(cost));
  for (std::size_t i = 1; i < report.mean_cost.size(); ++i)
    EXPECT_LE(report.mean_cost[i], report.mean_cost[i - 1]);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen.back().done, 3);
  EXPECT_EQ(seen.back().total, 3);
  EXPECT_DOUBLE_EQ(seen.back().mean_cost, report.mean_cost.back());
  EXPECT_THAT(report.message, HasSubstr("CONVERGENCE: 3"));
  EXPECT_EQ(report.termination, Termination::kConverged);
  EXPECT_EQ(report.poses_by_termination[static_cast<int>(Termination::kConverged)], 3);
}

TEST(CeresOptimizer, IsDeterministic) {
  PoseAlignment problem(4, 2, 8);
  OptimizerReport a, b;
  const auto qa = run(CeresOptions{}, problem, problem.start, "determinism 1", &a);
  const auto qb = run(CeresOptions{}, problem, problem.start, "determinism 2", &b);
  EXPECT_EQ(qa, qb);
  EXPECT_EQ(a.mean_cost, b.mean_cost);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(CeresOptimizer, RethrowsErrorsOfTheProblem) {
  class Failing final : public testing::EuclideanProblems {
   public:
    Failing() : EuclideanProblems(2, 2) {}
    double pose_cost(std::int64_t, const double* x, double* grad) const override {
      if (++calls_ > 3) throw Error("mesh.obj: query failed");
      if (grad) grad[0] = grad[1] = 1;
      return x[0] + x[1];
    }
    mutable int calls_ = 0;
  } problem;
  std::vector<double> q(4, 0.0);
  EXPECT_THAT([&] { CeresOptimizer(CeresOptions{}, "test").minimize(problem, q.data(), {}); },
              ThrowsMessage<Error>(HasSubstr("mesh.obj: query failed")));
}

TEST(CeresOptimizer, ConfigKeysReachTheOptions) {
  auto optimizer = make_ceres(
      R"({"iterations": 30, "direction": "nonlinear_conjugate_gradient", "line_search": "armijo",
          "lbfgs_rank": 5, "function_tolerance": 1e-9})");
  const auto& o = dynamic_cast<const CeresOptimizer&>(*optimizer).options();
  EXPECT_EQ(o.iterations, 30);
  EXPECT_EQ(o.direction, "nonlinear_conjugate_gradient");
  EXPECT_EQ(o.line_search, "armijo");
  EXPECT_EQ(o.lbfgs_rank, 5);
  EXPECT_EQ(o.function_tolerance, 1e-9);
}

TEST(CeresOptimizer, RejectsBadKeysWithTheirPath) {
  EXPECT_THAT([] { make_ceres(R"({"line_search": "armijo"})"); },
              ThrowsMessage<Error>(HasSubstr(
                  "p.json: optimizer.line_search: \"armijo\" cannot be used with direction \"lbfgs\"")));
  EXPECT_THAT([] { make_ceres(R"({"direction": "newton"})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.direction: expected a string (one of \"lbfgs\"")));
  EXPECT_THAT([] { make_ceres(R"({"lbfgs_rank": 0})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.lbfgs_rank: expected an integer in [1, 1000]")));
  EXPECT_THAT([] { make_ceres(R"({"max_iterations": 10})"); },
              ThrowsMessage<Error>(HasSubstr("optimizer.max_iterations: unknown key")));
}

}  // namespace
}  // namespace dexwrench
