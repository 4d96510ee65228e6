// dexwrench plugins: what is loaded, and each plugin's keys.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "dexwrench/error.h"
#include "dexwrench/registry.h"

namespace dexwrench::cli {
namespace {

struct KeyRow {
  std::string name, detail, default_text, doc;
};

// One row per key; a nested block's keys follow it as "block.key".
void add_rows(const std::vector<ConfigKey>& keys, const std::string& prefix, std::vector<KeyRow>& rows) {
  for (const auto& key : keys) {
    std::string detail = key_type_name(key.type);
    const std::string range = describe_range(key);
    if (!range.empty()) detail += " " + range;
    if (!key.choices.empty()) {
      detail += " {";
      for (std::size_t i = 0; i < key.choices.size(); ++i) detail += (i ? "|" : "") + key.choices[i];
      detail += "}";
    }
    rows.push_back({prefix + key.name, detail, describe_default(key), key.doc});
    if (key.type == KeyType::kObject) add_rows(key.children, prefix + key.name + ".", rows);
  }
}

void print_plugin(const PluginInfo& info) {
  std::printf("%s\n    %s\n", info.name.c_str(), info.summary.c_str());
  if (!info.library.empty()) std::printf("    from %s\n", info.library.c_str());
  std::vector<KeyRow> rows;
  add_rows(info.keys, "", rows);
  // Columns as wide as their longest entry (up to a cap), so that long key names keep them
  // aligned; an entry past the cap ends its line and the row goes on below, in the columns.
  constexpr int kCap = 40;
  int widths[3] = {0, 0, 0};
  for (const KeyRow& row : rows) {
    const std::string* cells[3] = {&row.name, &row.detail, &row.default_text};
    for (int c = 0; c < 3; ++c) {
      const int n = static_cast<int>(cells[c]->size());
      if (n <= kCap) widths[c] = std::max(widths[c], n);
    }
  }
  for (const KeyRow& row : rows) {
    const std::string* cells[3] = {&row.name, &row.detail, &row.default_text};
    std::string line = "    ";
    for (int c = 0; c < 3; ++c) {
      if (c == 2) line += "default ";
      line += *cells[c];
      const int pad = widths[c] - static_cast<int>(cells[c]->size());
      if (pad >= 0) {
        line += std::string(pad + 2, ' ');
      } else {  // too long: the next cell starts on a new line, in its column
        std::printf("%s\n", line.c_str());
        int indent = 4;
        for (int k = 0; k <= c; ++k) indent += widths[k] + 2 + (k == 2 ? 8 : 0);
        line = std::string(indent, ' ');
      }
    }
    std::printf("%s%s\n", line.c_str(), row.doc.c_str());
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
