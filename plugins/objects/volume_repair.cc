// The one translation unit with OpenVDB's headers (they are heavy): volume_repair.h.
#include "volume_repair.h"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/mesh_clean.h"

#ifdef DEXWRENCH_HAVE_OPENVDB
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <mutex>

#include "dexwrench/mesh_surface.h"
#endif

namespace dexwrench::objects {

#ifdef DEXWRENCH_HAVE_OPENVDB
namespace {

// Band half-widths in voxels: the level set's own, and how far out an input vertex is
// still measured against the result.
constexpr float kBand = 3.0f;
constexpr float kFarBand = 8.0f;

struct Volume {
  openvdb::FloatGrid::Ptr distance;     // signed distance (m), narrow band
  openvdb::Int32Grid::Ptr closest;      // per band voxel: the index of the nearest triangle
};

Volume to_volume(const TriangleMesh& mesh, const openvdb::math::Transform& xform, float exterior, float interior) {
  std::vector<openvdb::Vec3s> points(mesh.vertex_count());
  for (std::int64_t v = 0; v < mesh.vertex_count(); ++v) {
    const openvdb::Vec3d p = xform.worldToIndex(
        openvdb::Vec3d(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]));
    points[v] = openvdb::Vec3s(p);
  }
  std::vector<openvdb::Vec3I> triangles(mesh.triangle_count());
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t)
    triangles[t] = openvdb::Vec3I(mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]);
  const openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(points, triangles);
  Volume volume;
  volume.closest = openvdb::Int32Grid::create(-1);
  volume.distance =
      openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, xform, exterior, interior, 0, volume.closest.get());
  return volume;
}

// Largest distance of `points`' vertices from `surface`, each measured to the triangle the
// volume of `surface` holds as nearest in the point's voxel; `missing` counts vertices
// outside the volume's band.
double largest_distance(const TriangleMesh& points, const TriangleMesh& surface, const Volume& volume,
                        const openvdb::math::Transform& xform, std::int64_t& missing) {
  auto accessor = volume.closest->getConstAccessor();
  double worst = 0;
  missing = 0;
  for (std::int64_t v = 0; v < points.vertex_count(); ++v) {
    const double* x = &points.vertices[3 * v];
    int t = -1;
    if (!accessor.probeValue(xform.worldToIndexCellCentered(openvdb::Vec3d(x[0], x[1], x[2])), t) || t < 0 ||
        t >= surface.triangle_count()) {
      ++missing;
      continue;
    }
    const double* a = &surface.vertices[3 * surface.triangles[3 * t]];
    const double* b = &surface.vertices[3 * surface.triangles[3 * t + 1]];
    const double* c = &surface.vertices[3 * surface.triangles[3 * t + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double area2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    const double scale = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    const auto hit = area2 > 1e-24 * scale * scale ? geometry::closest_on_triangle(x, a, b, c)
                                                   : geometry::closest_on_edges(x, a, b, c);
    worst = std::max(worst, std::sqrt(hit.d2));
  }
  return worst;
}

}  // namespace

bool volume_remesh_available() { return true; }

VolumeRemesh volume_remesh(const TriangleMesh& mesh, double voxel, const std::string& where, double adaptivity) {
  const auto start = std::chrono::steady_clock::now();
  static std::once_flag initialized;
  std::call_once(initialized, [] { openvdb::initialize(); });
  require(voxel > 0 && std::isfinite(voxel), where + ": volume repair: the voxel side must be > 0");
  const openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(voxel);
  const Volume input = to_volume(mesh, *xform, kBand, kBand);

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  // A little adaptivity merges voxel faces where the surface is flat (a box's sides come
  // back as a few hundred polygons, not a hundred thousand); the Hausdorff check below says
  // what it cost.
  openvdb::tools::volumeToMesh(*input.distance, points, triangles, quads, 0.0, adaptivity);
  VolumeRemesh out;
  out.voxel = voxel;
  TriangleMesh& result = out.mesh;
  result.name = mesh.name;
  result.vertices.reserve(3 * points.size());
  for (const openvdb::Vec3s& p : points) result.vertices.insert(result.vertices.end(), {p[0], p[1], p[2]});
  const auto index = [](unsigned i) { return static_cast<std::int32_t>(i); };
  for (const openvdb::Vec3I& t : triangles) result.triangles.insert(result.triangles.end(), {index(t[0]), index(t[1]), index(t[2])});
  for (const openvdb::Vec4I& q : quads) {
    result.triangles.insert(result.triangles.end(), {index(q[0]), index(q[1]), index(q[2])});
    result.triangles.insert(result.triangles.end(), {index(q[0]), index(q[2]), index(q[3])});
  }
  require(result.triangle_count() > 0,
          where + ": volume repair: the level set is empty (is the voxel larger than the object, or the mesh open "
                  "wide?)");
  const MeshCleanReport cleaned = clean_mesh(result);
  require(cleaned.open_edges == 0 && cleaned.nonmanifold_edges == 0 && is_watertight(result),
          where + ": volume repair: the rebuilt surface is not watertight (" + std::to_string(cleaned.open_edges) +
              " open, " + std::to_string(cleaned.nonmanifold_edges) + " non-manifold edges)");
  orient_outward(result);
  require(signed_volume(result) > 0, where + ": volume repair: the rebuilt surface encloses no volume");

  // What changed, both ways: the result's vertices against the input, and the input's
  // against the result, within a band on both sides of it (filling the whole inside to
  // measure surfaces left deep inside the solid costs more than the repair itself).
  std::int64_t missing = 0;
  out.result_to_input = largest_distance(result, mesh, input, *xform, missing);
  if (missing > 0) out.result_to_input = std::max(out.result_to_input, kBand * voxel);
  const Volume rebuilt = to_volume(result, *xform, kFarBand, kFarBand);
  out.input_to_result = largest_distance(mesh, result, rebuilt, *xform, out.input_far);
  out.band = kFarBand * voxel;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

#else

bool volume_remesh_available() { return false; }

VolumeRemesh volume_remesh(const TriangleMesh&, double, const std::string& where, double) {
  throw Error(where + ": volume repair needs OpenVDB, which this build did not find (Debian: libopenvdb-dev)");
}

#endif

}  // namespace dexwrench::objects
