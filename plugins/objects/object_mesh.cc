#include "object_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "dexwrench/error.h"
#include "dexwrench/mesh_clean.h"
#include "object_physics.h"
#include "procedural_objects.h"

namespace dexwrench::objects {

std::vector<ConfigKey> mesh_load_keys(bool center) {
  // Any positive factor; the tiny bound only keeps 0 (a collapsed mesh) out.
  return {number_key("scale", 1.0, 1e-9, std::numeric_limits<double>::infinity(),
                     "factor from the file's units to metres (0.001 for millimetres)"),
          number_key("size", 0, 0, 100,
                     "> 0: scale uniformly so that the largest bounding-box side is this many metres "
                     "(instead of scale; e.g. 0.06-0.15 for normalized object sets)"),
          bool_key("center", center, "move the bounding-box centre to the origin"),
          bool_key("repair", true, "close holes of open meshes (false: refuse them)"),
          bool_key("quiet", false, "no notes on stderr about cleaning, size and pieces"),
          decomposition_key("for every mesh")};
}

MeshLoadOptions mesh_load_options(const Config& config) {
  MeshLoadOptions options;
  options.scale = config.number("scale");
  options.size = config.number("size");
  options.center = config.boolean("center");
  options.repair = config.boolean("repair");
  options.quiet = config.boolean("quiet");
  return options;
}

std::vector<ConfigKey> MeshObject::keys() {
  std::vector<ConfigKey> keys = {required(string_key(
      "path", "", {}, "mesh file (.obj, .stl, .ply); pipelines resolve it relative to the pipeline file"))};
  for (ConfigKey& key : mesh_load_keys(false)) keys.push_back(std::move(key));
  return keys;
}

MeshObject::MeshObject(const Config& config, const Registry* registry) {
  const MeshLoadOptions options = mesh_load_options(config);
  mesh_ = load_object_mesh(config.string("path"), options);
  std::vector<TriangleMesh> meshes = {std::move(mesh_)};
  // The hull only where the mesh is convex: the decomposer finds out (one piece).
  decompose_meshes(registry, config, meshes, [](const TriangleMesh&) { return true; }, options.quiet);
  mesh_ = std::move(meshes[0]);
}

double largest_side(const TriangleMesh& mesh) {
  const auto size = bounding_box_size(mesh);
  return std::max({size[0], size[1], size[2]});
}

std::string size_warning(double side) {
  char text[256];
  if (side > 0.5) {
    const char* hint = side > 50 ? "millimetres? scale 0.001" : side > 5 ? "centimetres? scale 0.01" : "decimetres? scale 0.1";
    std::snprintf(text, sizeof(text),
                  "the object is %.3g m across (largest side), too large for a hand: is the file in %s, or set "
                  "size (metres)", side, hint);
    return text;
  }
  if (side < 0.005) {
    std::snprintf(text, sizeof(text),
                  "the object is %.3g mm across (largest side), too small for a hand: is scale right? (set size in "
                  "metres to normalize it)", 1e3 * side);
    return text;
  }
  return "";
}

TriangleMesh load_object_mesh(const std::string& path, double scale, bool center) {
  MeshLoadOptions options;
  options.scale = scale;
  options.center = center;
  options.quiet = true;
  return load_object_mesh(path, options);
}

TriangleMesh load_object_mesh(const std::string& path, const MeshLoadOptions& options) {
  const double scale = options.scale;
  require(scale > 0 && std::isfinite(scale),
          path + ": scale must be a finite number > 0, got " + std::to_string(scale));
  MeshCleanReport cleaned;
  TriangleMesh mesh = load_mesh(path, &cleaned);
  const auto note = [&](const std::string& text) {
    if (!options.quiet && !text.empty()) std::fprintf(stderr, "%s: %s\n", path.c_str(), text.c_str());
  };
  if (const std::string what = describe(cleaned); !what.empty()) note(what);
  if (cleaned.components > 1) note(std::to_string(cleaned.components) + " separate pieces of surface");

  // Units (or a size) first, then the optional recentring.
  const double factor = options.size > 0 ? options.size / largest_side(mesh) : scale;
  require(std::isfinite(factor) && factor > 0, path + ": the mesh has no extent to scale to size");
  scale_mesh(mesh, factor, factor, factor);
  if (options.center) {
    std::array<double, 3> low = {mesh.vertices[0], mesh.vertices[1], mesh.vertices[2]}, high = low;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      low[i % 3] = std::min(low[i % 3], mesh.vertices[i]);
      high[i % 3] = std::max(high[i % 3], mesh.vertices[i]);
    }
    translate_mesh(mesh, -(low[0] + high[0]) / 2, -(low[1] + high[1]) / 2, -(low[2] + high[2]) / 2);
  }
  if (const std::string warning = size_warning(largest_side(mesh)); !warning.empty()) note("warning: " + warning);

  // Inside and outside only mean something for a closed surface: close holes if allowed.
  std::int64_t open_edges = count_open_edges(mesh);
  if (open_edges > 0 && options.repair && cleaned.nonmanifold_edges == 0) {
    double patch = 0;
    const std::int64_t holes = fill_holes(mesh, &patch);
    const std::int64_t left = count_open_edges(mesh);
    if (holes > 0) {
      char text[200];
      std::snprintf(text, sizeof(text),
                    "repair: closed %lld hole(s) (%lld open edges), the patches at most %.3g mm from the input "
                    "(Hausdorff bound); repair: false refuses open meshes",
                    static_cast<long long>(holes), static_cast<long long>(open_edges), 1e3 * patch);
      note(text);
    }
    open_edges = left;
  }
  if (open_edges > 0) {
    std::string why = std::to_string(open_edges) + " open edges";
    if (cleaned.nonmanifold_edges > 0)
      why += ", " + std::to_string(cleaned.nonmanifold_edges) + " of them shared by 3 or more triangles";
    throw Error(path + ": mesh is not watertight (" + why + ")" +
                (options.repair ? " and the hole filling could not close it (holes that touch themselves, or "
                                  "non-manifold edges)"
                                : "; repair: true closes holes"));
  }
  orient_outward(mesh);
  require(signed_volume(mesh) > 0, path + ": mesh encloses no volume");
  return mesh;
}

std::int64_t count_open_edges(const TriangleMesh& mesh) {
  // Uses of each undirected edge: +1 for a -> b with a < b, +1 << 32 for the reverse.
  std::unordered_map<std::uint64_t, std::uint64_t> uses;
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = mesh.triangles[t + k], b = mesh.triangles[t + (k + 1) % 3];
      const auto low = static_cast<std::uint32_t>(std::min(a, b));
      const auto high = static_cast<std::uint32_t>(std::max(a, b));
      uses[(static_cast<std::uint64_t>(low) << 32) | high] += a < b ? 1 : (1ull << 32);
    }
  }
  // Good edges are used once in each direction.
  std::int64_t open = 0;
  for (const auto& [edge, count] : uses) open += count != ((1ull << 32) | 1) ? 1 : 0;
  return open;
}

}  // namespace dexwrench::objects
