// The level-set repair and simplification (volume_repair.h) and the self-intersection
// count, on meshes the tests make: edges shared by 3 and 4 triangles, overlapping boxes, an
// open scan with many holes (some touching), a heavy sphere.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/mesh_clean.h"
#include "dexwrench/object_source.h"
#include "dexwrench/registry.h"
#include "object_mesh.h"
#include "procedural_objects.h"
#include "self_intersection.h"
#include "test_shapes.h"
#include "test_util.h"
#include "volume_repair.h"

namespace dexwrench::plugins {
void register_objects(Registry& registry);
}

namespace dexwrench::objects {
namespace {

using ::testing::HasSubstr;

TriangleMesh box_at(double sx, double sy, double sz, double x, double y, double z) {
  TriangleMesh box = make_box(sx, sy, sz);
  subdivide_mesh(box, 1);
  translate_mesh(box, x, y, z);
  return box;
}

class VolumeRepair : public ::testing::Test {
 protected:
  VolumeRepair() { plugins::register_objects(registry_); }
  void SetUp() override {
    if (!volume_remesh_available()) GTEST_SKIP() << "built without OpenVDB";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const TriangleMesh& mesh) const {
    testing::write_text(dir_ + "/" + name, testing::obj_text(mesh));
    return dir_ + "/" + name;
  }
  TriangleMesh load(const std::string& path, nlohmann::json keys = nlohmann::json::object()) const {
    keys["type"] = "object.mesh";
    keys["path"] = path;
    keys["decomposition"] = false;
    keys["quiet"] = true;
    return registry_.create<ObjectSource>(keys, "pipeline.json: object")->meshes().at(0);
  }
  Registry registry_;
  std::string dir_ = testing::make_temp_dir("dexwrench-volume-repair");
};

TEST(SelfIntersection, CountsCrossingsOnly) {
  EXPECT_EQ(count_self_intersections(make_sphere(0.05, 3)), 0);
  EXPECT_EQ(count_self_intersections(testing::make_mug()), 0);  // the handle is 0.5 mm clear of the wall
  // Two closed boxes that overlap: their sides cross.
  const TriangleMesh cross = testing::join(box_at(0.1, 0.02, 0.02, 0, 0, 0), box_at(0.02, 0.1, 0.02, 0, 0, 0.005));
  EXPECT_GT(count_self_intersections(cross), 0);
  // Touching boxes (a shared face plane, no crossing) do not count.
  EXPECT_EQ(count_self_intersections(testing::join(box_at(0.02, 0.02, 0.02, 0, 0, 0), box_at(0.02, 0.02, 0.02, 0.02, 0, 0))), 0);
  EXPECT_EQ(count_self_intersections(cross, 3), 3);  // the limit stops the search
}

TEST_F(VolumeRepair, EdgesSharedByThreeOrFourTrianglesAreRebuilt) {
  // Two cubes meeting along one edge (after welding, that edge has four triangles) ...
  const double s = 0.04;
  const TriangleMesh cubes = testing::join(box_at(s, s, s, 0, 0, 0), box_at(s, s, s, s, s, 0));
  MeshCleanReport report;
  load_mesh(write("edge.obj", cubes), &report);
  EXPECT_GT(report.nonmanifold_edges, 0);
  const TriangleMesh mesh = load(dir_ + "/edge.obj");
  EXPECT_TRUE(is_watertight(mesh));
  EXPECT_NEAR(signed_volume(mesh), 2 * s * s * s, 0.03 * 2 * s * s * s);
  EXPECT_THAT([&] { load(dir_ + "/edge.obj", {{"repair", false}}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("shared by 3 or more triangles")));

  // ... and a cube with a fin: one triangle on an edge (three triangles there, two open edges).
  TriangleMesh fin = box_at(s, s, s, 0, 0, 0);
  const std::int64_t v = fin.vertex_count();
  // An edge of the top face: find two top vertices on the x = +s/2 side that share a triangle.
  std::int32_t a = -1, b = -1;
  for (std::int64_t t = 0; t < fin.triangle_count() && a < 0; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t p = fin.triangles[3 * t + k], q = fin.triangles[3 * t + (k + 1) % 3];
      const auto top_right = [&](std::int32_t i) {
        return std::abs(fin.vertices[3 * i] - s / 2) < 1e-12 && std::abs(fin.vertices[3 * i + 2] - s / 2) < 1e-12;
      };
      if (top_right(p) && top_right(q)) a = p, b = q;
    }
  ASSERT_GE(a, 0);
  fin.vertices.insert(fin.vertices.end(), {s, 0.5 * (fin.vertices[3 * a + 1] + fin.vertices[3 * b + 1]), s});
  fin.triangles.insert(fin.triangles.end(), {a, b, static_cast<std::int32_t>(v)});
  const TriangleMesh finned = load(write("fin.obj", fin));
  EXPECT_TRUE(is_watertight(finned));
  EXPECT_NEAR(signed_volume(finned), s * s * s, 0.05 * s * s * s);  // the fin has no volume
}

TEST_F(VolumeRepair, OverlappingBoxesBecomeOneSurface) {
  // A plus sign modelled as two bars through each other, 2 cm thick.
  const TriangleMesh bars = testing::join(box_at(0.12, 0.02, 0.02, 0, 0, 0), box_at(0.02, 0.12, 0.02, 0, 0, 0.001));
  const double union_volume = 0.12 * 0.02 * 0.02 + 0.02 * 0.12 * 0.02 - 0.02 * 0.02 * 0.019;
  const std::string path = write("plus.obj", bars);
  const TriangleMesh mesh = load(path);
  EXPECT_TRUE(is_watertight(mesh));
  EXPECT_EQ(count_self_intersections(mesh), 0);
  EXPECT_NEAR(signed_volume(mesh), union_volume, 0.03 * union_volume);
  // What changed: the result stays on the input's surface (within a voxel); the input's
  // faces inside the other bar (up to 1 cm deep) are beyond the measured band.
  const double voxel = 0.004 * bounding_diagonal(bars);
  const VolumeRemesh remesh = volume_remesh(bars, voxel, "plus.obj", kRepairAdaptivity);
  EXPECT_LE(remesh.result_to_input, 1.5 * voxel);
  EXPECT_GT(remesh.input_far, 0);
  EXPECT_LE(remesh.input_to_result, remesh.band + 2 * voxel);
  // A closed mesh that does not cross itself comes back where it was, everywhere.
  const VolumeRemesh box = volume_remesh(box_at(0.1, 0.06, 0.04, 0, 0, 0), voxel, "box.obj", kRepairAdaptivity);
  EXPECT_EQ(box.input_far, 0);
  EXPECT_LE(box.input_to_result, 1.5 * voxel);
  // Without repair the crossing mesh is kept as it is (closed, so accepted as before).
  EXPECT_EQ(load(path, {{"repair", false}}).triangle_count(), bars.triangle_count());
}

TEST_F(VolumeRepair, AnOpenScanWithManyHolesIsClosed) {
  // A scanned mug: no bottom cap, and every 23rd triangle missing, so that some holes
  // touch each other at a vertex (the fan filling leaves those open).
  TriangleMesh mug = testing::make_mug(0.04, 0.1, 0.004, 48, 8);
  TriangleMesh scan = mug;
  scan.triangles.clear();
  for (std::int64_t t = 0; t < mug.triangle_count(); ++t) {
    const std::int32_t* c = &mug.triangles[3 * t];
    const bool bottom = mug.vertices[3 * c[0] + 2] < 1e-9 && mug.vertices[3 * c[1] + 2] < 1e-9 &&
                        mug.vertices[3 * c[2] + 2] < 1e-9;
    if (bottom || t % 23 == 0 || t % 23 == 1) continue;
    scan.triangles.insert(scan.triangles.end(), c, c + 3);
  }
  MeshCleanReport report;
  load_mesh(write("scan.obj", scan), &report);
  EXPECT_GT(report.open_edges, 100);
  const TriangleMesh mesh = load(dir_ + "/scan.obj");
  EXPECT_TRUE(is_watertight(mesh));
  EXPECT_NEAR(signed_volume(mesh), signed_volume(mug), 0.05 * signed_volume(mug));
  EXPECT_THAT([&] { load(dir_ + "/scan.obj", {{"repair", false}}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not watertight")));
}

TEST_F(VolumeRepair, HeavyMeshesAreSimplifiedWithinTheStatedDistance) {
  const TriangleMesh sphere = make_sphere(0.05, 6);  // 81,920 triangles
  const std::string path = write("heavy.obj", sphere);
  const TriangleMesh mesh = load(path, {{"max_triangles", 20000}});
  EXPECT_LE(mesh.triangle_count(), 20000);
  EXPECT_GT(mesh.triangle_count(), 2000);
  EXPECT_NEAR(signed_volume(mesh), signed_volume(sphere), 0.01 * signed_volume(sphere));
  // The distance the note states, both ways, is within a voxel here (a smooth surface).
  const double voxel = std::sqrt(3.0 * surface_area(sphere) / 10000);
  const VolumeRemesh remesh = volume_remesh(sphere, voxel, "heavy.obj");
  EXPECT_LE(remesh.result_to_input, voxel);
  EXPECT_LE(remesh.input_to_result, voxel);
  // max_triangles: 0 keeps every triangle.
  EXPECT_EQ(load(path, {{"max_triangles", 0}}).triangle_count(), sphere.triangle_count());
}

}  // namespace
}  // namespace dexwrench::objects
