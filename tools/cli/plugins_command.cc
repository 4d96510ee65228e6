// dexwrench plugins: what is loaded, and each plugin's keys.
#include <cstdio>
#include <string>

#include "commands.h"
#include "dexwrench/error.h"
#include "dexwrench/registry.h"

namespace dexwrench::cli {
namespace {

void print_plugin(const PluginInfo& info) {
  std::printf("%s\n    %s\n", info.name.c_str(), info.summary.c_str());
  if (!info.library.empty()) std::printf("    from %s\n", info.library.c_str());
  for (const auto& key : info.keys) {
    std::string detail = key_type_name(key.type);
    const std::string range = describe_range(key);
    if (!range.empty()) detail += " " + range;
    if (!key.choices.empty()) {
      detail += " {";
      for (std::size_t i = 0; i < key.choices.size(); ++i) detail += (i ? "|" : "") + key.choices[i];
      detail += "}";
    }
    std::printf("    %-18s %-28s default %-10s %s\n", key.name.c_str(), detail.c_str(),
                describe_default(key).c_str(), key.doc.c_str());
  }
}

}  // namespace

int run_plugins(const Registry& registry, const std::string& name) {
  if (!name.empty()) {
    const PluginInfo* info = registry.find(name);
    if (!info) throw Error("unknown plugin '" + name + "' (run `dexwrench plugins` for the list)");
    print_plugin(*info);
    return 0;
  }
  const auto infos = registry.list();
  if (infos.empty()) std::printf("no plugins found (searched the plugin folder and DEXWRENCH_PLUGIN_PATH)\n");
  for (const auto& info : infos) print_plugin(info);
  return 0;
}

}  // namespace dexwrench::cli
