#include "embree_geometry.h"

#include <embree3/rtcore.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/mesh_surface.h"
#include "dexwrench/sdf_grid.h"

namespace dexwrench::geometry {

// Owns one Embree device; Embree reports errors through a callback, kept per thread.
class EmbreeDevice {
 public:
  EmbreeDevice() {
    device_ = rtcNewDevice(nullptr);
    require(device_ != nullptr, "geometry.embree: cannot create an Embree device (error " +
                                    std::to_string(rtcGetDeviceError(nullptr)) + ")");
    rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, nullptr);
  }
  ~EmbreeDevice() { rtcReleaseDevice(device_); }
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }

  // Throws Error if Embree reported an error since the last check.
  void check(const std::string& where) const {
    const RTCError code = rtcGetDeviceError(device_);
    require(code == RTC_ERROR_NONE, where + ": Embree error " + std::to_string(code) + " (" +
                                        last_error() + ")");
  }

 private:
  static std::string& last_error() {
    thread_local std::string message;
    return message;
  }
  static void on_error(void*, RTCError, const char* text) { last_error() = text ? text : ""; }

  RTCDevice device_ = nullptr;
};

namespace {

// Below this many points a batch is answered on the calling thread.
constexpr std::int64_t kParallelMin = 256;

// State of one closest-point search, shared with the Embree callback.
struct Search {
  const MeshSurface* surface;
  const double* x;
  float pad;  // slack on the float query radius, see closest()
  std::int64_t triangle = -1;
  TriangleClosest hit{{0, 0, 0}, std::numeric_limits<double>::infinity(), Feature::kFace};
};

// Called by rtcPointQuery for each triangle whose bounds meet the query sphere:
// keeps the closest one and shrinks the sphere.
bool visit_triangle(RTCPointQueryFunctionArguments* args) {
  auto& search = *static_cast<Search*>(args->userPtr);
  const TriangleClosest hit = search.surface->closest_on(args->primID, search.x);
  if (!(hit.d2 < search.hit.d2)) return false;
  search.hit = hit;
  search.triangle = args->primID;
  const float radius = static_cast<float>(std::sqrt(hit.d2)) * (1.0f + 1e-6f) + search.pad;
  if (radius >= args->query->radius) return false;
  args->query->radius = radius;
  return true;
}

bool finite3(const double* x) {
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

void fill_nan(SurfacePoint* out) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::fill(out->closest, out->closest + 3, nan);
  std::fill(out->normal, out->normal + 3, nan);
  out->distance = nan;
  std::fill(out->dclosest_dx, out->dclosest_dx + 9, nan);
  std::fill(out->dnormal_dx, out->dnormal_dx + 9, nan);
}

class EmbreeObject final : public ObjectGeometry {
 public:
  EmbreeObject(std::shared_ptr<EmbreeDevice> device, const TriangleMesh& mesh,
               const EmbreeOptions& options, const std::string& where)
      : surface_(mesh, where), device_(std::move(device)), options_(options) {
    // Scale of coordinates, for the float slack of the BVH search.
    for (int k = 0; k < 3; ++k) {
      scale_ = std::max({scale_, std::abs(surface_.lower()[k]), std::abs(surface_.upper()[k])});
    }

    // One Embree triangle per mesh triangle (its own 3 float corners): primID == t.
    const std::int64_t T = surface_.triangle_count();
    RTCGeometry triangles = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        triangles, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * T));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        triangles, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), T));
    device_->check(where);
    for (std::int64_t i = 0; i < 9 * T; ++i) vertices[i] = static_cast<float>(surface_.corners(0)[i]);
    for (std::int64_t i = 0; i < 3 * T; ++i) indices[i] = static_cast<unsigned>(i);
    rtcCommitGeometry(triangles);

    // The scene: a high-quality BVH, built once, queried many times.
    scene_ = rtcNewScene(device_->get());
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    rtcAttachGeometry(scene_, triangles);
    rtcReleaseGeometry(triangles);
    rtcCommitScene(scene_);
    device_->check(where);

    // Optional grid of exact signed distances.
    if (options_.sdf_resolution > 0) {
      grid_ = std::make_unique<SdfGrid>(surface_.lower(), surface_.upper(), options_.sdf_padding,
                                        options_.sdf_resolution, [this](const double* x) {
                                          SurfacePoint point;
                                          exact(x, false, &point);
                                          return point.distance;
                                        });
    }
  }
  ~EmbreeObject() override { rtcReleaseScene(scene_); }

  void query(const double* x, std::int64_t N, SurfacePoint* out, bool derivatives) const override {
#pragma omp parallel for schedule(static) if (N >= kParallelMin && !omp_in_parallel())
    for (std::int64_t i = 0; i < N; ++i) query_one(x + 3 * i, derivatives, out + i);
  }

  void signed_distance(const double* x, std::int64_t N, double* distance, double* gradient,
                       double horizon = kNoHorizon) const override {
#pragma omp parallel for schedule(static) if (N >= kParallelMin && !omp_in_parallel())
    for (std::int64_t i = 0; i < N; ++i) {
      double* g = gradient ? gradient + 3 * i : nullptr;
      // The grid where it reaches, else the box distance beyond the horizon, else the exact
      // distance; gradient = -n.
      if (grid_ && grid_->sample(x + 3 * i, distance + i, g)) continue;
      if (beyond_box(surface_.lower(), surface_.upper(), x + 3 * i, horizon, 1e-12 * scale_, distance + i, g)) continue;
      SurfacePoint point;
      query_one(x + 3 * i, false, &point);
      distance[i] = point.distance;
      if (g) {
        for (int k = 0; k < 3; ++k) g[k] = -point.normal[k];
      }
    }
  }

 private:
  void query_one(const double* x, bool derivatives, SurfacePoint* out) const {
    if (!finite3(x)) return fill_nan(out);
    exact(x, derivatives && !options_.finite_difference, out);
    if (!derivatives || !options_.finite_difference) return;

    // The paper's variant: central differences of p and n, 6 perturbations of fd_step.
    const double h = options_.fd_step;
    for (int j = 0; j < 3; ++j) {
      double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
      xp[j] += h;
      xm[j] -= h;
      SurfacePoint plus, minus;
      exact(xp, false, &plus);
      exact(xm, false, &minus);
      for (int i = 0; i < 3; ++i) {
        out->dclosest_dx[3 * i + j] = (plus.closest[i] - minus.closest[i]) / (2 * h);
        out->dnormal_dx[3 * i + j] = (plus.normal[i] - minus.normal[i]) / (2 * h);
      }
    }
  }

  // Exact closest triangle through the BVH, then the surface arithmetic.
  void exact(const double* x, bool derivatives, SurfacePoint* out) const {
    TriangleClosest hit;
    const std::int64_t t = closest(x, &hit);
    surface_.evaluate(x, t, hit, derivatives, out);
  }

  std::int64_t closest(const double* x, TriangleClosest* hit) const {
    // The BVH and the query point are float: the radius gets a little slack so that a
    // triangle closer in double precision is never culled by float rounding.
    const double magnitude = std::max({scale_, std::abs(x[0]), std::abs(x[1]), std::abs(x[2])});
    Search search{&surface_, x, static_cast<float>(1e-6 * magnitude)};
    RTCPointQuery query;
    query.x = static_cast<float>(x[0]);
    query.y = static_cast<float>(x[1]);
    query.z = static_cast<float>(x[2]);
    query.time = 0.0f;
    query.radius = std::numeric_limits<float>::infinity();
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene_, &query, &context, &visit_triangle, &search);
    // Embree found nothing only if something is badly off (a point beyond float range).
    if (search.triangle < 0) return surface_.closest_brute_force(x, hit);
    *hit = search.hit;
    return search.triangle;
  }

  MeshSurface surface_;
  std::shared_ptr<EmbreeDevice> device_;
  EmbreeOptions options_;
  RTCScene scene_ = nullptr;
  double scale_ = 0;
  std::unique_ptr<SdfGrid> grid_;
};

