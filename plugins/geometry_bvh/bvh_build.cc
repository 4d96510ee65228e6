#include "bvh_build.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dexwrench/error.h"

namespace dexwrench::geometry {
namespace {

constexpr int kBins = 16;
// Below this depth the split is the SAH's; deeper, the median (so the depth stays
// below kBvhMaxDepth whatever the mesh: each median split halves the triangles).
constexpr int kSahDepth = 24;

struct Box {
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
  void grow(const Box& other) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], other.lo[k]);
      hi[k] = std::max(hi[k], other.hi[k]);
    }
  }
  void grow(const double* p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  // Half the surface area (the SAH compares ratios).
  double area() const {
    const double x = hi[0] - lo[0], y = hi[1] - lo[1], z = hi[2] - lo[2];
    return x < 0 ? 0.0 : x * y + y * z + z * x;
  }
};

// The float nearest below (above) a double, so that float bounds contain double ones.
float float_below(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float float_above(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

class Builder {
 public:
  Builder(const double* corners, std::int64_t T) : boxes_(T), centroids_(3 * T) {
    for (std::int64_t t = 0; t < T; ++t) {
      for (int k = 0; k < 3; ++k) boxes_[t].grow(corners + 9 * t + 3 * k);
      for (int k = 0; k < 3; ++k) {
        centroids_[3 * t + k] =
            (corners[9 * t + k] + corners[9 * t + 3 + k] + corners[9 * t + 6 + k]) / 3.0;
      }
    }
    tree_.order.resize(T);
    for (std::int64_t t = 0; t < T; ++t) tree_.order[t] = t;
    tree_.nodes.reserve(static_cast<std::size_t>(2 * (T / 2 + 1)));
    tree_.nodes.emplace_back();
    build(0, 0, T, 0);
  }
  BvhTree take() { return std::move(tree_); }

 private:
  void build(std::int32_t node, std::int64_t begin, std::int64_t end, int depth) {
    tree_.depth = std::max(tree_.depth, depth);
    std::int64_t* order = tree_.order.data();

    // The node's box, rounded outward to float, and its centroids' box.
    Box bounds, centres;
    for (std::int64_t i = begin; i < end; ++i) {
      bounds.grow(boxes_[order[i]]);
      centres.grow(&centroids_[3 * order[i]]);
    }
    BvhNode& out = tree_.nodes[node];
    for (int k = 0; k < 3; ++k) {
      out.lower[k] = float_below(bounds.lo[k]);
      out.upper[k] = float_above(bounds.hi[k]);
    }
    const std::int64_t count = end - begin;
    if (count <= kBvhLeafSize) {
      out.first = static_cast<std::int32_t>(begin);
      out.count = static_cast<std::int32_t>(count);
      return;
    }

    const std::int64_t middle = depth < kSahDepth ? sah_split(begin, end, centres)
                                                  : median_split(begin, end, centres);
    const auto left = static_cast<std::int32_t>(tree_.nodes.size());
    tree_.nodes[node].first = left;
    tree_.nodes[node].count = 0;
    tree_.nodes.emplace_back();
    tree_.nodes.emplace_back();
    build(left, begin, middle, depth + 1);
    build(left + 1, middle, end, depth + 1);
  }

  // Binned SAH over all three axes; the median where all centroids coincide.
  std::int64_t sah_split(std::int64_t begin, std::int64_t end, const Box& centres) {
    std::int64_t* order = tree_.order.data();
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_bin = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double extent = centres.hi[axis] - centres.lo[axis];
      if (!(extent > 0)) continue;
      Box bin_box[kBins];
      std::int64_t bin_count[kBins] = {0};
      for (std::int64_t i = begin; i < end; ++i) {
        const int b = bin_of(centroids_[3 * order[i] + axis], centres.lo[axis], extent);
        bin_box[b].grow(boxes_[order[i]]);
        ++bin_count[b];
      }
      // Areas and counts right of each split (bins >= s), then sweep from the left.
      double right_area[kBins];
      std::int64_t right_count[kBins];
      Box right;
      std::int64_t n = 0;
      for (int b = kBins - 1; b >= 1; --b) {
        right.grow(bin_box[b]);
        n += bin_count[b];
        right_area[b] = right.area();
        right_count[b] = n;
      }
      Box left;
      std::int64_t m = 0;
      for (int s = 1; s < kBins; ++s) {
        left.grow(bin_box[s - 1]);
        m += bin_count[s - 1];
        if (m == 0 || right_count[s] == 0) continue;
        const double cost = left.area() * static_cast<double>(m) +
                            right_area[s] * static_cast<double>(right_count[s]);
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = s;
        }
      }
    }
    if (best_axis < 0) return (begin + end) / 2;  // all centroids at one point: any split

    const double lo = centres.lo[best_axis], extent = centres.hi[best_axis] - lo;
    std::int64_t* middle = std::partition(order + begin, order + end, [&](std::int64_t t) {
      return bin_of(centroids_[3 * t + best_axis], lo, extent) < best_bin;
    });
    return middle - order;
  }

  // Half the triangles on each side along the longest axis of the centroids.
  std::int64_t median_split(std::int64_t begin, std::int64_t end, const Box& centres) {
    int axis = 0;
    for (int k = 1; k < 3; ++k) {
      if (centres.hi[k] - centres.lo[k] > centres.hi[axis] - centres.lo[axis]) axis = k;
    }
    std::int64_t* order = tree_.order.data();
    const std::int64_t middle = (begin + end) / 2;
    std::nth_element(order + begin, order + middle, order + end, [&](std::int64_t a, std::int64_t b) {
      return centroids_[3 * a + axis] < centroids_[3 * b + axis];
    });
    return middle;
  }

  static int bin_of(double c, double lo, double extent) {
    const int b = static_cast<int>(kBins * ((c - lo) / extent));
    return std::clamp(b, 0, kBins - 1);
  }

  std::vector<Box> boxes_;           // [T]
  std::vector<double> centroids_;    // [T][3]
  BvhTree tree_;
};

}  // namespace

BvhTree build_bvh(const double* corners, std::int64_t T) {
  require(T > 0, "geometry.bvh: no triangles");
  require(T < (std::int64_t{1} << 30),
          "geometry.bvh: " + std::to_string(T) + " triangles, more than the 2^30 supported");
  BvhTree tree = Builder(corners, T).take();
  require(tree.depth <= kBvhMaxDepth, "geometry.bvh: tree depth " + std::to_string(tree.depth) +
                                          " exceeds " + std::to_string(kBvhMaxDepth));
  return tree;
}

}  // namespace dexwrench::geometry
