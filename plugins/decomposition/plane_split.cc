// Recursive plane cuts (plane_split.h), in the spirit of V-HACD's hierarchical
// splitting, on a point representation of the solid:
//  - the solid is its surface points (the vertices and area-uniform samples) plus, for
//    every cut, the points of the cut's cap (a grid on the plane, kept where the signed
//    distance says the solid is); a piece is the convex hull of its points (Qhull), so
//    a piece never reaches outside the solid's hull and pieces meet at their caps;
//  - a piece's concavity is the largest distance from its hull's surface to the mesh,
//    sampled on the hull's triangles against a signed-distance grid;
//  - the most concave piece is cut by the plane, among cuts_per_axis positions along x,
//    y, z and the piece's principal axes, that makes the two hulls' volumes smallest
//    (their solid volume is fixed, so this is the least hull excess); with the `search`
//    key, near the target, the best of several such cuts by the pieces that greedy cuts
//    then make of its sides;
//  - until every piece is within the target or max_pieces is reached.
// The concavity returned is measured again exactly (BVH distances) on the final pieces.
#include "plane_split.h"

#include <libqhull_r/qhull_ra.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/registry.h"

namespace dexwrench::decomposition {
namespace {

using V3 = Vec3<double>;

// Points per piece when candidate cuts are compared.
constexpr std::size_t kScoringPoints = 3000;
// Mesh vertices kept among a piece's points at most (heavy meshes are thinned evenly).
constexpr std::int64_t kMaxVertices = 100000;
// A best plane that shrinks the hull by less than this fraction gives way to the bisector.
constexpr double kMinGain = 0.03;
// The split phase may make this many times max_pieces (at most kMaxSplitPieces); merging
// then brings the count back.
constexpr int kSplitFactor = 3;
constexpr int kMaxSplitPieces = 256;
// The search (the `search` key) applies to pieces up to this many times the target, and
// looks this many greedy levels ahead.
constexpr double kSearchFactor = 8;
constexpr int kSearchDepth = 8;

struct Plane {
  V3 normal;      // unit
  double offset;  // points x with normal . x <= offset are on the kept side
};

// A convex hull: vertices and outward triangles, and its volume.
struct Hull {
  std::vector<V3> vertices;
  std::vector<std::array<int, 3>> triangles;
  double volume = 0;
  bool ok = false;
};

// Qhull's hull of the points (triangulated facets). ok = false for flat or too few points.
Hull qhull_hull(const std::vector<V3>& points, bool with_facets) {
  Hull hull;
  if (points.size() < 4) return hull;
  std::vector<double> coordinates(3 * points.size());
  for (std::size_t i = 0; i < points.size(); ++i) store3(&coordinates[3 * i], points[i]);
  FILE* log = std::fopen("/dev/null", "w");
  qhT storage;
  qhT* qh = &storage;
  qh_zero(qh, log);
  char options[] = "qhull Qt";
  const int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, options,
                                nullptr, log);
  if (code == 0) {
    qh_getarea(qh, qh->facet_list);
    hull.volume = qh->totvol;
    hull.ok = hull.volume > 0;
    if (with_facets && hull.ok) {
      std::vector<int> index(points.size(), -1);
      facetT* facet;
      vertexT *vertex, **vertexp;
      FORALLfacets {
        std::array<int, 3> tri{};
        int k = 0;
        FOREACHvertex_(facet->vertices) {
          if (k == 3) break;
          const int id = qh_pointid(qh, vertex->point);
          if (index[id] < 0) {
            index[id] = static_cast<int>(hull.vertices.size());
            hull.vertices.push_back(points[id]);
          }
          tri[k++] = index[id];
        }
        if (k != 3) continue;
        const V3 a = hull.vertices[tri[0]], b = hull.vertices[tri[1]], c = hull.vertices[tri[2]];
        const V3 n{facet->normal[0], facet->normal[1], facet->normal[2]};
        if (dot(cross(b - a, c - a), n) < 0) std::swap(tri[1], tri[2]);
        hull.triangles.push_back(tri);
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(log);
  return hull;
}

// Largest exact distance (> 0: outside the mesh) over the hull's surface, to within 2/3 of
// `spacing`, by branch and bound: the hull's triangles are cut (longest edge first) into
// leaves about 8 spacings wide; a leaf's centroid distance d bounds every point of the leaf
// by d + 2/3 of its longest edge (the distance is 1-Lipschitz; no point of a triangle is
// farther from its centroid), so only leaves that could beat the best value so far (or
// `stop`) are cut further, down to `spacing`. Most of a hull lies on or in the solid and
// is settled at the first level. With a finite `stop`, the search ends as soon as a value
// above it is found (the result is then only a lower bound above `stop`: enough to refuse
// a merge).
double hull_concavity(const Hull& hull, const ObjectGeometry& geometry, double spacing,
                      double stop = std::numeric_limits<double>::infinity()) {
  using Leaf = std::array<V3, 3>;
  const auto longest = [](const Leaf& c) {
    return std::max({norm(c[1] - c[0]), norm(c[2] - c[1]), norm(c[0] - c[2])});
  };
  const auto halve = [](const Leaf& c, std::vector<Leaf>& out) {
    const double e[3] = {norm(c[1] - c[0]), norm(c[2] - c[1]), norm(c[0] - c[2])};
    const int k = static_cast<int>(std::max_element(e, e + 3) - e);
    // Edge k runs from corner k to corner k + 1; the opposite corner is k + 2.
    const V3 a = c[k], b = c[(k + 1) % 3], o = c[(k + 2) % 3], m = 0.5 * (a + b);
    out.push_back({a, m, o});
    out.push_back({m, b, o});
  };
  const double coarse = 8 * spacing;
  std::vector<Leaf> frontier, stack;
  for (const auto& t : hull.triangles) {
    stack.push_back({hull.vertices[t[0]], hull.vertices[t[1]], hull.vertices[t[2]]});
    while (!stack.empty()) {
      const Leaf c = stack.back();
      stack.pop_back();
      if (longest(c) <= coarse) frontier.push_back(c);
      else halve(c, stack);
    }
  }
  double best = 0;
  std::vector<double> x;
  std::vector<SurfacePoint> hits;
  std::vector<Leaf> next;
  while (!frontier.empty()) {
    x.resize(3 * frontier.size()), hits.resize(frontier.size());
    for (std::size_t i = 0; i < frontier.size(); ++i)
      store3(&x[3 * i], (1.0 / 3.0) * (frontier[i][0] + frontier[i][1] + frontier[i][2]));
    geometry.query(x.data(), static_cast<std::int64_t>(frontier.size()), hits.data(), false);
    for (const SurfacePoint& h : hits) best = std::max(best, h.distance);
    if (best > stop) return best;
    const double bar = std::min(best + (2.0 / 3.0) * spacing, stop);
    next.clear();
    for (std::size_t i = 0; i < frontier.size(); ++i) {
      const double e = longest(frontier[i]);
      if (e > spacing && hits[i].distance + (2.0 / 3.0) * e > bar) halve(frontier[i], next);
    }
    std::swap(frontier, next);
  }
  return best;
}

// The plane halfway between the two centres of a 2-means clustering of the points, started
// from the extremes along their principal axis. False for fewer than 8 points.
bool two_means_plane(const std::vector<V3>& points, Plane& plane) {
  if (points.size() < 8) return false;
  V3 mean{0, 0, 0};
  for (const V3& p : points) mean = mean + p;
  mean = (1.0 / static_cast<double>(points.size())) * mean;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const V3& p : points) {
    const Eigen::Vector3d d(p.x - mean.x, p.y - mean.y, p.z - mean.z);
    cov += d * d.transpose();
  }
  const Eigen::Vector3d major = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
  const V3 axis{major.x(), major.y(), major.z()};
  V3 a = points[0], b = points[0];
  for (const V3& p : points) {
    if (dot(p, axis) < dot(a, axis)) a = p;
    if (dot(p, axis) > dot(b, axis)) b = p;
  }
  for (int iteration = 0; iteration < 12; ++iteration) {
    V3 sa{0, 0, 0}, sb{0, 0, 0};
    double na = 0, nb = 0;
    for (const V3& p : points) {
      if (dot(p - a, p - a) <= dot(p - b, p - b)) sa = sa + p, na += 1;
      else sb = sb + p, nb += 1;
    }
    if (na == 0 || nb == 0) return false;
    a = (1.0 / na) * sa, b = (1.0 / nb) * sb;
  }
  const V3 d = b - a;
  if (!(norm(d) > 0)) return false;
  plane.normal = (1.0 / norm(d)) * d;
  plane.offset = dot(plane.normal, 0.5 * (a + b));
  return true;
}

struct Piece {
  std::vector<V3> points;  // surface samples and cap points inside the piece's region
  std::vector<Plane> planes;
  Hull hull;
  double concavity = 0;
  bool stuck = false;  // no cut splits it into two pieces with volume
};

class Splitter {
 public:
  Splitter(const TriangleMesh& mesh, const ObjectGeometry& geometry, const PlaneSplitOptions& options)
      : mesh_(mesh), geometry_(geometry), options_(options) {
    V3 low = load3(&mesh.vertices[0]), high = low;
    for (std::int64_t v = 0; v < mesh.vertex_count(); ++v) {
      const V3 p = load3(&mesh.vertices[3 * v]);
      low = {std::min(low.x, p.x), std::min(low.y, p.y), std::min(low.z, p.z)};
      high = {std::max(high.x, p.x), std::max(high.y, p.y), std::max(high.z, p.z)};
    }
    diagonal_ = norm(high - low);
    spacing_ = std::max({high.x - low.x, high.y - low.y, high.z - low.z}) / options.resolution;
    target_ = options.concavity * diagonal_;
    Piece root;
    // Heavy meshes: every k-th vertex (their spacing, far below the target, is what a piece
    // may fall short of the surface by); the surface samples cover the rest.
    const std::int64_t stride = std::max<std::int64_t>(1, (mesh.vertex_count() + kMaxVertices - 1) / kMaxVertices);
    for (std::int64_t v = 0; v < mesh.vertex_count(); v += stride) root.points.push_back(load3(&mesh.vertices[3 * v]));
    const SurfaceSamples samples = sample_surface(mesh, options.surface_samples, 1);
    for (std::size_t i = 0; i < samples.points.size(); i += 3) root.points.push_back(load3(&samples.points[i]));
    finish(root);
    pieces_.push_back(std::move(root));
  }

  std::vector<Piece> run() {
    // Split past max_pieces (greedy cuts through whole pieces over-split curved walls), then
    // merge neighbours whose joint hull stays within the target, as V-HACD does.
    const int split_limit = std::min(kSplitFactor * options_.max_pieces, kMaxSplitPieces);
    while (static_cast<int>(pieces_.size()) < std::max(split_limit, options_.max_pieces)) {
      std::size_t worst = pieces_.size();
      for (std::size_t i = 0; i < pieces_.size(); ++i)
        if (!pieces_[i].stuck && (worst == pieces_.size() || pieces_[i].concavity > pieces_[worst].concavity)) worst = i;
      if (worst == pieces_.size() || pieces_[worst].concavity <= target_) break;
      Piece left, right;
      if (!split(pieces_[worst], left, right)) {
        pieces_[worst].stuck = true;  // cannot be cut: kept as it is
        continue;
      }
      pieces_[worst] = std::move(left);
      pieces_.push_back(std::move(right));
    }
    merge();
    return std::move(pieces_);
  }

  double diagonal() const { return diagonal_; }
  double target() const { return target_; }
  // Concavity resolved to leaves this wide: the value found misses the true maximum by at
  // most 2/3 of it (the distance is 1-Lipschitz), a tenth of the target, so a piece within
  // the default 1.8 % is within 2 % of the diagonal.
  double sample_spacing() const { return 0.15 * target_; }

 private:
  // Grid signed distance of many points (parallel inside the plugin).
  std::vector<double> grid_distance(const std::vector<V3>& points) const {
    std::vector<double> x(3 * points.size()), d(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) store3(&x[3 * i], points[i]);
    if (!points.empty()) geometry_.signed_distance(x.data(), static_cast<std::int64_t>(points.size()), d.data(), nullptr);
    return d;
  }

  // The piece's hull and its concavity, from exact distances (the grid's interpolation
  // error is of the order of the target itself).
  void finish(Piece& piece) const {
    piece.hull = qhull_hull(piece.points, true);
    if (!piece.hull.ok) {
      piece.concavity = -1;
      return;
    }
    piece.concavity = hull_concavity(piece.hull, geometry_, sample_spacing());
  }

  // Cap points of plane `cut` inside the solid and inside `region`: a grid at the
  // spacing of the distance grid over the points' extent.
  std::vector<V3> cap_points(const std::vector<V3>& points, const std::vector<Plane>& region, const Plane& cut,
                             bool exact) const {
    // Two directions in the plane.
    const V3 n = cut.normal;
    const V3 helper = std::abs(n.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
    V3 u = cross(n, helper);
    u = (1.0 / norm(u)) * u;
    const V3 w = cross(n, u);
    double ulo = std::numeric_limits<double>::infinity(), uhi = -ulo, wlo = ulo, whi = -ulo;
    for (const V3& p : points) {
      ulo = std::min(ulo, dot(p, u)), uhi = std::max(uhi, dot(p, u));
      wlo = std::min(wlo, dot(p, w)), whi = std::max(whi, dot(p, w));
    }
    const V3 origin = cut.offset * n;
    std::vector<V3> candidates;
    const double h = spacing_;
    for (double a = ulo + 0.5 * h; a < uhi; a += h)
      for (double b = wlo + 0.5 * h; b < whi; b += h) {
        const V3 p = origin + a * u + b * w;
        bool in = true;
        for (const Plane& r : region) in = in && dot(r.normal, p) <= r.offset;
        if (in) candidates.push_back(p);
      }
    std::vector<double> d;
    if (exact) {
      std::vector<double> x(3 * candidates.size());
      for (std::size_t i = 0; i < candidates.size(); ++i) store3(&x[3 * i], candidates[i]);
      std::vector<SurfacePoint> hits(candidates.size());
      if (!candidates.empty())
        geometry_.query(x.data(), static_cast<std::int64_t>(candidates.size()), hits.data(), false);
      d.resize(candidates.size());
      for (std::size_t i = 0; i < candidates.size(); ++i) d[i] = hits[i].distance;
    } else {
      d = grid_distance(candidates);
    }
    std::vector<V3> out;
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (d[i] < 0) out.push_back(candidates[i]);
    return out;
  }

  // Where the mesh's edges cross the cut inside `region`: the rim of the cap on the surface,
  // given to both sides so that they meet there without a notch (cap points stop a grid
  // cell short of the surface).
  std::vector<V3> seam_points(const std::vector<Plane>& region, const Plane& cut) const {
    std::vector<V3> out;
    const std::vector<std::int32_t>& tri = mesh_.triangles;
    for (std::size_t t = 0; t < tri.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        const std::int32_t i = tri[t + k], j = tri[t + (k + 1) % 3];
        if (i > j) continue;  // each edge of a closed mesh once
        const V3 a = load3(&mesh_.vertices[3 * i]), b = load3(&mesh_.vertices[3 * j]);
        const double da = dot(cut.normal, a) - cut.offset, db = dot(cut.normal, b) - cut.offset;
        if ((da < 0) == (db < 0) || da == db) continue;
        const V3 p = a + (da / (da - db)) * (b - a);
        bool in = true;
        for (const Plane& r : region) in = in && dot(r.normal, p) <= r.offset;
        if (in) out.push_back(p);
      }
    return out;
  }

  // Splits `piece` by the plane (normal, offset); the left side keeps normal . x <= offset.
  void partition(const Piece& piece, const Plane& cut, const std::vector<V3>& cap, Piece& left, Piece& right) const {
    left.points.clear(), right.points.clear();
    for (const V3& p : piece.points) (dot(cut.normal, p) <= cut.offset ? left : right).points.push_back(p);
    left.points.insert(left.points.end(), cap.begin(), cap.end());
    right.points.insert(right.points.end(), cap.begin(), cap.end());
    left.planes = piece.planes;
    left.planes.push_back(cut);
    right.planes = piece.planes;
    right.planes.push_back({-1.0 * cut.normal, -cut.offset});
  }

  // Candidate directions: the axes and the principal axes of the piece's points.
  std::vector<V3> directions(const Piece& piece) const {
    std::vector<V3> out = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    V3 mean{0, 0, 0};
    for (const V3& p : piece.points) mean = mean + p;
    mean = (1.0 / static_cast<double>(piece.points.size())) * mean;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const V3& p : piece.points) {
      const Eigen::Vector3d d(p.x - mean.x, p.y - mean.y, p.z - mean.z);
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = eigen.eigenvectors().col(k);
      const V3 v{e.x(), e.y(), e.z()};
      bool is_new = true;
      for (const V3& o : out) is_new = is_new && std::abs(dot(o, v)) < 0.985;  // 10 degrees apart
      if (is_new) out.push_back(v);
    }
    return out;
  }

  // A candidate merge: pieces a < b and the concavity of their joint hull (exact when
  // `exact`; else a lower bound above the target, from an early stop).
  struct Pair {
    std::size_t a, b;
    double concavity;
    bool exact;
  };

  // Bounding boxes of hulls that touch overlap once grown by a grid cell (caps of a cut
  // are at most a cell apart): the neighbours worth trying.
  bool neighbours(const Piece& a, const Piece& b) const {
    const double grow = 1.5 * spacing_;
    for (int k = 0; k < 3; ++k) {
      double alo = std::numeric_limits<double>::infinity(), ahi = -alo, blo = alo, bhi = -alo;
      const auto coordinate = [k](const V3& v) { return k == 0 ? v.x : k == 1 ? v.y : v.z; };
      for (const V3& v : a.hull.vertices) alo = std::min(alo, coordinate(v)), ahi = std::max(ahi, coordinate(v));
      for (const V3& v : b.hull.vertices) blo = std::min(blo, coordinate(v)), bhi = std::max(bhi, coordinate(v));
      if (alo > bhi + grow || blo > ahi + grow) return false;
    }
    return true;
  }

  // The joint hull of two pieces (the hull of their hulls' vertices).
  Hull joint_hull(const Piece& a, const Piece& b) const {
    std::vector<V3> points = a.hull.vertices;
    points.insert(points.end(), b.hull.vertices.begin(), b.hull.vertices.end());
    return qhull_hull(points, true);
  }

  void evaluate(std::vector<Pair>& pairs, double stop) const {
#pragma omp parallel for schedule(dynamic)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(pairs.size()); ++i) {
      Pair& p = pairs[i];
      if (p.exact || p.concavity > stop) continue;
      const Hull hull = joint_hull(pieces_[p.a], pieces_[p.b]);
      const double c = hull.ok ? hull_concavity(hull, geometry_, sample_spacing(), stop)
                               : std::numeric_limits<double>::infinity();
      p.concavity = c;
      p.exact = c <= stop || !std::isfinite(stop);
    }
  }

  // Greedy merging: the pair whose joint hull is least concave first, while it is within
  // the target; then, if there are still more than max_pieces, the least concave pairs
  // whatever their concavity.
  void merge() {
    std::vector<bool> alive(pieces_.size(), true);
    std::vector<Pair> pairs;
    for (std::size_t a = 0; a < pieces_.size(); ++a)
      for (std::size_t b = a + 1; b < pieces_.size(); ++b)
        if (pieces_[a].hull.ok && pieces_[b].hull.ok && neighbours(pieces_[a], pieces_[b]))
          pairs.push_back({a, b, 0, false});
    std::size_t count = 0;
    for (const Piece& p : pieces_) count += p.hull.ok ? 1 : 0;
    evaluate(pairs, target_);
    bool relaxed = false;
    while (count > 1) {
      if (pairs.empty()) {
        // Separate parts far apart (no neighbours left) and still too many pieces: any pair.
        if (static_cast<int>(count) <= options_.max_pieces) break;
        for (std::size_t a = 0; a < pieces_.size(); ++a)
          for (std::size_t b = a + 1; b < pieces_.size(); ++b)
            if (alive[a] && alive[b] && pieces_[a].hull.ok && pieces_[b].hull.ok) pairs.push_back({a, b, 0, false});
        relaxed = true;
        evaluate(pairs, std::numeric_limits<double>::infinity());
        if (pairs.empty()) break;
      }
      auto best = std::min_element(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
        return x.exact != y.exact ? x.exact : x.concavity < y.concavity;
      });
      if (!best->exact || best->concavity > target_) {
        if (static_cast<int>(count) <= options_.max_pieces) break;
        if (!relaxed) {
          relaxed = true;
          evaluate(pairs, std::numeric_limits<double>::infinity());
          continue;
        }
      }
      const std::size_t a = best->a, b = best->b;
      Piece& kept = pieces_[a];
      kept.hull = joint_hull(kept, pieces_[b]);
      kept.concavity = best->concavity;
      kept.points.insert(kept.points.end(), pieces_[b].points.begin(), pieces_[b].points.end());
      kept.planes.clear();  // no longer one region of cuts (not split again)
      pieces_[b] = Piece{};
      alive[b] = false;
      --count;
      std::vector<Pair> kept_pairs;
      for (const Pair& p : pairs)
        if (p.a != a && p.b != a && p.a != b && p.b != b) kept_pairs.push_back(p);
      std::vector<Pair> fresh;
      for (std::size_t k = 0; k < pieces_.size(); ++k)
        if (k != a && alive[k] && pieces_[k].hull.ok && neighbours(kept, pieces_[k]))
          fresh.push_back({std::min(a, k), std::max(a, k), 0, false});
      evaluate(fresh, relaxed ? std::numeric_limits<double>::infinity() : target_);
      kept_pairs.insert(kept_pairs.end(), fresh.begin(), fresh.end());
      pairs = std::move(kept_pairs);
    }
    std::vector<Piece> out;
    for (std::size_t i = 0; i < pieces_.size(); ++i)
      if (alive[i]) out.push_back(std::move(pieces_[i]));
    pieces_ = std::move(out);
  }