EmbreeOptions options_from(const Config& config) {
  EmbreeOptions options;
  options.finite_difference = config.string("derivatives") == "finite_difference";
  options.fd_step = config.number("fd_step");
  options.sdf_resolution = static_cast<int>(config.integer("sdf_resolution"));
  options.sdf_padding = config.number("sdf_padding");
  return options;
}

}  // namespace

std::vector<ConfigKey> EmbreeGeometryBuilder::keys() {
  return {
      string_key("derivatives", "analytic", {"analytic", "finite_difference"},
                 "dp/dx and dn/dx: exact Jacobians, or central differences (the paper's variant)"),
      number_key("fd_step", 0.01, 1e-6, 0.1,
                 "metres: step of the finite-difference variant (6 perturbations)"),
      int_key("sdf_resolution", 0, 0, 256,
              "cells of the signed-distance grid along its longest side; 0 = exact queries only"),
      number_key("sdf_padding", 0.02, 0.0, 1.0,
                 "metres: how far the grid reaches beyond the mesh bounds"),
  };
}

EmbreeGeometryBuilder::EmbreeGeometryBuilder(const Config& config)
    : EmbreeGeometryBuilder(options_from(config)) {}

EmbreeGeometryBuilder::EmbreeGeometryBuilder(const EmbreeOptions& options)
    : options_(options), device_(std::make_shared<EmbreeDevice>()) {
  require(options.fd_step > 0, "geometry.embree: fd_step must be > 0, got " +
                                   std::to_string(options.fd_step));
  require(options.sdf_resolution >= 0 && options.sdf_resolution <= 256,
          "geometry.embree: sdf_resolution must be in [0, 256], got " +
              std::to_string(options.sdf_resolution));
  require(options.sdf_padding >= 0, "geometry.embree: sdf_padding must be >= 0, got " +
                                        std::to_string(options.sdf_padding));
}

EmbreeGeometryBuilder::~EmbreeGeometryBuilder() = default;

std::unique_ptr<ObjectGeometry> EmbreeGeometryBuilder::build(const TriangleMesh& mesh) const {
  const std::string where =
      "geometry.embree: mesh '" + (mesh.name.empty() ? std::string("(unnamed)") : mesh.name) + "'";
  return std::make_unique<EmbreeObject>(device_, mesh, options_, where);
}

}  // namespace dexwrench::geometry
