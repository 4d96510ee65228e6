// Typed, validated plugin configuration.
//
// A plugin declares its keys as data (name, type, default, range, one line of doc);
// `Config::parse` checks a JSON object against them before the plugin sees it:
// unknown keys, wrong types and out-of-range values are refused with a message
// naming the JSON path. The plugin then reads plain values:
//
//   const std::vector<ConfigKey> keys = {
//       number_key("delta_deg", 15.0, 0.0, 45.0, "relaxation angle (Eq. 7), degrees")};
//   Config config = Config::parse(json, keys, "pipeline.json: contact");
//   double delta = config.number("delta_deg");
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <variant>
#include <vector>

namespace dexwrench {

enum class KeyType { kBool, kInt, kNumber, kString, kNumbers, kJson, kObject };

// "bool", "int", "number", "string", "numbers", "json", "object".
const char* key_type_name(KeyType type);

// A value of a config key. std::monostate marks "no default: the key is required".
using ConfigValue =
    std::variant<std::monostate, bool, std::int64_t, double, std::string, std::vector<double>>;

struct ConfigKey {
  std::string name;
  KeyType type = KeyType::kNumber;
  ConfigValue default_value;  // monostate: required
  double min = -std::numeric_limits<double>::infinity();  // numbers, ints, array elements
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // strings: allowed values (empty: any)
  std::string doc;
  std::int64_t length = -1;  // numbers: required array length (-1: any non-empty)
  std::vector<ConfigKey> children;  // objects: the keys of the nested block
};

// Builders that keep key tables short and readable.
ConfigKey bool_key(std::string name, bool def, std::string doc);
ConfigKey int_key(std::string name, std::int64_t def, std::int64_t min, std::int64_t max,
                  std::string doc);
ConfigKey number_key(std::string name, double def, double min, double max, std::string doc);
ConfigKey string_key(std::string name, std::string def, std::vector<std::string> choices,
                     std::string doc);
ConfigKey numbers_key(std::string name, std::vector<double> def, std::int64_t length,
                      std::string doc);
ConfigKey json_key(std::string name, std::string doc);  // optional free-form JSON
// A nested block with keys of its own, checked like the top level (its path in messages
// is "where.name.key"); absent, it is {} (every child's default) unless required.
ConfigKey object_key(std::string name, std::vector<ConfigKey> children, std::string doc);
ConfigKey required(ConfigKey key);                      // drops the default

// A range like "[0, 45]" or ">= 0" for messages and listings; empty if unbounded.
std::string describe_range(const ConfigKey& key);
// The default as text ("15", "true", "\"pcf\"", "required").
std::string describe_default(const ConfigKey& key);

// The JSON path of a child: child_path("f.json:", "contact") == "f.json: contact",
// child_path("f.json: contact", "mu") == "f.json: contact.mu". A file alone is
// written with a trailing colon.
std::string child_path(const std::string& where, const std::string& key);
std::string index_path(const std::string& where, std::size_t index);  // "where[3]"

class Config {
 public:
  Config();
  // Validates `object` against `keys`. Keys in `ignore` (e.g. "type") are skipped.
  // `where` prefixes messages: "FILE: JSON.PATH".
  static Config parse(const nlohmann::json& object, const std::vector<ConfigKey>& keys,
                      const std::string& where, const std::vector<std::string>& ignore = {"type"});
  // Same, from JSON text (tests, the CLI).
  static Config parse_text(const std::string& json_text, const std::vector<ConfigKey>& keys,
                           const std::string& where);

  bool boolean(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  double number(const std::string& name) const;
  const std::string& string(const std::string& name) const;
  const std::vector<double>& numbers(const std::string& name) const;
  // A kJson or kObject key's value as written; null JSON if absent.
  const nlohmann::json& json(const std::string& name) const;
  // A kObject key's checked block.
  const Config& object(const std::string& name) const;
  bool has(const std::string& name) const;  // set explicitly or by default
  // Where the config came from, for messages the plugin raises itself.
  const std::string& where() const { return where_; }
  // "WHERE.name" for a message about one key.
  std::string where(const std::string& name) const;

 private:
  const ConfigValue& value(const std::string& name, KeyType type) const;
  std::map<std::string, ConfigValue> values_;
  std::map<std::string, std::shared_ptr<const nlohmann::json>> json_;
  std::map<std::string, std::shared_ptr<const Config>> objects_;
  std::string where_;
};

}  // namespace dexwrench
