#include "bvh_geometry.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dexwrench/cuda.h"
#include "dexwrench/error.h"
#include "dexwrench/mesh_surface.h"

namespace dexwrench::geometry {
namespace {

// Below this many points a batch is answered on the calling thread.
constexpr std::int64_t kParallelMin = 256;
// Box tests grow each box by this times max(scale, |x|): far above the rounding of the
// box test itself (a few ulps), far below any distance that matters.
constexpr double kDoubleSlack = 1e-12;
constexpr float kFloatSlack = 1e-6f;
// The float path takes |x - p| below this times the bounding diagonal as "on the
// surface" (float rounds coordinates by ~3e-8 of the half-diagonal).
constexpr double kFloatOnSurface = 1e-6;

bool finite3(const double* x) {
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

std::string mesh_where(const std::string& plugin, const TriangleMesh& mesh) {
  return plugin + ": mesh '" + (mesh.name.empty() ? std::string("(unnamed)") : mesh.name) + "'";
}

template <class T>
SurfaceView<T> view_of(const SurfaceArrays<T>& a, T on_surface) {
  SurfaceView<T> v;
  v.corners = a.corners.data();
  v.face_normals = a.face_normals.data();
  v.edge_normals = a.edge_normals.data();
  v.vertex_normals = a.vertex_normals.data();
  v.degenerate = a.degenerate.data();
  v.count = static_cast<std::int64_t>(a.degenerate.size());
  v.on_surface = on_surface;
  return v;
}

}  // namespace

// ---- the object ------------------------------------------------------------------------

struct BvhGeometry::Device {
  DeviceArray<BvhNode> nodes;
  DeviceArray<float> corners, face_normals, edge_normals, vertex_normals, grid_values;
  DeviceArray<std::uint8_t> degenerate;
  BvhView<float> view;  // pointing into the arrays above
};

BvhGeometry::BvhGeometry(const TriangleMesh& mesh, const BvhOptions& options,
                         const std::string& where) {
  // Checks, outward winding and pseudo-normals: the same arrays as geometry.embree.
  const MeshSurface surface(mesh, where);
  const SurfaceView<double> v = surface.view();
  const std::int64_t T = surface.triangle_count();
  tree_ = build_bvh(v.corners, T);

  // Frame of the float copy: the bounding-box centre, rounded to a float so that
  // centre and shifted coordinates are exact in both precisions.
  for (int k = 0; k < 3; ++k) {
    centre_[k] = static_cast<float>(0.5 * (surface.lower()[k] + surface.upper()[k]));
    scale_ = std::max({scale_, std::abs(surface.lower()[k]), std::abs(surface.upper()[k])});
  }
  on_surface_ = surface.on_surface();
  float_on_surface_ = static_cast<float>(kFloatOnSurface * surface.diagonal());

  // The triangles by slot (leaf order), in double and in centred float.
  cpu_.corners.resize(9 * T);
  cpu_.face_normals.resize(3 * T);
  cpu_.edge_normals.resize(9 * T);
  cpu_.vertex_normals.resize(9 * T);
  cpu_.degenerate.resize(T);
  gpu_.corners.resize(9 * T);
  gpu_.face_normals.resize(3 * T);
  gpu_.edge_normals.resize(9 * T);
  gpu_.vertex_normals.resize(9 * T);
  gpu_.degenerate.resize(T);
  for (std::int64_t s = 0; s < T; ++s) {
    const std::int64_t t = tree_.order[s];
    for (int i = 0; i < 9; ++i) {
      cpu_.corners[9 * s + i] = v.corners[9 * t + i];
      cpu_.edge_normals[9 * s + i] = v.edge_normals[9 * t + i];
      cpu_.vertex_normals[9 * s + i] = v.vertex_normals[9 * t + i];
      gpu_.corners[9 * s + i] = static_cast<float>(v.corners[9 * t + i] - centre_[i % 3]);
      gpu_.edge_normals[9 * s + i] = static_cast<float>(v.edge_normals[9 * t + i]);
      gpu_.vertex_normals[9 * s + i] = static_cast<float>(v.vertex_normals[9 * t + i]);
    }
    for (int i = 0; i < 3; ++i) {
      cpu_.face_normals[3 * s + i] = v.face_normals[3 * t + i];
      gpu_.face_normals[3 * s + i] = static_cast<float>(v.face_normals[3 * t + i]);
    }
    cpu_.degenerate[s] = gpu_.degenerate[s] = v.degenerate[t];
  }

  // Optional grid of exact signed distances (nodes filled through the tree): on the GPU,
  // copied back so that the CPU path samples the very same grid.
  if (options.sdf_resolution > 0 && options.grid_on_gpu) {
    require(prepare_cuda(), where + ": grid_fill \"cuda\" needs a CUDA device (or grid_fill \"cpu\")");
    grid_ = std::make_unique<SdfGrid>(
        surface.lower(), surface.upper(), options.sdf_padding, options.sdf_resolution,
        [this](const GridView<double>& layout, float* values) {
          const auto n = static_cast<std::size_t>(layout.dims[0] * layout.dims[1] * layout.dims[2]);
          device_->grid_values.resize(n);
          launch_bvh_grid(device_->view, layout, device_->grid_values.data(), nullptr);
          device_download(values, device_->grid_values.data(), n * sizeof(float));  // waits for the kernel
        });
    device_->view.grid = host_float_view().grid;
    device_->view.grid.values = device_->grid_values.data();
  } else if (options.sdf_resolution > 0) {
    const BvhView<double> exact = host_view();  // no grid yet
    grid_ = std::make_unique<SdfGrid>(surface.lower(), surface.upper(), options.sdf_padding,
                                      options.sdf_resolution, [exact](const double* x) {
                                        double d;
                                        bvh_signed_distance_point(exact, x, &d,
                                                                  static_cast<double*>(nullptr));
                                        return d;
                                      });
  }
}

BvhGeometry::~BvhGeometry() = default;

BvhView<double> BvhGeometry::host_view() const {
  BvhView<double> bvh;
  bvh.nodes = tree_.nodes.data();
  bvh.surface = view_of(cpu_, on_surface_);
  bvh.slack = kDoubleSlack;
  bvh.scale = scale_;
  if (grid_) bvh.grid = grid_->view();
  return bvh;
}

BvhView<float> BvhGeometry::host_float_view() const {
  BvhView<float> bvh;
  bvh.nodes = tree_.nodes.data();
  bvh.surface = view_of(gpu_, float_on_surface_);
  for (int k = 0; k < 3; ++k) bvh.centre[k] = static_cast<float>(centre_[k]);
  bvh.slack = kFloatSlack;
  bvh.scale = static_cast<float>(scale_);
  if (grid_) {
    const GridView<double> g = grid_->view();
    for (int k = 0; k < 3; ++k) {
      bvh.grid.origin[k] = static_cast<float>(g.origin[k]);
      bvh.grid.dims[k] = g.dims[k];
    }
    bvh.grid.h = static_cast<float>(g.h);
    bvh.grid.values = g.values;
  }
  return bvh;
}

void BvhGeometry::query(const double* x, std::int64_t N, SurfacePoint* out,
                        bool derivatives) const {
  const BvhView<double> bvh = host_view();
#pragma omp parallel for schedule(static) if (N >= kParallelMin && !omp_in_parallel())
  for (std::int64_t i = 0; i < N; ++i) {
    SurfacePoint& o = out[i];
    bvh_query_point(bvh, x + 3 * i, o.closest, o.normal, &o.distance,
                    derivatives ? o.dclosest_dx : nullptr, derivatives ? o.dnormal_dx : nullptr);
    if (derivatives) continue;
    // Without derivatives the Jacobians are zero (NaN for a non-finite point).
    const double fill = finite3(x + 3 * i) ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    std::fill(o.dclosest_dx, o.dclosest_dx + 9, fill);
    std::fill(o.dnormal_dx, o.dnormal_dx + 9, fill);
  }
}

void BvhGeometry::signed_distance(const double* x, std::int64_t N, double* distance, double* gradient,
                                  double horizon) const {
  const BvhView<double> bvh = host_view();
#pragma omp parallel for schedule(static) if (N >= kParallelMin && !omp_in_parallel())
  for (std::int64_t i = 0; i < N; ++i) {
    bvh_signed_distance_point(bvh, x + 3 * i, distance + i, gradient ? gradient + 3 * i : nullptr, horizon);
  }
}

// ---- the CUDA path ----------------------------------------------------------------------

bool BvhGeometry::prepare_cuda() {
  if (device_) return true;
  if (!cuda_available()) return false;
  auto d = std::make_unique<Device>();
  d->nodes.upload(tree_.nodes);
  d->corners.upload(gpu_.corners);
  d->face_normals.upload(gpu_.face_normals);
  d->edge_normals.upload(gpu_.edge_normals);
  d->vertex_normals.upload(gpu_.vertex_normals);
  d->degenerate.upload(gpu_.degenerate);
  d->view = host_float_view();
  d->view.nodes = d->nodes.data();
  d->view.surface.corners = d->corners.data();
  d->view.surface.face_normals = d->face_normals.data();
  d->view.surface.edge_normals = d->edge_normals.data();
  d->view.surface.vertex_normals = d->vertex_normals.data();
  d->view.surface.degenerate = d->degenerate.data();
  if (grid_) {
    d->grid_values.upload(grid_->view().values, static_cast<std::size_t>(grid_->node_count()));
    d->view.grid.values = d->grid_values.data();
  }
  device_ = std::move(d);
  return true;
}

void BvhGeometry::query_cuda(const float* x, std::int64_t N, const DeviceSurfaceQuery& out,
                             bool derivatives, void* stream) const {
  require(device_ != nullptr, "geometry.bvh: query_cuda before prepare_cuda");
  require(N == 0 || (x && out.closest && out.normal && out.distance),
          "geometry.bvh: query_cuda: x, closest, normal and distance must be device arrays");
  require(N == 0 || !derivatives || (out.dclosest_dx && out.dnormal_dx),
          "geometry.bvh: query_cuda: derivatives asked without dclosest_dx and dnormal_dx");
  launch_bvh_query(device_->view, x, N, out, derivatives, stream);
}

void BvhGeometry::signed_distance_cuda(const float* x, std::int64_t N, float* distance, float* gradient,
                                       void* stream, float horizon) const {
  require(device_ != nullptr, "geometry.bvh: signed_distance_cuda before prepare_cuda");
  require(N == 0 || (x && distance),
          "geometry.bvh: signed_distance_cuda: x and distance must be device arrays");
  launch_bvh_signed_distance(device_->view, x, N, distance, gradient, horizon, stream);
}

namespace {

// The objects of a batch: their device views and each pose's object, on the device.
class BvhSetCuda final : public ObjectSetCuda {
 public:
  BvhSetCuda(const std::vector<BvhView<float>>& views, const std::vector<std::int32_t>& pose_object) {
    views_.upload(views);
    pose_object_.upload(pose_object);
    set_.views = views_.data();
    set_.pose_object = pose_object_.data();
    set_.poses = static_cast<std::int64_t>(pose_object.size());
  }
  void query(const float* x, std::int64_t N, int points_per_pose, const DeviceSurfaceQuery& out, bool derivatives,
             void* stream) const override {
    launch_bvh_set_query(view(N, points_per_pose), x, N, out, derivatives, stream);
  }
  void signed_distance(const float* x, std::int64_t N, int points_per_pose, float* distance, float* gradient,
                       void* stream, float horizon = kNoHorizon) const override {
    launch_bvh_set_signed_distance(view(N, points_per_pose), x, N, distance, gradient, horizon, stream);
  }

