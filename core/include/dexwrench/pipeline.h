// Pipeline files: JSON that names plugins and their settings.
//
// A pipeline may start from another with "extends": "base.json" (resolved relative
// to the file; objects merge key by key and arrays element by element, the extending
// file wins). Overrides from
// the command line (`--set batch=10 --set contact.delta_deg=0`) are applied last;
// a value is parsed as JSON if it can be, else taken as a string. Named size presets
// ("sizes": {"quick": {...}}) are merged in when "size" names one (`--set size=quick`).
// Values of keys named "path" or "*_path" are file names relative to the file that
// holds them; they are made relative to the working folder when the file is read.
// A null removes a key: `"monotone": null` in an extending file drops the inherited
// optimizer.monotone, as does `--set optimizer.monotone=null`.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dexwrench {

struct Pipeline {
  std::string path;      // the file, as given
  std::string base_dir;  // its folder
  std::shared_ptr<nlohmann::json> json;
  // Who wrote each JSON path ("optimizer.monotone", "energies[2].weight"): the file
  // (the pipeline or one it extends) or "--set KEY=VALUE".
  std::shared_ptr<const std::map<std::string, std::string>> origins;
};

// An Error message raised while building or running `pipeline` ("p.json: optimizer.x:
// unknown key"), its file replaced by the one that wrote the key when that is a file
// the pipeline extends, or with the --set that wrote it.
std::string attribute_error(const Pipeline& pipeline, const std::string& message);

// Reads, resolves "extends" and applies `overrides` ("a.b[2].c=VALUE"). Throws Error
// naming the file and JSON path of whatever is malformed.
Pipeline load_pipeline(const std::string& path, const std::vector<std::string>& overrides = {});

// Applies "a.b[2].c=VALUE" assignments to a document, as --set does; errors name them.
void apply_overrides(nlohmann::json& json, const std::vector<std::string>& assignments);

// Parses JSON text; errors name `where` and the line and column.
nlohmann::json parse_json_text(const std::string& text, const std::string& where);
// Reads and parses a JSON file; errors name the file.
nlohmann::json read_json_file(const std::string& path);

// `base_dir`/`path` unless `path` is absolute.
std::string resolve_path(const std::string& base_dir, const std::string& path);

}  // namespace dexwrench
