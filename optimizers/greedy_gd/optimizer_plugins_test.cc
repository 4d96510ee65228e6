// Every optimizer plugin in the build's plugin folder constructs with its defaults and
// lowers a smooth problem (as g2o's "every registered solver constructs" test).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dexwrench/optimizer.h"
#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include "optimizer_test_problems.h"

namespace dexwrench {
namespace {

TEST(OptimizerPlugins, EveryRegisteredOptimizerConstructsWithDefaultsAndLowersTheCost) {
  Registry registry;
  load_plugins(registry, {DEXWRENCH_TEST_PLUGIN_DIR});
  const std::vector<std::string> names = registry.names_of_kind(Optimizer::kKind);
  EXPECT_THAT(names, ::testing::Contains("optimizer.greedy_gd"));
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const auto optimizer = registry.create<Optimizer>(nlohmann::json{{"type", name}}, "test");
    testing::PoseAlignment problem(3, 2, 1);
    std::vector<double> q = problem.start;
    const OptimizerReport report = optimizer->minimize(problem, q.data(), {});
    ASSERT_FALSE(report.mean_cost.empty());
    EXPECT_LT(report.mean_cost.back(), 0.5 * report.mean_cost.front());
    EXPECT_GT(report.evaluations, 0);
    EXPECT_GT(report.calls, 0);
    EXPECT_FALSE(report.message.empty());
    std::int64_t poses = 0;
    for (const std::int64_t n : report.poses_by_termination) poses += n;
    EXPECT_EQ(poses, problem.batch()) << "every pose stops one way";
    EXPECT_GT(report.poses_by_termination[static_cast<int>(report.termination)], 0);
    EXPECT_THAT(report.brief_report(), ::testing::StartsWith(termination_name(report.termination)));
  }
}

}  // namespace
}  // namespace dexwrench
