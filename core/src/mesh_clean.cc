// Welding, de-duplication, consistent winding and hole filling (mesh_clean.h).
#include "dexwrench/mesh_clean.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "dexwrench/math.h"

namespace dexwrench {
namespace {

using V3 = Vec3<double>;

V3 vertex_at(const TriangleMesh& mesh, std::int64_t i) { return load3(&mesh.vertices[3 * i]); }

struct ArrayHash {
  template <class T, std::size_t N>
  std::size_t operator()(const std::array<T, N>& a) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const T& x : a) {
      std::uint64_t bits;
      if constexpr (sizeof(T) == 8) bits = std::bit_cast<std::uint64_t>(x);
      else bits = static_cast<std::uint64_t>(static_cast<std::uint32_t>(x));
      h = (h ^ bits) * 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

// Maps each vertex to its representative: first exact positions, then within `tolerance`
// (a grid of cells of that size; neighbours are searched in the 27 cells around).
std::vector<std::int32_t> weld_map(const TriangleMesh& mesh, double tolerance, MeshCleanReport& report) {
  const std::int64_t n = mesh.vertex_count();
  std::vector<std::int32_t> map(n);
  std::unordered_map<std::array<double, 3>, std::int32_t, ArrayHash> exact;
  exact.reserve(n);
  std::vector<std::int32_t> unique;  // representatives of exact positions
  for (std::int64_t i = 0; i < n; ++i) {
    std::array<double, 3> p = {mesh.vertices[3 * i] + 0.0, mesh.vertices[3 * i + 1] + 0.0,
                               mesh.vertices[3 * i + 2] + 0.0};  // + 0.0: -0 is +0
    auto [it, inserted] = exact.try_emplace(p, static_cast<std::int32_t>(i));
    map[i] = it->second;
    if (inserted) unique.push_back(static_cast<std::int32_t>(i));
  }
  report.welded_exact = n - static_cast<std::int64_t>(unique.size());
  if (!(tolerance > 0)) return map;

  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::int32_t>, ArrayHash> cells;
  cells.reserve(unique.size());
  std::vector<std::int32_t> near(n, -1);
  const double t2 = tolerance * tolerance;
  for (const std::int32_t i : unique) {
    const V3 p = vertex_at(mesh, i);
    const std::array<std::int64_t, 3> cell = {static_cast<std::int64_t>(std::floor(p.x / tolerance)),
                                              static_cast<std::int64_t>(std::floor(p.y / tolerance)),
                                              static_cast<std::int64_t>(std::floor(p.z / tolerance))};
    std::int32_t found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = cells.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == cells.end()) continue;
          for (const std::int32_t j : it->second) {
            const V3 d = vertex_at(mesh, j) - p;
            if (dot(d, d) <= t2) {
              found = j;
              break;
            }
          }
        }
    if (found >= 0) {
      near[i] = found;
      ++report.welded_near;
    } else {
      cells[cell].push_back(i);
    }
  }
  for (std::int64_t i = 0; i < n; ++i) {
    if (near[map[i]] >= 0) map[i] = near[map[i]];
  }
  return map;
}

// Triangles with a point inside the closed triangle set `tris` (ray parity along a
// direction unlikely to meet edges exactly).
bool inside_by_parity(const TriangleMesh& mesh, const std::vector<std::int64_t>& tris, const V3& p) {
  const V3 dir{1.0, 0.3712, 0.1789};
  int crossings = 0;
  for (const std::int64_t t : tris) {
    const V3 a = vertex_at(mesh, mesh.triangles[3 * t]), b = vertex_at(mesh, mesh.triangles[3 * t + 1]),
             c = vertex_at(mesh, mesh.triangles[3 * t + 2]);
    // Moeller-Trumbore.
    const V3 e1 = b - a, e2 = c - a, h = cross(dir, e2);
    const double det = dot(e1, h);
    if (std::abs(det) < 1e-300) continue;
    const V3 s = p - a;
    const double u = dot(s, h) / det;
    if (u < 0 || u > 1) continue;
    const V3 q = cross(s, e1);
    const double v = dot(dir, q) / det;
    if (v < 0 || u + v > 1) continue;
    if (dot(e2, q) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

}  // namespace

MeshCleanReport clean_mesh(TriangleMesh& mesh, double relative_tolerance) {
  MeshCleanReport report;
  report.tolerance = relative_tolerance > 0 ? relative_tolerance * bounding_diagonal(mesh) : 0;
  const std::vector<std::int32_t> map = weld_map(mesh, report.tolerance, report);

  // Triangles on the welded vertices, without repeated corners or repeated triangles.
  std::vector<std::int32_t> triangles;
  triangles.reserve(mesh.triangles.size());
  std::unordered_set<std::array<std::int32_t, 3>, ArrayHash> seen;
  seen.reserve(mesh.triangles.size() / 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
    std::array<std::int32_t, 3> c = {map[mesh.triangles[t]], map[mesh.triangles[t + 1]], map[mesh.triangles[t + 2]]};
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) {
      ++report.degenerate;
      continue;
    }
    std::array<std::int32_t, 3> key = c;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      ++report.duplicates;
      continue;
    }
    triangles.insert(triangles.end(), c.begin(), c.end());
  }

  // Only the vertices in use, in the file's order.
  std::vector<std::int32_t> renumber(mesh.vertex_count(), -1);
  for (const std::int32_t i : triangles) renumber[i] = 0;
  std::vector<double> vertices;
  for (std::int64_t i = 0; i < mesh.vertex_count(); ++i) {
    if (renumber[i] < 0) continue;
    renumber[i] = static_cast<std::int32_t>(vertices.size() / 3);
    vertices.insert(vertices.end(), mesh.vertices.begin() + 3 * i, mesh.vertices.begin() + 3 * i + 3);
  }
  for (std::int32_t& i : triangles) i = renumber[i];
  mesh.vertices = std::move(vertices);
  mesh.triangles = std::move(triangles);

  // Edge uses (triangle t's edge k, from corner k to k + 1, is use 3 t + k), sorted by
  // undirected edge: flat arrays, a fraction of the memory of a hash map of lists.
  const std::int64_t T = mesh.triangle_count();
  std::vector<std::pair<std::uint64_t, std::int64_t>> uses(3 * T);
  for (std::int64_t t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k)
      uses[3 * t + k] = {edge_key(mesh.triangles[3 * t + k], mesh.triangles[3 * t + (k + 1) % 3]), 3 * t + k};
  std::sort(uses.begin(), uses.end());
  std::vector<std::int64_t> group_of(3 * T);  // use -> first sorted position of its edge
  for (std::int64_t i = 0, begin = 0; i < 3 * T; ++i) {
    if (i > 0 && uses[i].first != uses[i - 1].first) begin = i;
    group_of[uses[i].second] = begin;
  }
  for (std::int64_t i = 0; i < 3 * T;) {
    std::int64_t j = i;
    while (j < 3 * T && uses[j].first == uses[i].first) ++j;
    if (j - i == 1) ++report.open_edges;
    if (j - i >= 3) ++report.nonmanifold_edges;
    i = j;
  }

  // Components by breadth-first search; manifold edges carry the winding across.
  std::vector<std::int64_t> component(T, -1);
  std::vector<char> flip(T, 0);
  std::vector<std::vector<std::int64_t>> members;
  for (std::int64_t seed = 0; seed < T; ++seed) {
    if (component[seed] >= 0) continue;
    const std::int64_t id = static_cast<std::int64_t>(members.size());
    members.emplace_back();
    std::vector<std::int64_t> queue = {seed};
    component[seed] = id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::int64_t t = queue[head];
      members[id].push_back(t);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t a = mesh.triangles[3 * t + k];
        const std::int64_t begin = group_of[3 * t + k];
        std::int64_t end = begin;
        while (end < 3 * T && uses[end].first == uses[begin].first) ++end;
        for (std::int64_t g = begin; g < end; ++g) {
          const std::int64_t use = uses[g].second, u = use / 3;
          if (u == t || component[u] >= 0) continue;
          component[u] = id;
          if (end - begin == 2) {
            // Same direction along the shared edge means opposite windings.
            const bool same = mesh.triangles[use] == a;
            flip[u] = static_cast<char>(flip[t] ^ (same ? 1 : 0));
          } else {
            flip[u] = flip[t];
          }
          queue.push_back(u);
        }
      }
    }
  }
  report.components = static_cast<std::int64_t>(members.size());

  // Each component: the winding its majority had, then the sign its nesting asks for.
  const auto apply = [&](std::int64_t t) {
    if (flip[t]) std::swap(mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]);
  };
  for (const auto& tris : members) {
    std::int64_t flips = 0;
    for (const std::int64_t t : tris) flips += flip[t];
    report.flipped += std::min<std::int64_t>(flips, static_cast<std::int64_t>(tris.size()) - flips);
    for (const std::int64_t t : tris) apply(t);
  }
  const bool nest = members.size() <= 64;
  for (std::size_t c = 0; c < members.size(); ++c) {
    // Volume about the component's first vertex, so an open piece's sign does not
    // depend on where the origin is.
    const V3 origin = vertex_at(mesh, mesh.triangles[3 * members[c][0]]);
    double volume = 0;
    for (const std::int64_t t : members[c]) {
      const V3 a = vertex_at(mesh, mesh.triangles[3 * t]) - origin, b = vertex_at(mesh, mesh.triangles[3 * t + 1]) - origin,
               d = vertex_at(mesh, mesh.triangles[3 * t + 2]) - origin;
      volume += dot(a, cross(b, d));
    }
    int depth = 0;
    if (nest) {
      const V3 probe = origin;
      for (std::size_t o = 0; o < members.size(); ++o)
        if (o != c && inside_by_parity(mesh, members[o], probe)) ++depth;
    }
    const bool want_positive = depth % 2 == 0;
    if ((volume > 0) != want_positive && volume != 0) {
      for (const std::int64_t t : members[c]) std::swap(mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]);
    }
  }
  return report;
}

