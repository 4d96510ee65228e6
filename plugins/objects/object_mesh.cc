#include "object_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "dexwrench/error.h"
#include "dexwrench/mesh_clean.h"
#include "mesh_import.h"
#include "object_physics.h"
#include "procedural_objects.h"
#include "self_intersection.h"
#include "volume_repair.h"

namespace dexwrench::objects {

std::vector<ConfigKey> mesh_load_keys(bool center) {
  // Any positive factor; the tiny bound only keeps 0 (a collapsed mesh) out.
  return {number_key("scale", 1.0, 1e-9, std::numeric_limits<double>::infinity(),
                     "factor from the file's units to metres (0.001 for millimetres)"),
          number_key("size", 0, 0, 100,
                     "> 0: scale uniformly so that the largest bounding-box side is this many metres "
                     "(instead of scale; e.g. 0.06-0.15 for normalized object sets)"),
          bool_key("center", center, "move the bounding-box centre to the origin"),
          bool_key("repair", true,
                   "close holes; rebuild meshes with non-manifold edges, crossing triangles or holes that cannot be "
                   "filled through a level set (false: refuse open and non-manifold meshes, keep crossing ones)"),
          number_key("repair_voxel", 0.004, 1e-4, 0.05,
                     "the level-set repair's voxel side, relative to the bounding diagonal"),
          int_key("max_triangles", 200000, 0, std::numeric_limits<std::int32_t>::max(),
                  "meshes with more triangles are simplified through a level set for the object queries (0: never)"),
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
  options.repair_voxel = config.number("repair_voxel");
  options.max_triangles = config.integer("max_triangles");
  return options;
}

std::vector<ConfigKey> MeshObject::keys() {
  std::vector<ConfigKey> keys = {required(string_key(
      "path", "", {}, "mesh file (.obj, .stl, .ply; with assimp also .gltf, .glb, .dae, .3ds, .fbx and more); pipelines resolve it "
      "relative to the pipeline file"))};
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
  TriangleMesh mesh = read_mesh_file(path, &cleaned);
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
  // Heavy meshes are simplified through the same level set (one rebuild does both).
  const double diagonal = bounding_diagonal(mesh);
  const bool heavy = options.max_triangles > 0 && mesh.triangle_count() > options.max_triangles;
  // Crossing triangles (parts modelled apart that overlap) leave no consistent inside.
  const std::int64_t crossings = options.repair && !heavy ? count_self_intersections(mesh, 100000) : 0;
  const bool rebuild = options.repair && (open_edges > 0 || cleaned.nonmanifold_edges > 0 || crossings > 0);
  if (open_edges > 0 && !(rebuild && volume_remesh_available())) {
    std::string why = std::to_string(open_edges) + " open edges";
    if (cleaned.nonmanifold_edges > 0)
      why += ", " + std::to_string(cleaned.nonmanifold_edges) + " of them shared by 3 or more triangles";
    throw Error(path + ": mesh is not watertight (" + why + ")" +
                (options.repair ? " and the hole filling could not close it (non-manifold edges); the level-set "
                                  "repair needs OpenVDB, which this build lacks"
                                : "; repair: true closes holes"));
  }
  if (rebuild || heavy) {
    double voxel = options.repair_voxel * diagonal;
    const std::int64_t before = mesh.triangle_count();
    if (heavy) {
      // About half of max_triangles: the level set makes some 3 triangles per voxel-square of surface.
      const double area = surface_area(mesh);
      voxel = std::max(rebuild ? voxel : 0.0, std::sqrt(3.0 * area / (0.5 * static_cast<double>(options.max_triangles))));
    }
    const auto why = [&] {
      std::string text;
      const auto add = [&](std::int64_t n, const char* what) {
        if (n > 0) text += (text.empty() ? "" : ", ") + std::to_string(n) + what;
      };
      add(open_edges, " open edges");
      add(cleaned.nonmanifold_edges, " edges shared by 3 or more triangles");
      add(crossings, crossings >= 100000 ? "+ crossing triangle pairs" : " crossing triangle pairs");
      if (heavy) text += (text.empty() ? "" : ", ") + std::to_string(before) + " triangles, above max_triangles";
      return text;
    }();
    const double volume_before = std::abs(signed_volume(mesh));
    VolumeRemesh remesh = volume_remesh(mesh, voxel, path, heavy ? 0.0 : kRepairAdaptivity);
    char text[640];
    std::snprintf(text, sizeof(text),
                  "%s: rebuilt through a level set (%s): voxel %.3g mm, %lld -> %lld triangles, volume %.4g -> "
                  "%.4g cm3, in %.1f s; the result lies within %.3g mm of the input, the input within %.3g mm of "
                  "the result",
                  heavy && !rebuild ? "simplified" : "repair", why.c_str(), 1e3 * voxel,
                  static_cast<long long>(before), static_cast<long long>(remesh.mesh.triangle_count()),
                  1e6 * volume_before, 1e6 * signed_volume(remesh.mesh), remesh.seconds,
                  1e3 * remesh.result_to_input, 1e3 * remesh.input_to_result);
    std::string line = text;
    if (remesh.input_far > 0)
      line += " (but " + std::to_string(remesh.input_far) + " input vertices more than " +
              std::to_string(1e3 * remesh.band).substr(0, 5) +
              " mm from it: faces of overlapping parts inside the solid, or flaps, that the rebuild left out)";
    note(line + (rebuild ? "; repair: false turns this off" : "; max_triangles: 0 turns this off"));
    mesh = std::move(remesh.mesh);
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
