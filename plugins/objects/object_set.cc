#include "object_set.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/pipeline.h"
#include "mesh_import.h"
#include "object_mesh.h"
#include "object_physics.h"

namespace dexwrench::objects {
namespace {

struct Entry {
  std::string path;
  MeshLoadOptions options;
  std::string name;  // "" : the file stem
};

bool is_mesh_file(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return listed_mesh_extension(e);
}

// A number of a manifest entry, or the set's default; checked like the object.mesh key.
double entry_number(const nlohmann::json& item, const char* key, double fallback, double min, const std::string& where) {
  if (!item.contains(key)) return fallback;
  const auto& v = item.at(key);
  require(v.is_number() && v.get<double>() >= min,
          where + "." + key + ": expected a number >= " + std::to_string(min) + ", got " + v.dump());
  return v.get<double>();
}

}  // namespace

std::vector<ConfigKey> MeshSet::keys() {
  std::vector<ConfigKey> keys = {
      required(string_key("path", "", {},
                          "a folder (every .obj, .stl, .ply in it and, with assimp, .gltf, .glb, .dae, .3ds, .fbx, .off, by name) or a manifest .json "
                          "{\"meshes\": [{\"path\", \"scale\", \"size\", \"name\"}, ...]} (paths relative to it)")),
      numbers_key("sizes", {}, -1, "each mesh at each of these largest sides (m), named NAME@SIZE; overrides scale and size")};
  // scale and size are each mesh's defaults; a manifest entry may give its own.
  for (ConfigKey& key : mesh_load_keys(true)) keys.push_back(std::move(key));
  return keys;
}

MeshSet::MeshSet(const Config& config, const Registry* registry) {
  const std::string& path = config.string("path");
  const MeshLoadOptions defaults = mesh_load_options(config);

  std::vector<Entry> entries;
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    std::vector<std::filesystem::path> files;
    for (const auto& item : std::filesystem::directory_iterator(path, error))
      if (item.is_regular_file() && is_mesh_file(item.path())) files.push_back(item.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) entries.push_back({f.string(), defaults, ""});
    require(!entries.empty(), path + (assimp_available() ? ": no .obj, .stl, .ply, .gltf, .glb, .dae, .3ds, .fbx or .off files in this folder"
                                                      : ": no .obj, .stl or .ply files in this folder"));
  } else {
    require(std::filesystem::exists(path, error), path + ": no such folder or manifest");
    const nlohmann::json manifest = read_json_file(path);
    require(manifest.is_object() && manifest.contains("meshes") && manifest["meshes"].is_array() &&
                !manifest["meshes"].empty(),
            path + ": expected a manifest {\"meshes\": [{\"path\": \"mug.obj\", \"scale\": 0.01}, ...]}");
    const std::string base = std::filesystem::path(path).parent_path().string();
    for (std::size_t i = 0; i < manifest["meshes"].size(); ++i) {
      const nlohmann::json& item = manifest["meshes"][i];
      const std::string where = path + ": meshes[" + std::to_string(i) + "]";
      require(item.is_object() && item.contains("path") && item["path"].is_string(),
              where + ": expected {\"path\": FILE, ...}");
      for (const auto& [key, value] : item.items())
        require(key == "path" || key == "scale" || key == "size" || key == "name",
                where + ": unknown key '" + key + "' (expected path, scale, size, name)");
      Entry entry{resolve_path(base, item["path"].get<std::string>()), defaults, ""};
      entry.options.scale = entry_number(item, "scale", defaults.scale, 1e-9, where);
      entry.options.size = entry_number(item, "size", item.contains("scale") ? 0 : defaults.size, 0, where);
      if (item.contains("name")) {
        require(item["name"].is_string(), where + ".name: expected a string");
        entry.name = item["name"].get<std::string>();
      }
      entries.push_back(std::move(entry));
    }
  }

  const std::vector<double>& sizes = config.numbers("sizes");
  for (double s : sizes) require(s > 0, config.where("sizes") + ": expected sizes > 0 (metres)");
  for (const Entry& entry : entries) {
    TriangleMesh mesh = load_object_mesh(entry.path, entry.options);
    if (!entry.name.empty()) mesh.name = entry.name;
    if (sizes.empty()) {
      meshes_.push_back(std::move(mesh));
      continue;
    }
    // One object per size, from the loaded mesh (loading and cleaning once).
    const double side = largest_side(mesh);
    for (double s : sizes) {
      TriangleMesh scaled = mesh;
      for (double& v : scaled.vertices) v *= s / side;
      char suffix[32];
      std::snprintf(suffix, sizeof(suffix), "@%.3g", s);
      scaled.name = mesh.name + suffix;
      meshes_.push_back(std::move(scaled));
    }
  }
  decompose_meshes(registry, config, meshes_, [](const TriangleMesh&) { return true; }, defaults.quiet);
}

}  // namespace dexwrench::objects
