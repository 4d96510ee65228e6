#include "dexwrench/plugin_loader.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "dexwrench/error.h"
#include "dexwrench/registry.h"

namespace dexwrench {
namespace {

using EntryPoint = int (*)(Registry*);

// The folder holding the running executable, for an installed layout (bin/ next to lib/).
std::string executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

bool is_plugin_file(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  return name.rfind("libdexwrench_", 0) == 0 && path.extension() == ".so";
}

}  // namespace

std::vector<std::string> default_plugin_dirs() {
  std::vector<std::string> dirs;
  const std::string exe_dir = executable_dir();
  if (!exe_dir.empty()) dirs.push_back(exe_dir + "/../lib/dexwrench/plugins");
  dirs.push_back(DEXWRENCH_BUILD_PLUGIN_DIR);
  dirs.push_back(DEXWRENCH_INSTALL_PLUGIN_DIR);
  if (const char* env = std::getenv("DEXWRENCH_PLUGIN_PATH")) {
    std::string list = env;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t end = std::min(list.find(':', start), list.size());
      if (end > start) dirs.push_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  return dirs;
}

LoadedLibrary load_plugin_library(Registry& registry, const std::string& path) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw Error(path + ": cannot load plugin library: " + (why ? why : "unknown error"));
  }
  auto entry = reinterpret_cast<EntryPoint>(dlsym(handle, "dexwrench_register_plugins"));
  if (!entry) {
    dlclose(handle);
    throw Error(path + ": not a dexwrench plugin (no dexwrench_register_plugins entry point)");
  }
  // The version first: code built against another layout must not touch the registry.
  auto version = reinterpret_cast<int (*)()>(dlsym(handle, "dexwrench_plugin_abi_version"));
  const auto refuse = [&](const std::string& built_for) {
    dlclose(handle);
    throw Error(path + ": plugin built for ABI version " + built_for + ", this dexwrench has ABI version " +
                std::to_string(kAbiVersion) + "; rebuild the plugin against this dexwrench");
  };
  if (!version) refuse("3 or older (no dexwrench_plugin_abi_version)");
  if (const int abi = version(); abi != kAbiVersion) refuse(std::to_string(abi));
  // Names before and after tell what this library added.
  std::set<std::string> before;
  for (const auto& info : registry.list()) before.insert(info.name);
  registry.set_current_library(path);
  int abi = 0;
  try {
    abi = entry(&registry);
  } catch (...) {
    registry.set_current_library("");
    rethrow_with_context(path);
  }
  registry.set_current_library("");
  if (abi != kAbiVersion)
    throw Error(path + ": plugin built for ABI version " + std::to_string(abi) +
                ", this dexwrench has ABI version " + std::to_string(kAbiVersion) +
                "; rebuild the plugin against this dexwrench");
  LoadedLibrary loaded{path, {}};
  for (const auto& info : registry.list())
    if (!before.count(info.name)) loaded.plugins.push_back(info.name);
  // The library stays loaded for the life of the process: its code backs the registry.
  return loaded;
}

std::vector<LoadedLibrary> load_plugins(Registry& registry, const std::vector<std::string>& dirs) {
  std::vector<LoadedLibrary> loaded;
  std::set<std::string> seen;  // file names: the first folder that has one wins
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) continue;
    std::vector<std::filesystem::path> files;
    for (const auto& item : std::filesystem::directory_iterator(dir, ec))
      if (item.is_regular_file() && is_plugin_file(item.path())) files.push_back(item.path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      if (!seen.insert(file.filename().string()).second) continue;
      loaded.push_back(load_plugin_library(registry, std::filesystem::weakly_canonical(file).string()));
    }
  }
  return loaded;
}

}  // namespace dexwrench