 private:
  BvhSetView view(std::int64_t N, int points_per_pose) const {
    require(points_per_pose > 0 && N % (static_cast<std::int64_t>(points_per_pose) * set_.poses) == 0,
            "geometry.bvh: a set query of " + std::to_string(N) + " points is not whole batches of " +
                std::to_string(set_.poses) + " poses x " + std::to_string(points_per_pose) + " points");
    BvhSetView set = set_;
    set.points_per_pose = points_per_pose;
    return set;
  }

  DeviceArray<BvhView<float>> views_;
  DeviceArray<std::int32_t> pose_object_;
  BvhSetView set_;
};

}  // namespace

std::unique_ptr<ObjectSetCuda> BvhGeometry::make_set_cuda(const std::vector<const ObjectGeometry*>& objects,
                                                          const std::vector<std::int32_t>& pose_object) const {
  std::vector<BvhView<float>> views;
  for (const ObjectGeometry* object : objects) {
    const auto* bvh = dynamic_cast<const BvhGeometry*>(object);
    if (!bvh || !bvh->device_) return nullptr;  // another plugin, or not prepared
    views.push_back(bvh->device_->view);
  }
  for (const std::int32_t k : pose_object)
    require(k >= 0 && k < static_cast<std::int32_t>(objects.size()),
            "geometry.bvh: make_set_cuda: pose object " + std::to_string(k) + " out of range");
  if (views.empty() || pose_object.empty()) return nullptr;
  return std::make_unique<BvhSetCuda>(views, pose_object);
}

#ifndef DEXWRENCH_WITH_CUDA
void launch_bvh_query(const BvhView<float>&, const float*, std::int64_t, const DeviceSurfaceQuery&,
                      bool, void*) {
  throw Error("geometry.bvh: this build has no CUDA");
}
void launch_bvh_signed_distance(const BvhView<float>&, const float*, std::int64_t, float*, float*, float,
                                void*) {
  throw Error("geometry.bvh: this build has no CUDA");
}
void launch_bvh_set_query(const BvhSetView&, const float*, std::int64_t, const DeviceSurfaceQuery&, bool, void*) {
  throw Error("geometry.bvh: this build has no CUDA");
}
void launch_bvh_grid(const BvhView<float>&, const GridView<double>&, float*, void*) {
  throw Error("geometry.bvh: this build has no CUDA");
}
void launch_bvh_set_signed_distance(const BvhSetView&, const float*, std::int64_t, float*, float*, float, void*) {
  throw Error("geometry.bvh: this build has no CUDA");
}
#endif

// ---- the builder -------------------------------------------------------------------------

std::vector<ConfigKey> BvhGeometryBuilder::keys() {
  return {
      string_key("derivatives", "analytic", {"analytic"},
                 "dp/dx and dn/dx: the exact Jacobians (the only mode of this plugin)"),
      int_key("sdf_resolution", 0, 0, 256,
              "cells of the signed-distance grid along its longest side; 0 = exact queries only"),
      number_key("sdf_padding", 0.02, 0.0, 1.0,
                 "metres: how far the grid reaches beyond the mesh bounds"),
      string_key("grid_fill", "cpu", {"cpu", "cuda"},
                 "where the grid's nodes are computed: cpu (the exact query in double) or cuda (in float "
                 "on the GPU, tens of times faster; job.synthesis' default on the GPU backend)"),
  };
}

namespace {
BvhOptions options_from(const Config& config) {
  BvhOptions options;
  options.sdf_resolution = static_cast<int>(config.integer("sdf_resolution"));
  options.sdf_padding = config.number("sdf_padding");
  options.grid_on_gpu = config.string("grid_fill") == "cuda";
  return options;
}
}  // namespace

BvhGeometryBuilder::BvhGeometryBuilder(const Config& config)
    : BvhGeometryBuilder(options_from(config)) {}

BvhGeometryBuilder::BvhGeometryBuilder(const BvhOptions& options) : options_(options) {
  require(options.sdf_resolution >= 0 && options.sdf_resolution <= 256,
          "geometry.bvh: sdf_resolution must be in [0, 256], got " +
              std::to_string(options.sdf_resolution));
  require(options.sdf_padding >= 0, "geometry.bvh: sdf_padding must be >= 0, got " +
                                        std::to_string(options.sdf_padding));
}

std::unique_ptr<ObjectGeometry> BvhGeometryBuilder::build(const TriangleMesh& mesh) const {
  return std::make_unique<BvhGeometry>(mesh, options_, mesh_where("geometry.bvh", mesh));
}

// ---- penetration.bvh ------------------------------------------------------------------------

namespace {

class BvhPenetration final : public ObjectPenetration {
 public:
  BvhPenetration(const TriangleMesh& mesh, const std::string& where)
      : geometry_(mesh, BvhOptions{}, where) {}

