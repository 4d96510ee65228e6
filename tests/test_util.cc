#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace dexwrench::testing {

Registry registry_with(std::initializer_list<void (*)(Registry&)> registers) {
  Registry registry;
  for (const auto add : registers) add(registry);
  return registry;
}

void expect_energy(const Registry& registry, const nlohmann::json& block, const ExpectedCost& expected,
                   std::int64_t B, std::uint64_t seed) {
  SCOPED_TRACE(block.dump());
  const EnergyCase c(registry);
  const std::vector<double> q = c.poses(B, seed);
  auto energy = registry.create<Energy>(block, "test");
  energy->prepare(c.setup());
  std::vector<double> cost;
  c.evaluate(*energy, q, cost);
  const PoseBatch poses = c.batch(q);
  bool some = false;
  for (std::int64_t b = 0; b < B; ++b) {
    const double want = expected(c, poses, b);
    EXPECT_NEAR(cost[b], want, 1e-12 * (1 + std::abs(want))) << "pose " << b;
    some = some || want != 0;
  }
  EXPECT_TRUE(some) << "the cost is 0 at every pose: the case does not exercise the term";
  const Conformance result = check_energy(registry, block);
  EXPECT_TRUE(result.ok()) << result.report();
}

CommandResult run_cli(const std::string& arguments) {
  return run_command(std::string("DEXWRENCH_PLUGIN_PATH= '") + DEXWRENCH_CLI + "' " + arguments);
}

bool plugin_built(const std::string& name) {
  return std::filesystem::exists(std::string(DEXWRENCH_TEST_PLUGIN_DIR) + "/libdexwrench_" + name + ".so");
}

}  // namespace dexwrench::testing
