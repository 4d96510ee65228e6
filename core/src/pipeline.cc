#include "dexwrench/pipeline.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

// Objects merge key by key and arrays element by element (so a preset can change
// one column of a table: [{}, {"cases": 0}]); anything else is replaced. A null
// member removes the key it names (an inherited key the extending file must not have).
void merge_into(nlohmann::json& base, const nlohmann::json& over) {
  if (base.is_array() && over.is_array()) {
    for (std::size_t i = 0; i < over.size(); ++i) {
      if (i < base.size())
        merge_into(base[i], over[i]);
      else
        base.push_back(over[i]);
    }
    return;
  }
  if (!base.is_object() || !over.is_object()) {
    base = over;
    return;
  }
  for (const auto& item : over.items()) {
    if (item.value().is_null())
      base.erase(item.key());
    else if (base.contains(item.key()))
      merge_into(base[item.key()], item.value());
    else
      base[item.key()] = item.value();
  }
}

// File names in a pipeline ("path" or "*_path" keys) are relative to the file that
// names them, so pipelines and their includes can move together.
void resolve_file_keys(nlohmann::json& json, const std::string& base_dir) {
  if (json.is_array()) {
    for (auto& item : json) resolve_file_keys(item, base_dir);
    return;
  }
  if (!json.is_object()) return;
  for (auto& item : json.items()) {
    const std::string& key = item.key();
    const bool is_path = key == "path" || (key.size() > 5 && key.compare(key.size() - 5, 5, "_path") == 0);
    if (is_path && item.value().is_string())
      item.value() = resolve_path(base_dir, item.value().get<std::string>());
    else
      resolve_file_keys(item.value(), base_dir);
  }
}

// Records `file` as the writer of every JSON path in `json` below `prefix`
// ("optimizer.monotone", "energies[2].weight"), over what earlier files wrote.
void record_origins(const nlohmann::json& json, const std::string& prefix, const std::string& file,
                    std::map<std::string, std::string>& origins) {
  if (json.is_array()) {
    for (std::size_t i = 0; i < json.size(); ++i) {
      const std::string at = prefix + "[" + std::to_string(i) + "]";
      origins[at] = file;
      record_origins(json[i], at, file, origins);
    }
    return;
  }
  if (!json.is_object()) return;
  for (const auto& item : json.items()) {
    const std::string at = prefix.empty() ? item.key() : prefix + "." + item.key();
    origins[at] = file;
    record_origins(item.value(), at, file, origins);
  }
}

// Null members left after merging (a file that removes a key it never inherited).
void drop_nulls(nlohmann::json& json) {
  if (json.is_array()) {
    for (auto& item : json) drop_nulls(item);
    return;
  }
  if (!json.is_object()) return;
  for (auto it = json.begin(); it != json.end();) {
    if (it->is_null()) {
      it = json.erase(it);
    } else {
      drop_nulls(*it);
      ++it;
    }
  }
}

nlohmann::json load_resolved(const std::string& path, std::set<std::string>& chain,
                             std::map<std::string, std::string>& origins);

// One document (read from `path`, or given in memory with `path` naming it and its
// relative names resolving against `base_dir`) with its "extends" chain merged in.
nlohmann::json resolve_document(nlohmann::json json, const std::string& path, const std::string& base_dir,
                                std::set<std::string>& chain, std::map<std::string, std::string>& origins) {
  if (!json.is_object()) throw Error(path + ": expected a JSON object at the top level");
  resolve_file_keys(json, base_dir);
  const auto extends = json.find("extends");
  if (extends == json.end()) {
    record_origins(json, "", path, origins);
    return json;
  }
  if (!extends->is_string()) throw Error(path + ": extends: expected a file name (a string)");
  const std::string base_path = resolve_path(base_dir, extends->get<std::string>());
  nlohmann::json base;
  try {
    base = load_resolved(base_path, chain, origins);
  } catch (...) {
    rethrow_with_context(path + ": extends");
  }
  json.erase("extends");
  record_origins(json, "", path, origins);
  merge_into(base, json);
  return base;
}

nlohmann::json load_resolved(const std::string& path, std::set<std::string>& chain,
                             std::map<std::string, std::string>& origins) {
  const std::string canonical = std::filesystem::weakly_canonical(path).string();
  if (!chain.insert(canonical).second) throw Error(path + ": \"extends\" forms a cycle");
  return resolve_document(read_json_file(path), path, std::filesystem::path(path).parent_path().string(), chain,
                          origins);
}

