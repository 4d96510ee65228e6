// The BODex pipelines (tasks/baselines/) end to end through the CLI at their quick size, without
// the simulator: both plugins load, the keys of the pipelines are accepted, the run folder says
// which energy and optimizer ran.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_util.h"

namespace dexwrench {
namespace {

TEST(BodexPipeline, BoxAndCylinderRunAtTheirQuickSize) {
  const std::string dir = testing::make_temp_dir("bodex_pipeline");
  for (const std::string name : {"bodex", "bodex_cylinder"}) {
    const std::string out = dir + "/" + name;
    const testing::CommandResult r = testing::run_cli("run " + std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/baselines/" +
                                                      name + ".json -q --set size=quick --set evaluator=null --set output=" + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(out + "/summary.json");
    ASSERT_TRUE(in.good()) << out;
    const nlohmann::json summary = nlohmann::json::parse(in);
    const std::string text = summary.dump();
    EXPECT_NE(text.find("energy.bodex_qp"), std::string::npos) << name;
    EXPECT_NE(text.find("optimizer.bodex"), std::string::npos) << name;
    EXPECT_LT(summary["optimizer"]["final_cost"].get<double>(), summary["optimizer"]["initial_cost"].get<double>()) << name;
  }
}

}  // namespace
}  // namespace dexwrench
