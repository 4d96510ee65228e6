#include "dexwrench/registry.h"

#include <nlohmann/json.hpp>

namespace dexwrench {

void Registry::add_erased(PluginInfo info, std::any create) {
  const std::string kind_prefix = info.kind + ".";
  if (info.name.rfind(kind_prefix, 0) != 0 || info.name.size() == kind_prefix.size())
    throw Error("plugin name '" + info.name + "' must start with its kind '" + kind_prefix + "'" +
                (info.library.empty() ? "" : " (in " + info.library + ")"));
  const auto found = entries_.find(info.name);
  if (found != entries_.end()) {
    // The same library registering again (loaded twice) is harmless.
    if (found->second.info.library == info.library && found->second.info.kind == info.kind) return;
    throw Error("plugin '" + info.name + "' from " +
                (info.library.empty() ? std::string("a built-in") : info.library) +
                " is already registered by " +
                (found->second.info.library.empty() ? std::string("a built-in")
                                                    : found->second.info.library));
  }
  const std::string name = info.name;
  entries_.emplace(name, Entry{std::move(info), std::move(create)});
}

const PluginInfo* Registry::find(std::string_view name) const {
  const auto found = entries_.find(name);
  return found == entries_.end() ? nullptr : &found->second.info;
}

std::vector<PluginInfo> Registry::list() const {
  std::vector<PluginInfo> infos;
  for (const auto& [name, entry] : entries_) infos.push_back(entry.info);
  return infos;
}

std::vector<std::string> Registry::names_of_kind(std::string_view kind) const {
  std::vector<std::string> names;
  for (const auto& [name, entry] : entries_)
    if (entry.info.kind == kind) names.push_back(name);
  return names;
}

const Registry::Entry& Registry::find_entry(const std::string& name, std::string_view kind,
                                            const std::string& where) const {
  const auto found = entries_.find(name);
  const std::string at = child_path(where, "type");
  if (found == entries_.end() || found->second.info.kind != kind) {
    std::string message = at + ": unknown " + std::string(kind) + " plugin '" + name + "'";
    if (found != entries_.end())
      message = at + ": '" + name + "' is a " + found->second.info.kind + " plugin, not a " +
                std::string(kind) + " plugin";
    const auto names = names_of_kind(kind);
    message += names.empty() ? " (no " + std::string(kind) + " plugins are loaded)"
                             : " (available:";
    for (const auto& n : names) message += " " + n;
    if (!names.empty()) message += ")";
    throw Error(message);
  }
  return found->second;
}

std::string Registry::located(const std::string& where, const std::string& message) {
  const std::string file = where.substr(0, where.find(':'));
  if (where.empty() || message.rfind(file, 0) == 0) return message;
  return where + (where.back() == ':' ? " " : ": ") + message;
}

std::string Registry::type_of(const nlohmann::json& block, const std::string& where) {
  if (!block.is_object())
    throw Error(where + ": expected an object with a \"type\", got " + block.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const auto type = block.find("type");
  if (type == block.end() || !type->is_string())
    throw Error(child_path(where, "type") + ": expected a plugin name (a string)");
  return type->get<std::string>();
}

}  // namespace dexwrench