// Splits "a.b[2].c" into steps; numbers in brackets index arrays.
struct Step {
  std::string key;
  long index = -1;
};
std::vector<Step> split_path(const std::string& path, const std::string& where) {
  std::vector<Step> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      // "a..b", ".a" and "a." name no key: refused rather than read as "a.b".
      if (i == 0 || i + 1 == path.size() || path[i + 1] == '.' || path[i + 1] == '[')
        throw Error(where + ": empty key in '" + path + "' (expected KEY.KEY[INDEX]...)");
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw Error(where + ": unclosed '[' in '" + path + "'");
      try {
        steps.push_back({"", std::stol(path.substr(i + 1, close - i - 1))});
      } catch (const std::exception&) {
        throw Error(where + ": expected an index in '" + path + "'");
      }
      i = close + 1;
      continue;
    }
    std::size_t end = path.find_first_of(".[", i);
    if (end == std::string::npos) end = path.size();
    steps.push_back({path.substr(i, end - i)});
    i = end;
  }
  if (steps.empty()) throw Error(where + ": empty key");
  return steps;
}

// True when `text` is valid UTF-8: JSON strings must be, and nlohmann refuses to
// write others (its own check, so that both agree).
bool valid_utf8(const std::string& text) {
  try {
    (void)nlohmann::json(text).dump();
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

// `--set KEY=null` removes KEY (an object member).
void apply_override(nlohmann::json& json, const std::string& assignment,
                    std::map<std::string, std::string>* origins = nullptr) {
  const std::string where = "--set " + assignment;
  if (!valid_utf8(assignment)) throw Error(where + ": not valid UTF-8 text");
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw Error(where + ": expected KEY=VALUE");
  const std::string text = assignment.substr(eq + 1);
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) {
    // Plain words are strings; what starts like JSON (an array, an object, a quoted
    // string) must be JSON, or the typo would pass on as a string.
    const std::size_t first = text.find_first_not_of(" \t");
    if (first != std::string::npos && std::string("[{\"").find(text[first]) != std::string::npos) {
      try {
        parse_json_text(text, where + ": the value");
      } catch (const Error& e) {
        throw Error(std::string(e.what()) + " (the value is taken as JSON because it starts with " +
                    text[first] + ")");
      }
    }
    value = text;
  }
  nlohmann::json* node = &json;
  const std::vector<Step> steps = split_path(assignment.substr(0, eq), where);
  if (origins) (*origins)[assignment.substr(0, eq)] = where;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const Step& step = steps[s];
    if (value.is_null() && s + 1 == steps.size()) {
      if (node->is_null()) return;  // nothing there to remove
      if (step.index >= 0 || !node->is_object())
        throw Error(where + ": null removes a key of an object; '" + assignment.substr(0, eq) + "' is not one");
      node->erase(step.key);
      return;
    }
    if (step.index >= 0) {
      if (!node->is_array() || step.index >= static_cast<long>(node->size()))
        throw Error(where + ": index [" + std::to_string(step.index) + "] is out of range");
      node = &(*node)[step.index];
    } else {
      if (!node->is_object()) throw Error(where + ": '" + step.key + "' is not inside an object");
      node = &(*node)[step.key];
    }
  }
  *node = value;
}

}  // namespace

void apply_overrides(nlohmann::json& json, const std::vector<std::string>& assignments) {
  for (const auto& assignment : assignments) apply_override(json, assignment);
}

namespace {

// "line L, column C" of a byte offset (nlohmann counts the offending byte as 1-based).
std::string line_and_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < std::min<std::size_t>(byte, text.size()) && i + 1 < byte; ++i) {
    if (text[i] == '\n') { ++line; column = 1; } else { ++column; }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// A SAX pass that only tracks the JSON path, to say where a value the DOM parser
// refuses after lexing it (a number too large for a double) sits.
class PathTracker : public nlohmann::json_sax<nlohmann::json> {
 public:
  bool null() override { return done(); }
  bool boolean(bool) override { return done(); }
  bool number_integer(number_integer_t) override { return done(); }
  bool number_unsigned(number_unsigned_t) override { return done(); }
  bool number_float(number_float_t, const string_t&) override { return done(); }
  bool string(string_t&) override { return done(); }
  bool binary(binary_t&) override { return done(); }
  bool start_object(std::size_t) override { frames_.push_back({false, 0, ""}); return true; }
  bool key(string_t& key) override { frames_.back().key = key; return true; }
  bool end_object() override { frames_.pop_back(); return done(); }
  bool start_array(std::size_t) override { frames_.push_back({true, 0, ""}); return true; }
  bool end_array() override { frames_.pop_back(); return done(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    position_ = position;
    message_ = e.what();
    for (const Frame& frame : frames_)
      path_ += frame.array ? "[" + std::to_string(frame.index) + "]" : (path_.empty() ? "" : ".") + frame.key;
    return false;
  }
  std::size_t position_ = 0;
  std::string path_, message_;

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
  };
  bool done() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& where) {
  // UTF-16 (a byte-order mark, or a zero byte beside the first character) would read as
  // an "invalid literal"; JSON files are UTF-8.
  if (text.size() >= 2 && ((text[0] == '\xff' && text[1] == '\xfe') || (text[0] == '\xfe' && text[1] == '\xff') ||
                           text[0] == '\0' || text[1] == '\0'))
    throw Error(where + ": the file is UTF-16 text (or binary); save it as UTF-8");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's text says "parse error at line L, column C: syntax error ..."; keep what follows.
    std::string what = e.what();
    const std::size_t colon = what.find("parse error");
    if (colon != std::string::npos) what = what.substr(colon);
    const std::size_t detail = what.find(": ");
    if (what.rfind("parse error at line", 0) == 0 && detail != std::string::npos) what = what.substr(detail + 2);
    throw Error(where + ": malformed JSON at " + line_and_column(text, e.byte) + ": " + what);
  } catch (const nlohmann::json::exception&) {
    // Lexed but not representable (1e999): the second pass finds where.
    PathTracker tracker;
    nlohmann::json::sax_parse(text, &tracker);
    std::string what = tracker.message_;
    const std::size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    if (what.rfind("number overflow", 0) == 0) what += " (larger than a double can hold)";
    throw Error(where + ": " + (tracker.path_.empty() ? std::string() : tracker.path_ + ": ") + what +
                " at " + line_and_column(text, tracker.position_));
  }
}

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(path + ": is a folder, not a JSON file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open file" + (std::filesystem::exists(path, ec) ? "" : " (no such file)"));
  std::stringstream text;
  text << in.rdbuf();
  return parse_json_text(text.str(), path);
}

