#include "object_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "dexwrench/error.h"
#include "procedural_objects.h"

namespace dexwrench::objects {

std::vector<ConfigKey> MeshObject::keys() {
  return {required(string_key("path", "", {},
                              "mesh file (.obj, .stl, .ply); pipelines resolve it relative to "
                              "the pipeline file")),
          // Any positive factor; the tiny bound only keeps 0 (a collapsed mesh) out.
          number_key("scale", 1.0, 1e-9, std::numeric_limits<double>::infinity(),
                     "factor from the file's units to metres (0.001 for millimetres)"),
          bool_key("center", false, "move the bounding-box centre to the origin")};
}

MeshObject::MeshObject(const Config& config) {
  mesh_ = load_object_mesh(config.string("path"), config.number("scale"), config.boolean("center"));
}

TriangleMesh load_object_mesh(const std::string& path, double scale, bool center) {
  require(scale > 0 && std::isfinite(scale),
          path + ": scale must be a finite number > 0, got " + std::to_string(scale));
  TriangleMesh mesh = load_mesh(path);

  // Units first, then the optional recentring.
  scale_mesh(mesh, scale, scale, scale);
  if (center) {
    std::array<double, 3> low = {mesh.vertices[0], mesh.vertices[1], mesh.vertices[2]}, high = low;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      low[i % 3] = std::min(low[i % 3], mesh.vertices[i]);
      high[i % 3] = std::max(high[i % 3], mesh.vertices[i]);
    }
    translate_mesh(mesh, -(low[0] + high[0]) / 2, -(low[1] + high[1]) / 2, -(low[2] + high[2]) / 2);
  }

  // Inside and outside only mean something for a closed surface.
  const std::int64_t open_edges = count_open_edges(mesh);
  require(open_edges == 0,
          path + ": mesh is not watertight (" + std::to_string(open_edges) + " open edges)");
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
