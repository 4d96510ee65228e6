// Every in-tree energy, optimizer and contact model passes the testing kit's conformance
// check of its kind (dexwrench/testing.h), loaded as the CLI loads it.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <tuple>

#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include "test_util.h"

namespace dexwrench {
namespace {

const Registry& loaded() {
  static const Registry* registry = [] {
    auto* r = new Registry;
    load_plugins(*r, {DEXWRENCH_TEST_PLUGIN_DIR});
    return r;
  }();
  return *registry;
}

TEST(Conformance, EveryEnergyOptimizerAndContactModel) {
  using Check = std::function<testing::Conformance(const nlohmann::json&)>;
  const std::vector<std::tuple<std::string, std::size_t, Check>> kinds = {
      {"energy", 6, [](const nlohmann::json& b) { return testing::check_energy(loaded(), b); }},
      {"optimizer", 1, [](const nlohmann::json& b) { return testing::check_optimizer(loaded(), b); }},
      {"contact", 2, [](const nlohmann::json& b) { return testing::check_contact_model(loaded(), b); }}};
  for (const auto& [kind, at_least, check] : kinds) {
    const auto names = loaded().names_of_kind(kind);
    EXPECT_GE(names.size(), at_least) << kind;
    for (const std::string& name : names) {
      const testing::Conformance result = check(nlohmann::json{{"type", name}});
      EXPECT_TRUE(result.ok()) << name << ":\n" << result.report();
      for (const std::string& note : result.notes) std::printf("[ conforms ] %s: %s\n", name.c_str(), note.c_str());
    }
  }
}

// The checks can fail: an energy whose gradient is off, one that accepts anything.
class WrongGradient final : public Energy {
 public:
  void prepare(const SynthesisSetup&) override {}
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      const double* x = poses.contact_points + 3 * poses.contacts * b;
      cost[b] = x[0] * x[0];
      if (gradient) gradient->contact_points[3 * poses.contacts * b] += 3 * x[0];  // 2 x[0] is right
    }
  }
};

// An energy that assigns its partials instead of adding them (it would erase the other energies').
class AssigningEnergy final : public Energy {
 public:
  void prepare(const SynthesisSetup&) override {}
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      const double* x = poses.contact_points + 3 * poses.contacts * b;
      cost[b] = x[0] * x[0];
      if (gradient) gradient->contact_points[3 * poses.contacts * b] = 2 * x[0];
    }
  }
};

TEST(Conformance, CatchesAnEnergyThatAssignsItsGradient) {
  Registry registry;
  load_plugins(registry, {DEXWRENCH_TEST_PLUGIN_DIR});
  registry.add<Energy>({"energy.assigning", "assigns", {}, [](const Config&) { return std::make_unique<AssigningEnergy>(); }});
  const testing::Conformance result = testing::check_energy(registry, nlohmann::json{{"type", "energy.assigning"}});
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.report().find("instead of adding"), std::string::npos) << result.report();
  EXPECT_EQ(result.report().find("central differences"), std::string::npos) << "its gradient is right: " << result.report();
}

TEST(Conformance, CatchesAWrongGradient) {
  Registry registry;
  load_plugins(registry, {DEXWRENCH_TEST_PLUGIN_DIR});  // the kit's setting needs contact.pcf
  registry.add<Energy>({"energy.wrong", "a wrong gradient", {number_key("scale", 1, 0, 10, "")},
                        [](const Config&) { return std::make_unique<WrongGradient>(); }});
  const testing::Conformance result = testing::check_energy(registry, nlohmann::json{{"type", "energy.wrong"}});
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.report().find("the gradient does not match central differences"), std::string::npos) << result.report();
}

}  // namespace
}  // namespace dexwrench
