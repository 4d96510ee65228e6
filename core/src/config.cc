#include "dexwrench/config.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

std::string format_number(double x) {
  if (std::floor(x) == x && std::abs(x) < 1e15) return std::to_string(static_cast<long long>(x));
  std::ostringstream out;
  out << x;
  return out.str();
}

// "a number", "an integer", ... for messages.
std::string expected_of(const ConfigKey& key) {
  std::string what;
  switch (key.type) {
    case KeyType::kBool: what = "true or false"; break;
    case KeyType::kInt: what = "an integer"; break;
    case KeyType::kNumber: what = "a number"; break;
    case KeyType::kString: what = "a string"; break;
    case KeyType::kNumbers:
      what = key.length > 0 ? "an array of " + std::to_string(key.length) + " numbers"
                            : "a non-empty array of numbers";
      break;
    case KeyType::kJson: what = "JSON"; break;
    case KeyType::kObject: what = "an object"; break;
  }
  const std::string range = describe_range(key);
  if (!range.empty()) what += (key.type == KeyType::kNumbers ? " each " : " ") + range;
  if (!key.choices.empty()) {
    what += " (one of";
    for (std::size_t i = 0; i < key.choices.size(); ++i)
      what += (i ? ", \"" : " \"") + key.choices[i] + "\"";
    what += ")";
  }
  return what;
}

std::string shown(const nlohmann::json& value) {
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

bool in_range(const ConfigKey& key, double x) { return x >= key.min && x <= key.max; }

// Converts one JSON value to the key's type, or throws with the JSON path.
ConfigValue convert(const ConfigKey& key, const nlohmann::json& value, const std::string& path) {
  const auto fail = [&]() -> ConfigValue {
    throw Error(path + ": expected " + expected_of(key) + ", got " + shown(value));
  };
  switch (key.type) {
    case KeyType::kBool:
      if (!value.is_boolean()) fail();
      return value.get<bool>();
    case KeyType::kInt: {
      if (!value.is_number()) fail();
      const double x = value.get<double>();
      if (!std::isfinite(x) || std::floor(x) != x || !in_range(key, x)) fail();
      return static_cast<std::int64_t>(value.is_number_integer() ? value.get<std::int64_t>()
                                                                   : static_cast<std::int64_t>(x));
    }
    case KeyType::kNumber: {
      if (!value.is_number()) fail();
      const double x = value.get<double>();
      if (!std::isfinite(x) || !in_range(key, x)) fail();
      return x;
    }
    case KeyType::kString: {
      if (!value.is_string()) fail();
      std::string s = value.get<std::string>();
      if (!key.choices.empty() &&
          std::find(key.choices.begin(), key.choices.end(), s) == key.choices.end())
        fail();
      return s;
    }
    case KeyType::kNumbers: {
      if (!value.is_array() || value.empty()) fail();
      if (key.length > 0 && static_cast<std::int64_t>(value.size()) != key.length) fail();
      std::vector<double> xs;
      for (const auto& item : value) {
        if (!item.is_number() || !std::isfinite(item.get<double>()) ||
            !in_range(key, item.get<double>()))
          fail();
        xs.push_back(item.get<double>());
      }
      return xs;
    }
    case KeyType::kJson:
    case KeyType::kObject: return std::monostate{};
  }
  return std::monostate{};
}

ConfigKey make_key(std::string name, KeyType type, ConfigValue def, double min = -INFINITY,
                   double max = INFINITY) {
  ConfigKey key;
  key.name = std::move(name);
  key.type = type;
  key.default_value = std::move(def);
  key.min = min;
  key.max = max;
  return key;
}

}  // namespace

const char* key_type_name(KeyType type) {
  switch (type) {
    case KeyType::kBool: return "bool";
    case KeyType::kInt: return "int";
    case KeyType::kNumber: return "number";
    case KeyType::kString: return "string";
    case KeyType::kNumbers: return "numbers";
    case KeyType::kJson: return "json";
    case KeyType::kObject: return "object";
  }
  return "?";
}

ConfigKey bool_key(std::string name, bool def, std::string doc) {
  ConfigKey key = make_key(std::move(name), KeyType::kBool, def);
  key.doc = std::move(doc);
  return key;
}
ConfigKey int_key(std::string name, std::int64_t def, std::int64_t min, std::int64_t max,
                  std::string doc) {
  ConfigKey key = make_key(std::move(name), KeyType::kInt, def, static_cast<double>(min),
                           static_cast<double>(max));
  key.doc = std::move(doc);
  return key;
}
ConfigKey number_key(std::string name, double def, double min, double max, std::string doc) {
  ConfigKey key = make_key(std::move(name), KeyType::kNumber, def, min, max);
  key.doc = std::move(doc);
  return key;
}
ConfigKey string_key(std::string name, std::string def, std::vector<std::string> choices,
                     std::string doc) {
  ConfigKey key = make_key(std::move(name), KeyType::kString, std::move(def));
  key.choices = std::move(choices);
  key.doc = std::move(doc);
  return key;
}
ConfigKey numbers_key(std::string name, std::vector<double> def, std::int64_t length,
                      std::string doc) {
  ConfigKey key = make_key(std::move(name), KeyType::kNumbers, std::move(def));
  key.length = length;
  key.doc = std::move(doc);
  return key;
}
ConfigKey json_key(std::string name, std::string doc) {
  // Any non-monostate default marks the key optional; required() clears it.
  ConfigKey key = make_key(std::move(name), KeyType::kJson, std::string("optional"));
  key.doc = std::move(doc);
  return key;
}
ConfigKey object_key(std::string name, std::vector<ConfigKey> children, std::string doc) {
  ConfigKey key = make_key(std::move(name), KeyType::kObject, nlohmann::json::object().dump());
  key.children = std::move(children);
  key.doc = std::move(doc);
  return key;
}
ConfigKey required(ConfigKey key) {
  key.default_value = std::monostate{};
  return key;
}

