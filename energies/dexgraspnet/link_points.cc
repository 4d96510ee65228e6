#include "link_points.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "dexwrench/config.h"
#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/random.h"

namespace dexwrench::dgn {
namespace {

using V = Vec3<double>;

V unit(V v) { return (1.0 / norm(v)) * v; }

}  // namespace

LinkPoints::LinkPoints(const HandModel& hand, const std::vector<LinkPoint>& points)
    : count_(static_cast<int>(points.size())), tangent_(hand.tangent_size()) {
  HandModel model = hand;
  model.spheres.clear();
  // The radius is unused; check_hand wants it positive.
  for (const LinkPoint& p : points) model.spheres.push_back({p.link, {p.local[0], p.local[1], p.local[2]}, 1e-3});
  kinematics_ = std::make_unique<Kinematics>(std::move(model), "hand points");
}

const std::vector<double>& LinkPoints::forward(const double* q, int batch) {
  kinematics_->forward(q, batch, {}, state_);
  return state_.spheres;
}

void LinkPoints::add_backward(const double* d_points, double* grad) {
  scratch_.resize(static_cast<std::size_t>(state_.batch) * tangent_);
  kinematics_->backward(state_, d_points, nullptr, scratch_.data());
  for (std::size_t i = 0; i < scratch_.size(); ++i) grad[i] += scratch_[i];
}

std::vector<LinkPoint> candidate_points(const HandModel& hand, const nlohmann::json& block, const std::string& where) {
  require(block.is_array() && !block.empty(), where + ": expected an array of {\"link\", \"side\", \"count\"} blocks");
  std::vector<LinkPoint> out;
  for (std::size_t k = 0; k < block.size(); ++k) {
    const std::string at = where + "[" + std::to_string(k) + "]";
    const Config c = Config::parse(block[k],
                                   {required(string_key("link", "", {}, "link name")),
                                    required(numbers_key("side", {}, 3, "direction the points face, link frame")),
                                    int_key("count", 10, 1, 1000, "points on this link")},
                                   at, {});
    const int link = find_link(hand, c.string("link"), at + ".link");
    const auto& s = c.numbers("side");
    V side{s[0], s[1], s[2]};
    require(norm(side) > 1e-9, at + ".side: expected a non-zero direction");
    side = unit(side);
    // The link's spheres, ordered along the chain's longest axis.
    std::vector<const CollisionSphere*> chain;
    for (const CollisionSphere& sphere : hand.spheres)
      if (sphere.link == link) chain.push_back(&sphere);
    require(!chain.empty(), at + ".link: link '" + c.string("link") + "' has no collision spheres to put points on");
    V axis{0, 0, 1};
    double longest = 0;
    for (const auto* a : chain)
      for (const auto* b : chain) {
        const V d = load3(b->center.data()) - load3(a->center.data());
        if (norm(d) > longest) longest = norm(d), axis = unit(d);
      }
    std::sort(chain.begin(), chain.end(), [&](const auto* a, const auto* b) {
      return dot(load3(a->center.data()), axis) < dot(load3(b->center.data()), axis);
    });
    V across = cross(axis, side);
    if (norm(across) < 1e-9) across = cross(V{1, 0, 0}, side);
    across = unit(across);
    const int count = static_cast<int>(c.integer("count"));
    const double lo = dot(load3(chain.front()->center.data()), axis), hi = dot(load3(chain.back()->center.data()), axis);
    for (int i = 0; i < count; ++i) {
      // Centre and radius interpolated along the chain at an even spacing.
      const double t = lo + (hi - lo) * (i + 0.5) / count;
      std::size_t j = 0;
      while (j + 2 < chain.size() && dot(load3(chain[j + 1]->center.data()), axis) < t) ++j;
      const V c0 = load3(chain[j]->center.data());
      const V c1 = load3(chain[std::min(j + 1, chain.size() - 1)]->center.data());
      const double s0 = dot(c0, axis), s1 = dot(c1, axis);
      const double f = s1 > s0 ? std::clamp((t - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
      const V centre = c0 + f * (c1 - c0);
      const double radius = chain[j]->radius + f * (chain[std::min(j + 1, chain.size() - 1)]->radius - chain[j]->radius);
      const double angle = (i % 2 == 0 ? -25.0 : 25.0) * M_PI / 180;
      const V p = centre + radius * (std::cos(angle) * side + std::sin(angle) * across);
      out.push_back({link, {p.x, p.y, p.z}});
    }
  }
  return out;
}

std::vector<LinkPoint> keypoints(const HandModel& hand, const nlohmann::json& block, const std::string& where) {
  require(block.is_object() && !block.empty(), where + ": expected an object {LINK: [[x, y, z], ...], ...}");
  std::vector<LinkPoint> out;
  for (const auto& [name, points] : block.items()) {
    const std::string at = where + "." + name;
    const int link = find_link(hand, name, at);
    require(points.is_array(), at + ": expected an array of [x, y, z] points");
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto& p = points[k];
      require(p.is_array() && p.size() == 3 && p[0].is_number() && p[1].is_number() && p[2].is_number(),
              at + "[" + std::to_string(k) + "]: expected [x, y, z] in metres, got " + p.dump());
      out.push_back({link, {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}});
    }
  }
  return out;
}

std::vector<double> surface_samples(const TriangleMesh& mesh, int count, std::uint64_t seed) {
  const std::int64_t T = mesh.triangle_count();
  require(T > 0, "object '" + mesh.name + "': no triangles to sample surface points from");
  std::vector<double> area_cdf(T);
  double total = 0;
  const auto vertex = [&](std::int64_t t, int k) { return load3(&mesh.vertices[3 * mesh.triangles[3 * t + k]]); };
  for (std::int64_t t = 0; t < T; ++t) {
    total += 0.5 * norm(cross(vertex(t, 1) - vertex(t, 0), vertex(t, 2) - vertex(t, 0)));
    area_cdf[t] = total;
  }
  Rng rng(mix_seed(seed, 0x5u));
  const std::int64_t dense = 100 * static_cast<std::int64_t>(count);
  std::vector<V> cloud(dense);
  for (V& p : cloud) {
    const double r = rng.uniform() * total;
    const std::int64_t t = std::min<std::int64_t>(std::lower_bound(area_cdf.begin(), area_cdf.end(), r) - area_cdf.begin(), T - 1);
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    p = vertex(t, 0) + u * (vertex(t, 1) - vertex(t, 0)) + v * (vertex(t, 2) - vertex(t, 0));
  }
  // Farthest-point sampling from the first sample.
  std::vector<double> flat(3 * dense);
  for (std::int64_t i = 0; i < dense; ++i) flat[3 * i] = cloud[i].x, flat[3 * i + 1] = cloud[i].y, flat[3 * i + 2] = cloud[i].z;
  std::vector<double> out;
  for (const std::int64_t i : farthest_points(flat.data(), dense, count))
    out.insert(out.end(), {cloud[i].x, cloud[i].y, cloud[i].z});
  return out;
}

// Farthest-point sampling, exactly as the plain loop (for each pick, every point's nearest
// squared distance updated, the next pick the first point of the largest) but touching only
// the grid cells a pick can change: a point's nearest distance is at most r, the pick's own
// (the largest of all), so points farther than r from the pick keep theirs. The cells keep
// their largest value (first index among equals) for the next pick's search. About
// N log(count) distance updates instead of N count.
std::vector<std::int64_t> farthest_points(const double* points, std::int64_t N, int count) {
  std::vector<std::int64_t> picks;
  if (N <= 0 || count <= 0) return picks;
  const auto at = [&](std::int64_t i) { return load3(points + 3 * i); };
  // A grid of about 32 points a cell over the points' box, at most 128 cells an axis.
  V lo = at(0), hi = at(0);
  for (std::int64_t i = 1; i < N; ++i) {
    const V p = at(i);
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-12});
  const double cell = extent / std::clamp(std::cbrt(static_cast<double>(N) / 32.0), 1.0, 128.0);
  int dims[3];
  const double span[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}, low[3] = {lo.x, lo.y, lo.z};
  for (int a = 0; a < 3; ++a) dims[a] = std::clamp(static_cast<int>(span[a] / cell) + 1, 1, 128);
  const auto coordinate = [&](double x, int a) {
    return std::clamp(static_cast<int>((x - low[a]) / cell), 0, dims[a] - 1);
  };
  const auto cell_of = [&](std::int64_t i) {
    const V p = at(i);
    return (coordinate(p.z, 2) * dims[1] + coordinate(p.y, 1)) * dims[0] + coordinate(p.x, 0);
  };
  const std::int64_t C = static_cast<std::int64_t>(dims[0]) * dims[1] * dims[2];
  std::vector<std::int64_t> start(C + 1, 0), members(N);  // the points of cell c, in index order
  for (std::int64_t i = 0; i < N; ++i) ++start[cell_of(i) + 1];
  for (std::int64_t c = 0; c < C; ++c) start[c + 1] += start[c];
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t i = 0; i < N; ++i) members[fill[cell_of(i)]++] = i;
  }
  std::vector<std::int64_t> occupied;
  for (std::int64_t c = 0; c < C; ++c)
    if (start[c + 1] > start[c]) occupied.push_back(c);
  // Each cell's box (of its points, not of the cell: tighter) and largest nearest value.
  std::vector<V> box_lo(C), box_hi(C);
  for (const std::int64_t c : occupied) {
    box_lo[c] = box_hi[c] = at(members[start[c]]);
    for (std::int64_t j = start[c]; j < start[c + 1]; ++j) {
      const V p = at(members[j]);
      box_lo[c] = {std::min(box_lo[c].x, p.x), std::min(box_lo[c].y, p.y), std::min(box_lo[c].z, p.z)};
      box_hi[c] = {std::max(box_hi[c].x, p.x), std::max(box_hi[c].y, p.y), std::max(box_hi[c].z, p.z)};
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> nearest(N, inf), best(C, inf);
  std::vector<std::int64_t> best_index(C, 0);
  for (const std::int64_t c : occupied) best_index[c] = members[start[c]];
  std::int64_t pick = 0;
  for (int k = 0; k < count; ++k) {
    picks.push_back(pick);
    const V p = at(pick);
    const double r2 = nearest[pick];  // the largest nearest value: no point's can exceed it
    for (const std::int64_t c : occupied) {
      // A cell whose box is farther than r keeps every value (the margin covers rounding).
      const double dx = std::max({box_lo[c].x - p.x, 0.0, p.x - box_hi[c].x});
      const double dy = std::max({box_lo[c].y - p.y, 0.0, p.y - box_hi[c].y});
      const double dz = std::max({box_lo[c].z - p.z, 0.0, p.z - box_hi[c].z});
      if (dx * dx + dy * dy + dz * dz > r2 * (1 + 1e-9)) continue;
      double top = -1;
      std::int64_t top_index = 0;
      for (std::int64_t j = start[c]; j < start[c + 1]; ++j) {
        const std::int64_t i = members[j];
        const V d = at(i) - p;
        nearest[i] = std::min(nearest[i], dot(d, d));
        if (nearest[i] > top) top = nearest[i], top_index = i;
      }
      best[c] = top, best_index[c] = top_index;
    }
    // The next pick: the largest value, the first point among equals (as the plain loop).
    std::int64_t next = best_index[occupied.front()];
    double value = best[occupied.front()];
    for (const std::int64_t c : occupied)
      if (best[c] > value || (best[c] == value && best_index[c] < next)) value = best[c], next = best_index[c];
    pick = next;
  }
  return picks;
}

}  // namespace dexwrench::dgn
