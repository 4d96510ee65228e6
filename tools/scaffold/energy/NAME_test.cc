// energy.@NAME@ under dexwrench's testing kit (dexwrench/testing.h): `ctest` runs it.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include "dexwrench/testing.h"

namespace t = dexwrench::testing;

int main() {
  dexwrench::Registry registry;
  dexwrench::load_plugins(registry, dexwrench::default_plugin_dirs());  // dexwrench's own (contact.pcf)
  if (!registry.find("energy.@NAME@")) dexwrench::load_plugin_library(registry, PLUGIN_FILE);
  const nlohmann::json block = {{"type", "energy.@NAME@"}, {"height", 0.01}};
  int failures = 0;

  // What every energy must do: keys checked with their JSON path, finite outputs, gradients
  // against central differences in contact space and through the hand's kinematics.
  const t::Conformance conformance = t::check_energy(registry, block);
  std::printf("%s", conformance.report().c_str());
  failures += !conformance.ok();

  // What this energy must do: its value on the kit's hand and sphere.
  const t::EnergyCase setting(registry);
  auto energy = registry.create<dexwrench::Energy>(block, "test");
  energy->prepare(setting.setup());
  const std::vector<double> q = setting.poses(3, 1);
  const dexwrench::PoseBatch poses = setting.batch(q);
  std::vector<double> cost;
  setting.evaluate(*energy, q, cost);
  for (std::int64_t b = 0; b < poses.batch; ++b) {
    double expected = 0;
    for (int i = 0; i < poses.contacts; ++i) expected += std::pow(poses.contact_points[3 * (b * poses.contacts + i) + 2] - 0.01, 2);
    if (std::abs(cost[b] - expected) > 1e-12) {
      std::printf("FAIL: pose %lld: cost %g, expected %g\n", static_cast<long long>(b), cost[b], expected);
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
