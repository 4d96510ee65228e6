#include "self_intersection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "dexwrench/math.h"

namespace dexwrench::objects {
namespace {

using V3 = Vec3<double>;

// Signed distances of the corners of `p` to the plane of `q`, snapped to 0 within eps.
// False when all three lie strictly on one side (no crossing possible).
bool plane_sides(const std::array<V3, 3>& p, const std::array<V3, 3>& q, double eps, std::array<double, 3>& d) {
  V3 n = cross(q[1] - q[0], q[2] - q[0]);
  const double length = norm(n);
  if (!(length > 0)) return false;  // degenerate: nothing to cross
  n = (1.0 / length) * n;
  bool positive = false, negative = false;
  for (int i = 0; i < 3; ++i) {
    d[i] = dot(n, p[i] - q[0]);
    if (std::abs(d[i]) <= eps) d[i] = 0;
    positive = positive || d[i] > 0;
    negative = negative || d[i] < 0;
  }
  return positive && negative;  // touching or coplanar (no strict sides) is not a crossing
}

// The interval along `axis` where triangle p meets the other triangle's plane (corner
// distances d, of both signs).
std::pair<double, double> interval(const std::array<V3, 3>& p, const std::array<double, 3>& d, const V3& axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const double ti = dot(axis, p[i]), tj = dot(axis, p[j]);
    if (d[i] == 0) lo = std::min(lo, ti), hi = std::max(hi, ti);
    if ((d[i] < 0 && d[j] > 0) || (d[i] > 0 && d[j] < 0)) {
      const double t = ti + (tj - ti) * d[i] / (d[i] - d[j]);
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
  }
  return {lo, hi};
}

// Whether the interiors of two triangles cross (the classic two-plane interval test).
bool triangles_cross(const std::array<V3, 3>& a, const std::array<V3, 3>& b, double eps) {
  std::array<double, 3> da{}, db{};
  if (!plane_sides(a, b, eps, da) || !plane_sides(b, a, eps, db)) return false;
  V3 axis = cross(cross(a[1] - a[0], a[2] - a[0]), cross(b[1] - b[0], b[2] - b[0]));
  const double length = norm(axis);
  if (!(length > 0)) return false;
  axis = (1.0 / length) * axis;
  const auto [alo, ahi] = interval(a, da, axis);
  const auto [blo, bhi] = interval(b, db, axis);
  return std::min(ahi, bhi) - std::max(alo, blo) > eps;
}

}  // namespace

std::int64_t count_self_intersections(const TriangleMesh& mesh, std::int64_t limit) {
  const std::int64_t n = mesh.triangle_count();
  if (n < 2) return 0;
  const double eps = 1e-9 * bounding_diagonal(mesh);
  std::vector<std::array<V3, 3>> tri(n);
  std::vector<std::array<double, 6>> box(n);
  double mean_extent = 0;
  V3 low = load3(&mesh.vertices[0]);
  for (std::int64_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) tri[t][k] = load3(&mesh.vertices[3 * mesh.triangles[3 * t + k]]);
    auto& b = box[t];
    b = {tri[t][0].x, tri[t][0].y, tri[t][0].z, tri[t][0].x, tri[t][0].y, tri[t][0].z};
    for (int k = 1; k < 3; ++k) {
      const double c[3] = {tri[t][k].x, tri[t][k].y, tri[t][k].z};
      for (int i = 0; i < 3; ++i) b[i] = std::min(b[i], c[i]), b[3 + i] = std::max(b[3 + i], c[i]);
    }
    mean_extent += std::max({b[3] - b[0], b[4] - b[1], b[5] - b[2]});
    low = {std::min(low.x, b[0]), std::min(low.y, b[1]), std::min(low.z, b[2])};
  }
  // Cells about twice a triangle's size: each triangle falls in a few, each cell holds a few.
  double h = std::max(2 * mean_extent / static_cast<double>(n), 1e-12);
  const double origin[3] = {low.x, low.y, low.z};
  // A few large triangles among small ones (a box's flat side beside a fine handle) would
  // fill many cells: coarser cells until the entries stay within a bound.
  for (;;) {
    double entries = 0;
    for (const auto& b : box)
      entries += (std::floor((b[3] - origin[0]) / h) - std::floor((b[0] - origin[0]) / h) + 1) *
                 (std::floor((b[4] - origin[1]) / h) - std::floor((b[1] - origin[1]) / h) + 1) *
                 (std::floor((b[5] - origin[2]) / h) - std::floor((b[2] - origin[2]) / h) + 1);
    if (entries <= 32.0 * static_cast<double>(n) + 4096) break;
    h *= 2;
  }
  const auto cell = [&](double v, int axis) { return static_cast<std::int64_t>(std::floor((v - origin[axis]) / h)); };
  const auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (static_cast<std::uint64_t>(i) << 42) ^ (static_cast<std::uint64_t>(j) << 21) ^ static_cast<std::uint64_t>(k);
  };
  std::vector<std::pair<std::uint64_t, std::int32_t>> entries;
  for (std::int64_t t = 0; t < n; ++t) {
    const auto& b = box[t];
    for (std::int64_t i = cell(b[0], 0); i <= cell(b[3], 0); ++i)
      for (std::int64_t j = cell(b[1], 1); j <= cell(b[4], 1); ++j)
        for (std::int64_t k = cell(b[2], 2); k <= cell(b[5], 2); ++k)
          entries.push_back({key(i, j, k), static_cast<std::int32_t>(t)});
  }
  std::sort(entries.begin(), entries.end());
  const std::int32_t* corners = mesh.triangles.data();
  const auto share_vertex = [&](std::int64_t s, std::int64_t t) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (corners[3 * s + a] == corners[3 * t + b]) return true;
    return false;
  };
  std::int64_t count = 0;
  for (std::size_t begin = 0; begin < entries.size() && count < limit;) {
    std::size_t end = begin;
    while (end < entries.size() && entries[end].first == entries[begin].first) ++end;
    for (std::size_t x = begin; x < end && count < limit; ++x)
      for (std::size_t y = x + 1; y < end && count < limit; ++y) {
        const std::int32_t s = entries[x].second, t = entries[y].second;
        const auto &p = box[s], &q = box[t];
        bool overlap = true;
        for (int i = 0; i < 3; ++i) overlap = overlap && p[i] <= q[3 + i] + eps && q[i] <= p[3 + i] + eps;
        if (!overlap) continue;
        // Test each pair once: in the cell of the low corner of the two boxes' overlap.
        if (key(cell(std::max(p[0], q[0]), 0), cell(std::max(p[1], q[1]), 1), cell(std::max(p[2], q[2]), 2)) !=
            entries[begin].first)
          continue;
        if (share_vertex(s, t)) continue;
        if (triangles_cross(tri[s], tri[t], eps)) ++count;
      }
    begin = end;
  }
  return count;
}

}  // namespace dexwrench::objects
