// Finding and loading plugin libraries.
//
// Plugin libraries are shared objects named `libdexwrench_*.so` that export
// `dexwrench_register_plugins` (see registry.h). They are searched for in the
// build's (or installation's) plugin folder and in the folders listed in the
// environment variable DEXWRENCH_PLUGIN_PATH (colon-separated), in that order.
#pragma once

#include <string>
#include <vector>

namespace dexwrench {

class Registry;

struct LoadedLibrary {
  std::string path;
  std::vector<std::string> plugins;  // names it added
};

// The folders searched by default: the built-in plugin folder, then DEXWRENCH_PLUGIN_PATH.
std::vector<std::string> default_plugin_dirs();

// Loads one library; throws Error naming the file if it cannot be opened, lacks the
// entry point, or was built for another ABI version.
LoadedLibrary load_plugin_library(Registry& registry, const std::string& path);

// Loads every plugin library in `dirs` (missing folders are skipped).
std::vector<LoadedLibrary> load_plugins(Registry& registry, const std::vector<std::string>& dirs);

}  // namespace dexwrench
