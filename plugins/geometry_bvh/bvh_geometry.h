// `geometry.bvh`: closest points, inward normals and signed distances on a closed mesh
// through this plugin's own BVH (no Embree), the same function as geometry.embree
// (the arithmetic of dexwrench/mesh_surface.h), on the CPU in double and on the GPU in
// float; and `penetration.bvh`, the exact max penetration depth of collision spheres
// from the same exact signed distance.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bvh_build.h"
#include "bvh_kernels.h"
#include "bvh_launch.h"
#include "dexwrench/config.h"
#include "dexwrench/device.h"
#include "dexwrench/geometry.h"
#include "dexwrench/penetration.h"
#include "dexwrench/sdf_grid.h"

namespace dexwrench::geometry {

struct BvhOptions {
  int sdf_resolution = 0;     // cells along the longest side of the grid; 0 = no grid
  double sdf_padding = 0.02;  // metres the grid reaches beyond the mesh bounds
  bool grid_on_gpu = false;   // the grid's nodes by the float query on the GPU (else double, CPU)
};

// The arrays of a SurfaceView (and a grid's values), owned, in precision T.
template <class T>
struct SurfaceArrays {
  std::vector<T> corners, face_normals, edge_normals, vertex_normals;  // by slot
  std::vector<std::uint8_t> degenerate;
};

// The query structure of one mesh. Const methods are thread-safe.
class BvhGeometry final : public ObjectGeometry {
 public:
  // Checks the mesh (as geometry.embree: errors prefixed by `where`), builds the tree
  // and, with options.sdf_resolution > 0, the grid.
  BvhGeometry(const TriangleMesh& mesh, const BvhOptions& options, const std::string& where);
  ~BvhGeometry() override;

  void query(const double* x, std::int64_t N, SurfacePoint* out, bool derivatives) const override;
  void signed_distance(const double* x, std::int64_t N, double* distance, double* gradient,
                       double horizon = kNoHorizon) const override;

  bool prepare_cuda() override;
  void query_cuda(const float* x, std::int64_t N, const DeviceSurfaceQuery& out, bool derivatives,
                  void* stream) const override;
  void signed_distance_cuda(const float* x, std::int64_t N, float* distance, float* gradient, void* stream,
                            float horizon = kNoHorizon) const override;
  std::unique_ptr<ObjectSetCuda> make_set_cuda(const std::vector<const ObjectGeometry*>& objects,
                                               const std::vector<std::int32_t>& pose_object) const override;

  // The tree, and the views the CPU path (double) and the CUDA path (float, here in
  // host memory: tests run the device code on the CPU with it) search.
  const BvhTree& tree() const { return tree_; }
  BvhView<double> host_view() const;
  BvhView<float> host_float_view() const;
  // Below this |x - p| the float path takes x as on the surface (see README.md).
  float float_on_surface() const { return float_on_surface_; }

 private:
  BvhTree tree_;
  SurfaceArrays<double> cpu_;        // by slot, mesh frame
  SurfaceArrays<float> gpu_;         // by slot, relative to centre_
  double on_surface_ = 0;
  float float_on_surface_ = 0;
  double centre_[3] = {0, 0, 0};     // float-representable bounding-box centre
  double scale_ = 0;                 // largest |coordinate|
  std::unique_ptr<SdfGrid> grid_;

  // Device copies (prepare_cuda).
  struct Device;
  std::unique_ptr<Device> device_;
};

class BvhGeometryBuilder final : public GeometryBuilder {
 public:
  // derivatives, sdf_resolution, sdf_padding (see README.md).
  static std::vector<ConfigKey> keys();
  explicit BvhGeometryBuilder(const Config& config);
  explicit BvhGeometryBuilder(const BvhOptions& options);
  std::unique_ptr<ObjectGeometry> build(const TriangleMesh& mesh) const override;
  const BvhOptions& options() const { return options_; }

 private:
  BvhOptions options_;
};

class BvhPenetrationMeter final : public PenetrationMeter {
 public:
  // No keys: the depth is exact.
  static std::vector<ConfigKey> keys() { return {}; }
  BvhPenetrationMeter() = default;
  explicit BvhPenetrationMeter(const Config&) {}
  std::unique_ptr<ObjectPenetration> build(const TriangleMesh& mesh) const override;
};

}  // namespace dexwrench::geometry
