// Helpers of the in-tree tests: the testing kit (dexwrench/testing.h: gradient checks,
// conformance checks, temporary folders, commands) and running this build's CLI.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "dexwrench/registry.h"
#include "dexwrench/testing.h"

namespace dexwrench::testing {

// A registry with the plugins of these register functions (the plugins' static libraries
// are linked into the tests): registry_with({plugins::register_energy_distance, ...}).
Registry registry_with(std::initializer_list<void (*)(Registry&)> registers);

// The in-tree test beside an energy: `block` evaluated on the testing kit's setting (B
// poses from `seed`), each pose's cost expected to be expected(case, poses, b), at least
// one of them non-zero (so that the case exercises the term); then the kit's conformance
// check of the same block. `registry` must hold contact.pcf (the kit's contact model).
using ExpectedCost = std::function<double(const EnergyCase& c, const PoseBatch& poses, std::int64_t b)>;
void expect_energy(const Registry& registry, const nlohmann::json& block, const ExpectedCost& expected,
                   std::int64_t B = 8, std::uint64_t seed = 3);

// Runs the built CLI with arguments (appended verbatim).
CommandResult run_cli(const std::string& arguments);

// True when the build made the plugin library libdexwrench_<name>.so (CPU-only plugins
// are left out of GPU-machine builds, whose tests then skip what needs them).
bool plugin_built(const std::string& name);

}  // namespace dexwrench::testing