std::int64_t fill_holes(TriangleMesh& mesh, double* max_patch_distance) {
  if (max_patch_distance) *max_patch_distance = 0;
  // Directed edges; a boundary half-edge a -> b has no b -> a.
  std::unordered_set<std::uint64_t> directed;
  const auto key = [](std::int32_t a, std::int32_t b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  };
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) directed.insert(key(mesh.triangles[t + k], mesh.triangles[t + (k + 1) % 3]));
  std::unordered_map<std::int32_t, std::vector<std::int32_t>> next;  // a -> b along the boundary
  for (const std::uint64_t e : directed) {
    const auto a = static_cast<std::int32_t>(e >> 32), b = static_cast<std::int32_t>(e & 0xffffffffu);
    if (!directed.count(key(b, a))) next[a].push_back(b);
  }
  // Walk the boundary half-edges; where the walk meets a vertex already on its path (holes
  // that touch at a vertex), the part since then is one simple loop: cut it off, go on.
  std::vector<std::int32_t> starts;
  for (auto& [a, bs] : next) {
    starts.push_back(a);
    std::sort(bs.begin(), bs.end());
  }
  std::sort(starts.begin(), starts.end());  // deterministic order
  std::vector<std::vector<std::int32_t>> loops;
  for (const std::int32_t start : starts) {
    while (!next[start].empty()) {
      std::vector<std::int32_t> path = {start};
      std::unordered_map<std::int32_t, std::size_t> position = {{start, 0}};
      std::int32_t at = start;
      for (;;) {
        std::vector<std::int32_t>& out = next[at];
        if (out.empty()) break;  // an unbalanced boundary (non-manifold): left open
        const std::int32_t b = out.back();
        out.pop_back();
        const auto seen = position.find(b);
        if (seen == position.end()) {
          position[b] = path.size();
          path.push_back(b);
          at = b;
          continue;
        }
        const std::size_t i = seen->second;
        loops.emplace_back(path.begin() + static_cast<std::ptrdiff_t>(i), path.end());
        for (std::size_t k = i + 1; k < path.size(); ++k) position.erase(path[k]);
        path.resize(i + 1);
        at = b;
        if (i == 0) break;  // back at the start with nothing left on the path
      }
    }
  }
  std::int64_t filled = 0;
  for (const std::vector<std::int32_t>& loop : loops) {
    if (loop.size() < 3) continue;
    // The patch runs against the boundary's direction.
    if (loop.size() == 3) {
      mesh.triangles.insert(mesh.triangles.end(), {loop[0], loop[2], loop[1]});
    } else {
      V3 centre{0, 0, 0};
      for (const std::int32_t v : loop) centre = centre + vertex_at(mesh, v);
      centre = (1.0 / static_cast<double>(loop.size())) * centre;
      const auto c = static_cast<std::int32_t>(mesh.vertex_count());
      mesh.vertices.insert(mesh.vertices.end(), {centre.x, centre.y, centre.z});
      double farthest = 0;
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const std::int32_t a = loop[k], b = loop[(k + 1) % loop.size()];
        mesh.triangles.insert(mesh.triangles.end(), {b, a, c});
        // Distance from the centre to the segment a b bounds the triangle's distance to the input.
        const V3 pa = vertex_at(mesh, a), ab = vertex_at(mesh, b) - pa;
        const double s = std::clamp(dot(centre - pa, ab) / std::max(dot(ab, ab), 1e-300), 0.0, 1.0);
        farthest = std::max(farthest, norm(centre - (pa + s * ab)));
      }
      if (max_patch_distance) *max_patch_distance = std::max(*max_patch_distance, farthest);
    }
    ++filled;
  }
  return filled;
}

std::string describe(const MeshCleanReport& r) {
  std::string text;
  const auto add = [&](std::int64_t n, const std::string& what) {
    if (n == 0) return;
    if (!text.empty()) text += ", ";
    text += std::to_string(n) + " " + what;
  };
  add(r.welded_exact, "vertices welded at equal positions");
  char tolerance[32];
  std::snprintf(tolerance, sizeof(tolerance), "%.3g", r.tolerance);
  add(r.welded_near, std::string("vertices welded within ") + tolerance);
  add(r.degenerate, "degenerate triangles dropped");
  add(r.duplicates, "duplicate triangles dropped");
  add(r.flipped, "triangles re-wound to agree with their neighbours");
  return text;
}

}  // namespace dexwrench
