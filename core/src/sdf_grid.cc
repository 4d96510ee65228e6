#include "dexwrench/sdf_grid.h"

#include <algorithm>
#include <cmath>

namespace dexwrench::geometry {

void SdfGrid::lay_out(const double* lower, const double* upper, double padding, int resolution) {
  // Cubic cells: the longest padded side gets `resolution` cells.
  double longest = 0;
  for (int k = 0; k < 3; ++k) longest = std::max(longest, upper[k] - lower[k] + 2 * padding);
  h_ = longest / resolution;
  for (int k = 0; k < 3; ++k) {
    origin_[k] = lower[k] - padding;
    const double side = upper[k] - lower[k] + 2 * padding;
    dims_[k] = std::max<std::int64_t>(2, static_cast<std::int64_t>(std::ceil(side / h_ - 1e-9)) + 1);
  }
  values_.resize(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]));
}

SdfGrid::SdfGrid(const double* lower, const double* upper, double padding, int resolution,
                 const std::function<void(const GridView<double>& layout, float* values)>& fill) {
  lay_out(lower, upper, padding, resolution);
  fill(view(), values_.data());
}

SdfGrid::SdfGrid(const double* lower, const double* upper, double padding, int resolution,
                 const std::function<double(const double* x)>& distance) {
  lay_out(lower, upper, padding, resolution);
  // Exact distances at the nodes, in parallel.
  const std::int64_t nyz = dims_[1] * dims_[2];
  const std::int64_t count = static_cast<std::int64_t>(values_.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t index = 0; index < count; ++index) {
    const std::int64_t i = index / nyz, j = (index / dims_[2]) % dims_[1], k = index % dims_[2];
    const double x[3] = {origin_[0] + h_ * i, origin_[1] + h_ * j, origin_[2] + h_ * k};
    values_[index] = static_cast<float>(distance(x));
  }
}

GridView<double> SdfGrid::view() const {
  GridView<double> grid;
  for (int k = 0; k < 3; ++k) {
    grid.origin[k] = origin_[k];
    grid.dims[k] = dims_[k];
  }
  grid.h = h_;
  grid.values = values_.data();
  return grid;
}

bool SdfGrid::sample(const double* x, double* distance, double* gradient) const {
  return grid_sample(view(), x, distance, gradient);
}

}  // namespace dexwrench::geometry