  // `search`: may look ahead (options_.search); greedy_pieces cuts without.
  bool split(const Piece& piece, Piece& left, Piece& right, bool search = true) const {
    std::vector<Plane> cuts;
    for (const V3& n : directions(piece)) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const V3& p : piece.points) lo = std::min(lo, dot(n, p)), hi = std::max(hi, dot(n, p));
      if (hi - lo < 2 * spacing_) continue;
      for (int k = 1; k <= options_.cuts_per_axis; ++k)
        cuts.push_back({n, lo + (hi - lo) * k / (options_.cuts_per_axis + 1)});
    }
    // Cuts are compared on an even subsample of the piece's points (the hulls' volumes
    // change little); the chosen cut then uses them all.
    Piece sample;
    sample.planes = piece.planes;
    const std::size_t stride = std::max<std::size_t>(1, piece.points.size() / kScoringPoints);
    for (std::size_t i = 0; i < piece.points.size(); i += stride) sample.points.push_back(piece.points[i]);
    // The bisector of a 2-means clustering: the cut for shapes no single plane improves
    // (a ring, a cup's wall: halving gains no volume, quartering then does).
    Plane bisector{};
    const bool have_bisector = two_means_plane(sample.points, bisector);
    if (have_bisector) cuts.push_back(bisector);
    std::vector<double> score(cuts.size(), std::numeric_limits<double>::infinity());
#pragma omp parallel for schedule(dynamic)
    for (std::int64_t c = 0; c < static_cast<std::int64_t>(cuts.size()); ++c) {
      Piece a, b;
      partition(sample, cuts[c], cap_points(sample.points, piece.planes, cuts[c], false), a, b);
      const Hull ha = qhull_hull(a.points, false), hb = qhull_hull(b.points, false);
      if (ha.ok && hb.ok) score[c] = ha.volume + hb.volume;
    }
    auto best = std::min_element(score.begin(), score.end()) - score.begin();
    if (cuts.empty() || !std::isfinite(score[best])) return false;
    const double parent = qhull_hull(sample.points, false).volume;
    if (have_bisector && std::isfinite(score.back()) && parent - score[best] < kMinGain * parent)
      best = static_cast<std::ptrdiff_t>(cuts.size()) - 1;
    if (!search || options_.search <= 1 || piece.concavity > kSearchFactor * target_) {
      cut_into(piece, cuts[best], left, right);
      return left.hull.ok && right.hull.ok;
    }
    // Search: the `search` cuts of least hull volume (the greedy choice first), each followed
    // by greedy cuts of its two sides down to the target; the cut whose sides end in the
    // fewest pieces wins (ties: the greedy order). One greedy cut at a time halves a piece
    // just above the target into two far within it, which no neighbour can merge with.
    std::vector<std::size_t> order;
    for (std::size_t c = 0; c < cuts.size(); ++c)
      if (std::isfinite(score[c]) && c != static_cast<std::size_t>(best)) order.push_back(c);
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return score[x] < score[y]; });
    order.insert(order.begin(), static_cast<std::size_t>(best));
    if (order.size() > static_cast<std::size_t>(options_.search)) order.resize(options_.search);
    std::vector<Piece> lefts(order.size()), rights(order.size());
    std::vector<int> count(order.size(), std::numeric_limits<int>::max());
