// `geometry.embree`: closest points, normals and signed distances on a mesh through an
// Embree 3 BVH (rtcPointQuery with a double-precision closest-point callback), with
// analytic or finite-difference Jacobians and an optional signed-distance grid.
#pragma once

#include <memory>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/geometry.h"

namespace dexwrench::geometry {

struct EmbreeOptions {
  bool finite_difference = false;  // derivatives: false = analytic
  double fd_step = 0.01;           // metres, central differences along x, y, z
  int sdf_resolution = 0;          // cells along the longest side of the grid; 0 = no grid
  double sdf_padding = 0.02;       // metres the grid reaches beyond the mesh bounds
};

class EmbreeDevice;  // one Embree device, shared by the objects it builds

class EmbreeGeometryBuilder final : public GeometryBuilder {
 public:
  // derivatives, fd_step, sdf_resolution, sdf_padding (see README.md).
  static std::vector<ConfigKey> keys();
  explicit EmbreeGeometryBuilder(const Config& config);
  explicit EmbreeGeometryBuilder(const EmbreeOptions& options);
  ~EmbreeGeometryBuilder() override;

  std::unique_ptr<ObjectGeometry> build(const TriangleMesh& mesh) const override;
  const EmbreeOptions& options() const { return options_; }

 private:
  EmbreeOptions options_;
  std::shared_ptr<EmbreeDevice> device_;
};

}  // namespace dexwrench::geometry
