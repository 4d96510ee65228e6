#include "sdf_grid.h"

#include <algorithm>
#include <cmath>

namespace dexwrench::geometry {

SdfGrid::SdfGrid(const double* lower, const double* upper, double padding, int resolution,
                 const std::function<double(const double* x)>& distance) {
  // Cubic cells: the longest padded side gets `resolution` cells.
  double longest = 0;
  for (int k = 0; k < 3; ++k) longest = std::max(longest, upper[k] - lower[k] + 2 * padding);
  h_ = longest / resolution;
  for (int k = 0; k < 3; ++k) {
    origin_[k] = lower[k] - padding;
    const double side = upper[k] - lower[k] + 2 * padding;
    dims_[k] = std::max<std::int64_t>(2, static_cast<std::int64_t>(std::ceil(side / h_ - 1e-9)) + 1);
  }

  // Exact distances at the nodes, in parallel.
  const std::int64_t nyz = dims_[1] * dims_[2];
  values_.resize(static_cast<std::size_t>(dims_[0] * nyz));
  const std::int64_t count = static_cast<std::int64_t>(values_.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t index = 0; index < count; ++index) {
    const std::int64_t i = index / nyz, j = (index / dims_[2]) % dims_[1], k = index % dims_[2];
    const double x[3] = {origin_[0] + h_ * i, origin_[1] + h_ * j, origin_[2] + h_ * k};
    values_[index] = static_cast<float>(distance(x));
  }
}

bool SdfGrid::sample(const double* x, double* distance, double* gradient) const {
  // Cell index and the position inside the cell, per axis.
  std::int64_t cell[3];
  double t[3];
  for (int k = 0; k < 3; ++k) {
    const double g = (x[k] - origin_[k]) / h_;
    if (!(g >= 0 && g <= static_cast<double>(dims_[k] - 1))) return false;
    cell[k] = std::min<std::int64_t>(static_cast<std::int64_t>(g), dims_[k] - 2);
    t[k] = g - static_cast<double>(cell[k]);
  }

  // The 8 corner values, c[a][b][c] with a, b, c in {0, 1} along x, y, z.
  const std::int64_t sz = 1, sy = dims_[2], sx = dims_[1] * dims_[2];
  const float* v = &values_[cell[0] * sx + cell[1] * sy + cell[2] * sz];
  const double c000 = v[0], c001 = v[sz], c010 = v[sy], c011 = v[sy + sz];
  const double c100 = v[sx], c101 = v[sx + sz], c110 = v[sx + sy], c111 = v[sx + sy + sz];

  // Interpolate along z, then y, then x.
  const double c00 = c000 + t[2] * (c001 - c000), c01 = c010 + t[2] * (c011 - c010);
  const double c10 = c100 + t[2] * (c101 - c100), c11 = c110 + t[2] * (c111 - c110);
  const double c0 = c00 + t[1] * (c01 - c00), c1 = c10 + t[1] * (c11 - c10);
  *distance = c0 + t[0] * (c1 - c0);
  if (gradient == nullptr) return true;

  // Exact partial derivatives of the trilinear interpolant.
  const double dz00 = c001 - c000, dz01 = c011 - c010, dz10 = c101 - c100, dz11 = c111 - c110;
  const double dz0 = dz00 + t[1] * (dz01 - dz00), dz1 = dz10 + t[1] * (dz11 - dz10);
  gradient[0] = (c1 - c0) / h_;
  gradient[1] = ((c01 - c00) + t[0] * ((c11 - c10) - (c01 - c00))) / h_;
  gradient[2] = (dz0 + t[0] * (dz1 - dz0)) / h_;
  return true;
}

}  // namespace dexwrench::geometry