#pragma omp parallel for schedule(dynamic)
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(order.size()); ++k) {
      cut_into(piece, cuts[order[k]], lefts[k], rights[k]);
      if (lefts[k].hull.ok && rights[k].hull.ok)
        count[k] = greedy_pieces(lefts[k], kSearchDepth) + greedy_pieces(rights[k], kSearchDepth);
    }
    const auto chosen = std::min_element(count.begin(), count.end()) - count.begin();
    left = std::move(lefts[chosen]);
    right = std::move(rights[chosen]);
    return left.hull.ok && right.hull.ok;
  }

  // Cuts the piece by the plane: exact cap points, and the seam where the plane crosses the surface.
  void cut_into(const Piece& piece, const Plane& cut, Piece& left, Piece& right) const {
    std::vector<V3> cap = cap_points(piece.points, piece.planes, cut, true);
    const std::vector<V3> seam = seam_points(piece.planes, cut);
    cap.insert(cap.end(), seam.begin(), seam.end());
    partition(piece, cut, cap, left, right);
    finish(left);
    finish(right);
  }

  // How many pieces greedy cuts make of `piece` down to the target (at most `depth` levels).
  int greedy_pieces(const Piece& piece, int depth) const {
    if (piece.concavity <= target_ || depth == 0) return 1;
    Piece left, right;
    if (!split(piece, left, right, false)) return 1;
    return greedy_pieces(left, depth - 1) + greedy_pieces(right, depth - 1);
  }

  const TriangleMesh& mesh_;
  const ObjectGeometry& geometry_;
  PlaneSplitOptions options_;
  double diagonal_ = 0, spacing_ = 0, target_ = 0;
  std::vector<Piece> pieces_;
};

