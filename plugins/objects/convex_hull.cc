// A small incremental 3D convex hull (make_convex_hull in procedural_objects.h).
//
// Start from a tetrahedron of four far-apart points, then add the remaining points
// one by one: a point outside the hull sees some faces; those are removed and the
// hole's rim (the horizon) is joined to the point. Visibility uses a distance
// tolerance relative to the point cloud's size, so nearly coplanar points are
// dropped instead of creating slivers, and every kept face has a well-defined normal.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <unordered_set>

#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "procedural_objects.h"

namespace dexwrench::objects {
namespace {

using V3 = Vec3<double>;

struct HullFace {
  std::array<int, 3> v;  // counter-clockwise seen from outside
  V3 normal;             // unit, outward
  double offset;         // normal . p for p on the face
  bool alive = true;
};

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

class HullBuilder {
 public:
  explicit HullBuilder(const std::vector<double>& coordinates) {
    for (std::size_t i = 0; i < coordinates.size(); i += 3) {
      points_.push_back({coordinates[i], coordinates[i + 1], coordinates[i + 2]});
    }
  }

  TriangleMesh build() {
    const int n = static_cast<int>(points_.size());
    require(n >= 4, "make_convex_hull: needs at least 4 points, got " + std::to_string(n));
    set_tolerance();
    const std::array<int, 4> start = initial_tetrahedron();
    for (int i = 0; i < 4; ++i) {
      // Face i leaves out corner i; wind it so that corner lies behind.
      std::array<int, 3> face{};
      for (int k = 0, j = 0; k < 4; ++k) {
        if (k != i) face[j++] = start[k];
      }
      add_face(face[0], face[1], face[2]);
      if (distance(faces_.back(), points_[start[i]]) > 0) {
        faces_.pop_back();
        add_face(face[0], face[2], face[1]);
      }
    }
    for (int p = 0; p < n; ++p) {
      if (std::find(start.begin(), start.end(), p) == start.end()) add_point(p);
    }
    return to_mesh();
  }

 private:
  // Distances below this count as "on the plane".
  void set_tolerance() {
    V3 low = points_[0], high = low;
    for (const V3& p : points_) {
      require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
              "make_convex_hull: non-finite point");
      low = {std::min(low.x, p.x), std::min(low.y, p.y), std::min(low.z, p.z)};
      high = {std::max(high.x, p.x), std::max(high.y, p.y), std::max(high.z, p.z)};
    }
    tolerance_ = 1e-9 * norm(high - low);
  }

  // Four points spanning as much volume as a greedy search finds.
  std::array<int, 4> initial_tetrahedron() const {
    const int n = static_cast<int>(points_.size());
    auto farthest = [&](auto&& measure) {
      int best = 0;
      double best_value = -1;
      for (int i = 0; i < n; ++i) {
        const double value = measure(points_[i]);
        if (value > best_value) best_value = value, best = i;
      }
      return std::pair{best, best_value};
    };
    const int a = farthest([](const V3& p) { return -p.x; }).first;  // smallest x
    const auto [b, ab] = farthest([&](const V3& p) { return norm(p - points_[a]); });
    const V3 axis = points_[b] - points_[a];
    const auto [c, abc] = farthest([&](const V3& p) { return norm(cross(axis, p - points_[a])); });
    const V3 plane_normal = cross(axis, points_[c] - points_[a]);
    const auto [d, abcd] =
        farthest([&](const V3& p) { return std::abs(dot(plane_normal, p - points_[a])); });
    const double span = std::max(ab, 1e-300);
    const bool spans_volume = ab > tolerance_ && abc / span > tolerance_ &&
                              abcd / std::max(norm(plane_normal), 1e-300) > tolerance_;
    require(spans_volume, "make_convex_hull: the points do not span a volume (all coplanar)");
    return {a, b, c, d};
  }

  void add_face(int a, int b, int c) {
    const V3 normal = cross(points_[b] - points_[a], points_[c] - points_[a]);
    const V3 unit = (1.0 / norm(normal)) * normal;
    faces_.push_back({{a, b, c}, unit, dot(unit, points_[a])});
  }

  static double distance(const HullFace& face, const V3& p) {
    return dot(face.normal, p) - face.offset;
  }

  void add_point(int p) {
    // Faces the point sees; none means it is inside (or on) the hull.
    std::unordered_set<std::uint64_t> removed_edges;
    for (HullFace& face : faces_) {
      if (!face.alive || distance(face, points_[p]) <= tolerance_) continue;
      face.alive = false;
      for (int k = 0; k < 3; ++k) removed_edges.insert(edge_key(face.v[k], face.v[(k + 1) % 3]));
    }
    if (removed_edges.empty()) return;

    // The horizon: removed edges whose neighbour stays. Joining them to p keeps the
    // winding, since p lies beyond the removed faces.
    for (const std::uint64_t key : removed_edges) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      if (removed_edges.count(edge_key(b, a)) == 0) add_face(a, b, p);
    }
  }

  // Live faces, with only the vertices they use.
  TriangleMesh to_mesh() const {
    TriangleMesh mesh;
    std::vector<int> new_index(points_.size(), -1);
    for (const HullFace& face : faces_) {
      if (!face.alive) continue;
      for (int v : face.v) {
        if (new_index[v] < 0) {
          new_index[v] = static_cast<int>(mesh.vertex_count());
          mesh.vertices.insert(mesh.vertices.end(), {points_[v].x, points_[v].y, points_[v].z});
        }
        mesh.triangles.push_back(new_index[v]);
      }
    }
    assert(is_watertight(mesh));
    return mesh;
  }

  std::vector<V3> points_;
  std::vector<HullFace> faces_;
  double tolerance_ = 0;
};

}  // namespace

TriangleMesh make_convex_hull(const std::vector<double>& points) {
  require(points.size() % 3 == 0, "make_convex_hull: coordinate count " +
                                      std::to_string(points.size()) + " is not a multiple of 3");
  return HullBuilder(points).build();
}

}  // namespace dexwrench::objects
