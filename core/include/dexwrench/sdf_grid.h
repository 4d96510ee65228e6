// A regular grid of signed distances with trilinear interpolation: the fast path for
// the many sphere centres of the penetration energy. The value is the trilinear
// interpolant of exact node values; the gradient is the exact gradient of that
// interpolant (piecewise, continuous inside a cell, it jumps across cell faces).
// Error bound: |sample - exact| <= sqrt(3) h, since the exact distance is 1-Lipschitz
// and the interpolant is a convex combination of node values at most sqrt(3) h away.
// The sample itself is grid_sample() of surface_kernels.h, shared with CUDA paths.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "dexwrench/surface_kernels.h"

namespace dexwrench::geometry {

class SdfGrid {
 public:
  // Covers the box [lower - padding, upper + padding] with cubic cells, `resolution`
  // of them along its longest side, and fills the nodes with `distance` (called from
  // several threads at once).
  SdfGrid(const double* lower, const double* upper, double padding, int resolution,
          const std::function<double(const double* x)>& distance);
  // The same grid, its nodes filled at once by `fill(layout, values)` (values [node_count],
  // z fastest), e.g. on a GPU.
  SdfGrid(const double* lower, const double* upper, double padding, int resolution,
          const std::function<void(const GridView<double>& layout, float* values)>& fill);

  // Interpolated distance at x and, if `gradient` is non-null, its gradient [3].
  // Returns false (writing nothing) when x is outside the grid.
  bool sample(const double* x, double* distance, double* gradient) const;

  double spacing() const { return h_; }
  // Origin, spacing, nodes per axis and the values (valid while this object lives).
  GridView<double> view() const;

  std::int64_t node_count() const { return static_cast<std::int64_t>(values_.size()); }

 private:
  void lay_out(const double* lower, const double* upper, double padding, int resolution);

  double origin_[3];
  double h_ = 0;
  std::int64_t dims_[3];       // nodes per axis (>= 2)
  std::vector<float> values_;  // [dims_[0]][dims_[1]][dims_[2]], z fastest
};

}  // namespace dexwrench::geometry