// ---- cache ---------------------------------------------------------------------

std::uint64_t fnv1a(std::uint64_t hash, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  return hash;
}

// What the result depends on: the mesh, the options and the algorithm's version.
std::string cache_key(const TriangleMesh& mesh, const PlaneSplitOptions& o) {
  const std::string params = "planes-v5 " + std::to_string(o.concavity) + " " + std::to_string(o.max_pieces) + " " +
                             std::to_string(o.resolution) + " " + std::to_string(o.surface_samples) + " " +
                             std::to_string(o.cuts_per_axis) + (o.search > 1 ? " search " + std::to_string(o.search) : "");
  std::uint64_t h = 1469598103934665603ull;
  h = fnv1a(h, params.data(), params.size());
  h = fnv1a(h, mesh.vertices.data(), mesh.vertices.size() * sizeof(double));
  h = fnv1a(h, mesh.triangles.data(), mesh.triangles.size() * sizeof(std::int32_t));
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(h));
  return text;
}

bool read_cache(const std::string& path, DecompositionResult& result) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    DecompositionResult r;
    r.concavity = j.at("concavity").get<double>();
    r.diagonal = j.at("diagonal").get<double>();
    for (const auto& p : j.at("pieces")) {
      ConvexPiece piece;
      piece.vertices = p.at("vertices").get<std::vector<double>>();
      piece.triangles = p.at("triangles").get<std::vector<std::int32_t>>();
      if (piece.vertices.size() < 12 || piece.vertices.size() % 3 || piece.triangles.size() % 3) return false;
      r.pieces.push_back(std::move(piece));
    }
    if (r.pieces.empty()) return false;
    result = std::move(r);
    return true;
  } catch (const std::exception&) {
    return false;  // a damaged entry is computed again
  }
}

