// contact.@NAME@ under dexwrench's testing kit (dexwrench/testing.h): `ctest` runs it.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include "dexwrench/testing.h"

int main() {
  dexwrench::Registry registry;
  dexwrench::load_plugins(registry, dexwrench::default_plugin_dirs());
  if (!registry.find("contact.@NAME@")) dexwrench::load_plugin_library(registry, PLUGIN_FILE);
  // What every contact model must do: keys checked with their JSON path, finite support in
  // float and double alike, the VJP against central differences.
  const dexwrench::testing::Conformance conformance =
      dexwrench::testing::check_contact_model(registry, nlohmann::json{{"type", "contact.@NAME@"}});
  std::printf("%s", conformance.report().c_str());
  return conformance.ok() ? 0 : 1;
}