std::string describe_range(const ConfigKey& key) {
  if (key.type != KeyType::kInt && key.type != KeyType::kNumber && key.type != KeyType::kNumbers)
    return "";
  const bool low = std::isfinite(key.min), high = std::isfinite(key.max);
  if (low && high) return "in [" + format_number(key.min) + ", " + format_number(key.max) + "]";
  if (low) return ">= " + format_number(key.min);
  if (high) return "<= " + format_number(key.max);
  return "";
}

std::string describe_default(const ConfigKey& key) {
  struct Visitor {
    std::string operator()(std::monostate) const { return "required"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double x) const { return format_number(x); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& xs) const {
      std::string s = "[";
      for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + format_number(xs[i]);
      return s + "]";
    }
  };
  if (key.type == KeyType::kJson || key.type == KeyType::kObject)
    return std::holds_alternative<std::monostate>(key.default_value) ? "required"
                                                                     : key.type == KeyType::kJson ? "optional" : "{}";
  return std::visit(Visitor{}, key.default_value);
}

Config::Config() = default;

Config Config::parse(const nlohmann::json& object, const std::vector<ConfigKey>& keys,
                     const std::string& where, const std::vector<std::string>& ignore) {
  if (!object.is_object())
    throw Error((where.empty() || where.back() == ':' ? where + " " : where + ": ") +
                "expected a JSON object, got " + shown(object));
  Config config;
  config.where_ = where;

  // Unknown keys first: a typo should not be silently ignored.
  std::set<std::string> known;
  for (const auto& key : keys) known.insert(key.name);
  for (const auto& item : object.items()) {
    if (known.count(item.key()) ||
        std::find(ignore.begin(), ignore.end(), item.key()) != ignore.end())
      continue;
    std::string message = child_path(where, item.key()) + ": unknown key (expected one of:";
    for (const auto& key : keys) message += " " + key.name;
    throw Error(message + (keys.empty() ? " none)" : ")"));
  }

  for (const auto& key : keys) {
    const auto found = object.find(key.name);
    if ((key.type == KeyType::kJson || key.type == KeyType::kObject) && found == object.end() &&
        std::holds_alternative<std::monostate>(key.default_value))
      throw Error(child_path(where, key.name) + ": missing required key (expected " + expected_of(key) + ")");
    if (key.type == KeyType::kJson) {
      if (found != object.end()) config.json_[key.name] = std::make_shared<nlohmann::json>(*found);
      continue;
    }
    if (key.type == KeyType::kObject) {
      if (found != object.end()) config.json_[key.name] = std::make_shared<nlohmann::json>(*found);
      config.objects_[key.name] = std::make_shared<const Config>(
          parse(found == object.end() ? nlohmann::json::object() : *found, key.children,
                child_path(where, key.name), {}));
      continue;
    }
    if (found == object.end()) {
      if (std::holds_alternative<std::monostate>(key.default_value))
        throw Error(child_path(where, key.name) + ": missing required key (expected " + expected_of(key) +
                    ")");
      config.values_[key.name] = key.default_value;
      continue;
    }
    config.values_[key.name] = convert(key, *found, child_path(where, key.name));
  }
  return config;
}

Config Config::parse_text(const std::string& json_text, const std::vector<ConfigKey>& keys,
                          const std::string& where) {
  nlohmann::json object;
  try {
    object = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + ": malformed JSON: " + e.what());
  }
  return parse(object, keys, where);
}

const ConfigValue& Config::value(const std::string& name, KeyType type) const {
  const auto found = values_.find(name);
  if (found == values_.end())
    throw std::logic_error("config key '" + name + "' (" + key_type_name(type) +
                           ") was not declared");
  return found->second;
}

bool Config::boolean(const std::string& name) const {
  return std::get<bool>(value(name, KeyType::kBool));
}
std::int64_t Config::integer(const std::string& name) const {
  return std::get<std::int64_t>(value(name, KeyType::kInt));
}
double Config::number(const std::string& name) const {
  const ConfigValue& v = value(name, KeyType::kNumber);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
const std::string& Config::string(const std::string& name) const {
  return std::get<std::string>(value(name, KeyType::kString));
}
const std::vector<double>& Config::numbers(const std::string& name) const {
  return std::get<std::vector<double>>(value(name, KeyType::kNumbers));
}
const nlohmann::json& Config::json(const std::string& name) const {
  static const nlohmann::json null_json;
  const auto found = json_.find(name);
  return found == json_.end() ? null_json : *found->second;
}
const Config& Config::object(const std::string& name) const {
  const auto found = objects_.find(name);
  if (found == objects_.end()) throw std::logic_error("config key '" + name + "' (object) was not declared");
  return *found->second;
}
bool Config::has(const std::string& name) const {
  return values_.count(name) > 0 || json_.count(name) > 0;
}
std::string Config::where(const std::string& name) const { return child_path(where_, name); }

std::string child_path(const std::string& where, const std::string& key) {
  if (where.empty()) return key;
  if (where.back() == ':') return where + " " + key;
  return where + "." + key;
}

std::string index_path(const std::string& where, std::size_t index) {
  return where + "[" + std::to_string(index) + "]";
}

}  // namespace dexwrench