// Written under a temporary name and renamed, so a reader never sees half a file.
void write_cache(const std::string& folder, const std::string& path, const DecompositionResult& result) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) return;  // a cache that cannot be written only costs time
  nlohmann::json pieces = nlohmann::json::array();
  for (const ConvexPiece& p : result.pieces) pieces.push_back({{"vertices", p.vertices}, {"triangles", p.triangles}});
  const nlohmann::json j = {{"concavity", result.concavity}, {"diagonal", result.diagonal}, {"pieces", pieces}};
  const std::string temporary = path + ".tmp" + std::to_string(std::random_device{}());
  {
    std::ofstream out(temporary, std::ios::binary);
    out << j.dump();
    if (!out) {
      std::filesystem::remove(temporary, error);
      return;
    }
  }
  std::filesystem::rename(temporary, path, error);
  if (error) std::filesystem::remove(temporary, error);
}

}  // namespace

std::string default_cache_folder() {
  if (const char* d = std::getenv("DEXWRENCH_CACHE"); d && *d) return std::string(d) + "/decomposition";
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/dexwrench/decomposition";
  if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/dexwrench/decomposition";
  return "";
}

double measure_concavity(const std::vector<ConvexPiece>& pieces, const ObjectGeometry& mesh, double spacing) {
  double worst = 0;
  for (const ConvexPiece& p : pieces) {
    Hull hull;
    for (std::size_t i = 0; i < p.vertices.size(); i += 3) hull.vertices.push_back(load3(&p.vertices[i]));
    for (std::size_t i = 0; i < p.triangles.size(); i += 3)
      hull.triangles.push_back({p.triangles[i], p.triangles[i + 1], p.triangles[i + 2]});
    worst = std::max(worst, hull_concavity(hull, mesh, spacing));
  }
  return worst;
}