std::string resolve_path(const std::string& base_dir, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

// A pipeline may name size presets: {"sizes": {"quick": {...}}, "size": "quick"}
// merges sizes.quick into the pipeline (after --set, so `--set size=quick` works).
void apply_size(nlohmann::json& json, const std::string& path, std::map<std::string, std::string>& origins) {
  const auto size = json.find("size");
  if (size == json.end()) {
    json.erase("sizes");
    return;
  }
  const auto sizes = json.find("sizes");
  std::string available;
  if (sizes != json.end() && sizes->is_object())
    for (const auto& item : sizes->items()) available += " " + item.key();
  if (!size->is_string() || sizes == json.end() || !sizes->is_object() ||
      !sizes->contains(size->get<std::string>()))
    throw Error(path + ": size: expected one of the pipeline's sizes (" +
                (available.empty() ? std::string(" none defined") : available) + " ), got " +
                size->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const std::string name = size->get<std::string>();
  const nlohmann::json preset = (*sizes)[name];
  const auto defined = origins.find("sizes." + name);
  record_origins(preset, "", defined == origins.end() ? path : defined->second, origins);
  json.erase("sizes");
  json.erase("size");
  merge_into(json, preset);
}

namespace {

Pipeline finish_pipeline(nlohmann::json resolved, std::shared_ptr<std::map<std::string, std::string>> origins,
                         const std::string& path, std::string base_dir, const std::vector<std::string>& overrides) {
  auto json = std::make_shared<nlohmann::json>(std::move(resolved));
  // --set first (it may choose the size), then the preset, then --set again so that
  // what the command line says wins over the preset.
  for (const auto& assignment : overrides) apply_override(*json, assignment);
  apply_size(*json, path, *origins);
  for (const auto& assignment : overrides)
    if (assignment.rfind("size=", 0) != 0) apply_override(*json, assignment, origins.get());
  drop_nulls(*json);
  if (base_dir.empty()) base_dir = ".";
  return Pipeline{path, base_dir, json, origins};
}

}  // namespace

Pipeline load_pipeline(const std::string& path, const std::vector<std::string>& overrides) {
  std::set<std::string> chain;
  auto origins = std::make_shared<std::map<std::string, std::string>>();
  nlohmann::json resolved = load_resolved(path, chain, *origins);
  return finish_pipeline(std::move(resolved), origins, path, std::filesystem::path(path).parent_path().string(),
                         overrides);
}

Pipeline load_pipeline_document(const nlohmann::json& document, const std::string& name,
                                const std::string& base_dir, const std::vector<std::string>& overrides) {
  std::set<std::string> chain;
  auto origins = std::make_shared<std::map<std::string, std::string>>();
  nlohmann::json resolved = resolve_document(document, name, base_dir, chain, *origins);
  return finish_pipeline(std::move(resolved), origins, name, base_dir, overrides);
}

std::string attribute_error(const Pipeline& pipeline, const std::string& message) {
  const std::string prefix = pipeline.path + ": ";
  if (!pipeline.origins || message.rfind(prefix, 0) != 0) return message;
  const std::string rest = message.substr(prefix.size());
  std::string at = rest.substr(0, rest.find(": "));
  // The deepest part of the path that some file or --set wrote.
  while (!at.empty()) {
    const auto found = pipeline.origins->find(at);
    if (found != pipeline.origins->end()) {
      if (found->second == pipeline.path) return message;
      if (found->second.rfind("--set ", 0) == 0) return message + " (from " + found->second + ")";
      return found->second + ": " + rest + " (inherited by " + pipeline.path +
             " through \"extends\"; a null there removes a key)";
    }
    const std::size_t cut = at.find_last_of(".[");
    at = cut == std::string::npos ? "" : at.substr(0, cut);
  }
  return message;
}

}  // namespace dexwrench
