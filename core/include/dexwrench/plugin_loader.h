// Finding and loading plugin libraries.
//
// Plugin libraries are shared objects named `libdexwrench_*.so` that export
// `dexwrench_plugin_abi_version` and `dexwrench_register_plugins` (DEXWRENCH_PLUGIN_ENTRY,
// registry.h). default_plugin_dirs() lists where they are searched, in order: the
// installed layout beside the executable (bin/../lib/dexwrench/plugins), the plugin
// folder of the build that made libdexwrench.so, the configured install prefix's plugin
// folder, then each folder of DEXWRENCH_PLUGIN_PATH (colon-separated). The first folder
// holding a given file name wins.
#pragma once

#include <string>
#include <vector>

namespace dexwrench {

class Registry;

struct LoadedLibrary {
  std::string path;
  std::vector<std::string> plugins;  // names it added
};

// The folders searched by default, in the order above.
std::vector<std::string> default_plugin_dirs();

// Loads one library; throws Error naming the file if it cannot be opened, lacks the
// entry point, or was built for another ABI version.
LoadedLibrary load_plugin_library(Registry& registry, const std::string& path);

// Loads every plugin library in `dirs` (missing folders are skipped).
std::vector<LoadedLibrary> load_plugins(Registry& registry, const std::vector<std::string>& dirs);

}  // namespace dexwrench