std::vector<ConfigKey> PlaneSplit::keys() {
  return {number_key("concavity", 0.018, 1e-4, 1,
                     "target: largest distance from a piece's surface to the mesh, relative to the bounding diagonal"),
          int_key("max_pieces", 32, 1, 1024, "at most this many pieces (the most concave are cut first)"),
          int_key("resolution", 64, 8, 512, "distance-grid cells along the longest side (cap points lie this far apart)"),
          int_key("surface_samples", 20000, 0, 10000000, "surface points besides the mesh's vertices"),
          int_key("cuts_per_axis", 9, 1, 64, "candidate plane positions per direction and cut"),
          int_key("search", 1, 1, 16,
                  "cuts tried per split near the target (1: the greedy cut of least hull volume); each is followed "
                  "by greedy cuts down to the target, and the one ending in the fewest pieces wins"),
          string_key("cache", "auto", {},
                     "cache folder, keyed by a hash of the mesh and these keys; \"auto\": $DEXWRENCH_CACHE/"
                     "decomposition, else $XDG_CACHE_HOME or ~/.cache/dexwrench/decomposition; \"\": none")};
}

PlaneSplit::PlaneSplit(const Config& config, const Registry& registry) {
  options_.concavity = config.number("concavity");
  options_.max_pieces = static_cast<int>(config.integer("max_pieces"));
  options_.resolution = static_cast<int>(config.integer("resolution"));
  options_.surface_samples = static_cast<int>(config.integer("surface_samples"));
  options_.cuts_per_axis = static_cast<int>(config.integer("cuts_per_axis"));
  options_.search = static_cast<int>(config.integer("search"));
  options_.cache = config.string("cache") == "auto" ? default_cache_folder() : config.string("cache");
  // Exact queries from the BVH, the grid (padding: the hulls stay inside the bounds) for speed.
  builder_ = registry.create<GeometryBuilder>(
      nlohmann::json{{"type", "geometry.bvh"}, {"sdf_resolution", options_.resolution}, {"sdf_padding", 0.0}},
      config.where() + " (its geometry.bvh)");
}

