// The plugin registry.
//
// A plugin is described by data: a dotted name whose first part is its kind
// (`contact.pcf`), a one-line summary, the config keys it accepts and a `create`
// that builds a ready object from a validated Config (or throws Error; never a
// half-built object). Each interface names its kind (`ContactModel::kKind ==
// "contact"`). A plugin library registers its descriptors from one entry point:
//
//   void register_pcf(dexwrench::Registry& registry) {
//     registry.add<ContactModel>({"contact.pcf", "point contact with friction", keys,
//                                 [](const Config& c) { return std::make_unique<Pcf>(c); }});
//   }
//   DEXWRENCH_PLUGIN_ENTRY(register_pcf)
//
// Registering the same name twice from the same library is harmless; a different
// plugin under a taken name is refused.
#pragma once

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/error.h"

namespace dexwrench {

// Bumped whenever an interface or the registry changes layout.
inline constexpr int kAbiVersion = 5;

template <class Interface>
struct PluginDescriptor {
  std::string name;
  std::string summary;
  std::vector<ConfigKey> keys;
  std::function<std::unique_ptr<Interface>(const Config&)> create;
};

// What `dexwrench plugins` lists.
struct PluginInfo {
  std::string name;
  std::string kind;
  std::string summary;
  std::vector<ConfigKey> keys;
  std::string library;  // file it came from ("" for built-ins and statically linked ones)
};

class Registry {
 public:
  template <class Interface>
  void add(PluginDescriptor<Interface> descriptor) {
    PluginInfo info{descriptor.name, Interface::kKind, descriptor.summary, descriptor.keys,
                    current_library_};
    add_erased(std::move(info), std::any(std::move(descriptor.create)));
  }

  // Builds the plugin named by `block["type"]`, validating the other keys of `block`.
  // `where` is "FILE: JSON.PATH" of the block, used in every message.
  template <class Interface>
  std::unique_ptr<Interface> create(const nlohmann::json& block, const std::string& where) const {
    const std::string name = type_of(block, where);
    return create<Interface>(name, block, where);
  }

  template <class Interface>
  std::unique_ptr<Interface> create(const std::string& name, const nlohmann::json& block,
                                    const std::string& where) const {
    const Entry& entry = find_entry(name, Interface::kKind, where);
    Config config = Config::parse(block, entry.info.keys, where);
    using Factory = std::function<std::unique_ptr<Interface>(const Config&)>;
    const auto* factory = std::any_cast<Factory>(&entry.create);
    require(factory != nullptr, where + ": plugin '" + name + "' was built against another interface");
    try {
      return (*factory)(config);
    } catch (const Error& e) {
      throw Error(located(where, e.what()));
    }
  }

  const PluginInfo* find(std::string_view name) const;
  std::vector<PluginInfo> list() const;  // sorted by name
  // Names of one kind, for "did you mean" messages.
  std::vector<std::string> names_of_kind(std::string_view kind) const;

  // The loader sets this while a library's entry point runs.
  void set_current_library(std::string path) { current_library_ = std::move(path); }

 private:
  struct Entry {
    PluginInfo info;
    std::any create;
  };
  void add_erased(PluginInfo info, std::any create);
  const Entry& find_entry(const std::string& name, std::string_view kind,
                          const std::string& where) const;
  static std::string type_of(const nlohmann::json& block, const std::string& where);
  // A plugin's own error (a file it read, a value it checked) prefixed by the block's
  // JSON path, unless the message already starts from the same file.
  static std::string located(const std::string& where, const std::string& message);

  std::map<std::string, Entry, std::less<>> entries_;
  std::string current_library_;
};

}  // namespace dexwrench

#if defined(_WIN32)
#define DEXWRENCH_EXPORT __declspec(dllexport)
#else
#define DEXWRENCH_EXPORT __attribute__((visibility("default")))
#endif

// The C entry points of a plugin library: the ABI version it was compiled against, which
// the loader checks before anything registers, and the registration (which returns the
// version too).
#define DEXWRENCH_PLUGIN_ENTRY(register_fn)                                                 \
  extern "C" DEXWRENCH_EXPORT int dexwrench_plugin_abi_version() {                          \
    return ::dexwrench::kAbiVersion;                                                        \
  }                                                                                         \
  extern "C" DEXWRENCH_EXPORT int dexwrench_register_plugins(::dexwrench::Registry* registry) { \
    register_fn(*registry);                                                                 \
    return ::dexwrench::kAbiVersion;                                                        \
  }
