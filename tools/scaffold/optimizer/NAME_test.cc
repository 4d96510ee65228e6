// optimizer.@NAME@ under dexwrench's testing kit (dexwrench/testing.h): `ctest` runs it.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include "dexwrench/testing.h"

int main() {
  dexwrench::Registry registry;
  dexwrench::load_plugins(registry, dexwrench::default_plugin_dirs());
  if (!registry.find("optimizer.@NAME@")) dexwrench::load_plugin_library(registry, PLUGIN_FILE);
  // What every optimizer must do: keys checked with their JSON path; on a batch of poses to
  // align it lowers every cost, leaves finite poses and reports consistently.
  const dexwrench::testing::Conformance conformance =
      dexwrench::testing::check_optimizer(registry, nlohmann::json{{"type", "optimizer.@NAME@"}, {"step", 0.1}});
  std::printf("%s", conformance.report().c_str());
  return conformance.ok() ? 0 : 1;
}