PlaneSplit::PlaneSplit(const PlaneSplitOptions& options, std::unique_ptr<GeometryBuilder> builder)
    : options_(options), builder_(std::move(builder)) {}

DecompositionResult PlaneSplit::compute(const TriangleMesh& mesh) const {
  const auto geometry = builder_->build(mesh);
  Splitter splitter(mesh, *geometry, options_);
  const std::vector<Piece> pieces = splitter.run();
  DecompositionResult result;
  result.diagonal = splitter.diagonal();
  for (const Piece& p : pieces) {
    if (!p.hull.ok) continue;
    result.concavity = std::max(result.concavity, p.concavity);
    ConvexPiece piece;
    for (const V3& v : p.hull.vertices) piece.vertices.insert(piece.vertices.end(), {v.x, v.y, v.z});
    for (const auto& t : p.hull.triangles) piece.triangles.insert(piece.triangles.end(), t.begin(), t.end());
    result.pieces.push_back(std::move(piece));
  }
  require(!result.pieces.empty(), mesh.name + ": convex decomposition found no piece with a volume");
  return result;
}

DecompositionResult PlaneSplit::decompose(const TriangleMesh& mesh) const {
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::string path;
  if (!options_.cache.empty()) {
    path = options_.cache + "/" + cache_key(mesh, options_) + ".json";
    DecompositionResult cached;
    if (read_cache(path, cached)) {
      cached.from_cache = true;
      cached.seconds = seconds();
      return cached;
    }
  }
  DecompositionResult result = compute(mesh);
  if (!path.empty()) write_cache(options_.cache, path, result);
  result.seconds = seconds();
  return result;
}

}  // namespace dexwrench::decomposition