  double max_depth(const double* centres, const double* radii, std::int64_t S,
                   double* per_sphere) const override {
    for (std::int64_t i = 0; i < S; ++i) {
      require(finite3(centres + 3 * i),
              "penetration.bvh: sphere " + std::to_string(i) + ": centre is not finite");
      require(std::isfinite(radii[i]) && radii[i] >= 0,
              "penetration.bvh: sphere " + std::to_string(i) + ": radius must be >= 0, got " +
                  std::to_string(radii[i]));
    }
    // depth_i = max(0, r_i - d(c_i)) with the exact signed distance (no grid); spheres
    // farther than the largest radius are 0 deep whatever their distance (a box bound).
    std::vector<double> d(static_cast<std::size_t>(S));
    const double largest = S > 0 ? *std::max_element(radii, radii + S) : 0.0;
    geometry_.signed_distance(centres, S, d.data(), nullptr, largest);
    double deepest = 0;
    for (std::int64_t i = 0; i < S; ++i) {
      const double depth = std::max(0.0, radii[i] - d[i]);
      if (per_sphere) per_sphere[i] = depth;
      deepest = std::max(deepest, depth);
    }
    return deepest;
  }

 private:
  BvhGeometry geometry_;
};

}  // namespace

std::unique_ptr<ObjectPenetration> BvhPenetrationMeter::build(const TriangleMesh& mesh) const {
  return std::make_unique<BvhPenetration>(mesh, mesh_where("penetration.bvh", mesh));
}

}  // namespace dexwrench::geometry
