// Meshes as users have them, made by the tests themselves: texture seams, one vertex per
// corner, holes, flipped and duplicate faces, several pieces, a cavity, millimetre units,
// UTF-16 text. Each must load closed and outward (or be refused with a clear message).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/mesh_clean.h"
#include "dexwrench/object_source.h"
#include "dexwrench/registry.h"
#include "object_mesh.h"
#include "procedural_objects.h"
#include "test_shapes.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_objects(Registry& registry);
}

namespace dexwrench::objects {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

std::string number(double x) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.9g", x);
  return text;
}

// An OBJ as exporters write textured meshes: triangles with centroid x > 0 use a second copy
// of their vertices (the seam splits them), each corner has a texture index.
std::string seamed_obj(const TriangleMesh& mesh, double offset = 0) {
  std::string text = "# exported with texture seams\nmtllib mug.mtl\no mesh\n";
  const std::int64_t V = mesh.vertex_count();
  for (int copy = 0; copy < 2; ++copy)
    for (std::int64_t v = 0; v < V; ++v)
      text += "v " + number(mesh.vertices[3 * v] + copy * offset) + " " + number(mesh.vertices[3 * v + 1]) + " " +
              number(mesh.vertices[3 * v + 2]) + "\n";
  text += "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nusemtl glaze\ns 1\n";
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::int32_t* c = &mesh.triangles[3 * t];
    const double cx = mesh.vertices[3 * c[0]] + mesh.vertices[3 * c[1]] + mesh.vertices[3 * c[2]];
    const std::int64_t base = cx > 0 ? V + 1 : 1;
    text += "f";
    for (int k = 0; k < 3; ++k) text += " " + std::to_string(c[k] + base) + "/" + std::to_string(k + 1) + "/1";
    text += "\n";
  }
  return text;
}

// A PLY with one vertex per triangle corner, ascii or binary little-endian.
std::string per_corner_ply(const TriangleMesh& mesh, bool binary) {
  const std::int64_t T = mesh.triangle_count();
  std::string text = "ply\nformat " + std::string(binary ? "binary_little_endian" : "ascii") +
                     " 1.0\ncomment scanned\nelement vertex " + std::to_string(3 * T) +
                     "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                     "element face " + std::to_string(T) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::int64_t t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) {
      const double* p = &mesh.vertices[3 * mesh.triangles[3 * t + k]];
      if (binary) {
        for (int i = 0; i < 3; ++i) {
          const float f = static_cast<float>(p[i]);
          text.append(reinterpret_cast<const char*>(&f), 4);
        }
        text.push_back(static_cast<char>(200));
      } else {
        text += number(static_cast<float>(p[0])) + " " + number(static_cast<float>(p[1])) + " " +
                number(static_cast<float>(p[2])) + " 200\n";
      }
    }
  for (std::int64_t t = 0; t < T; ++t) {
    if (binary) {
      text.push_back(3);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t i = static_cast<std::int32_t>(3 * t + k);
        text.append(reinterpret_cast<const char*>(&i), 4);
      }
    } else {
      text += "3 " + std::to_string(3 * t) + " " + std::to_string(3 * t + 1) + " " + std::to_string(3 * t + 2) + "\n";
    }
  }
  return text;
}

std::string plain_obj(const TriangleMesh& mesh) { return seamed_obj(mesh, 0).substr(0); }

// Keeps the triangles for which keep(t) is true.
TriangleMesh filtered(const TriangleMesh& mesh, const std::function<bool(std::int64_t)>& keep) {
  TriangleMesh out = mesh;
  out.triangles.clear();
  for (std::int64_t t = 0; t < mesh.triangle_count(); ++t)
    if (keep(t)) out.triangles.insert(out.triangles.end(), mesh.triangles.begin() + 3 * t, mesh.triangles.begin() + 3 * t + 3);
  return out;
}

class MessyMeshes : public ::testing::Test {
 protected:
  MessyMeshes() { plugins::register_objects(registry_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) const {
    testing::write_text(dir_ + "/" + name, content);
    return dir_ + "/" + name;
  }
  TriangleMesh load(const std::string& path, nlohmann::json keys = nlohmann::json::object()) const {
    keys["type"] = "object.mesh";
    keys["path"] = path;
    keys["decomposition"] = false;  // the decomposition has its own tests
    keys["quiet"] = true;
    const auto meshes = registry_.create<ObjectSource>(keys, "pipeline.json: object")->meshes();
    EXPECT_EQ(meshes.size(), 1u);
    return meshes.at(0);
  }
  static void expect_closed(const TriangleMesh& mesh, double volume, double tolerance) {
    EXPECT_EQ(count_open_edges(mesh), 0);
    EXPECT_NEAR(signed_volume(mesh), volume, tolerance);
  }
  Registry registry_;
  std::string dir_ = testing::make_temp_dir("dexwrench-messy");
};

TEST_F(MessyMeshes, ATexturedObjWithSeamsLoadsClosed) {
  const TriangleMesh sphere = make_sphere(0.05, 3);
  const std::string path = write("seamed.obj", seamed_obj(sphere));
  // The reader alone: every seam vertex is welded, nothing else changes.
  MeshCleanReport report;
  const TriangleMesh raw = load_mesh(path, &report);
  EXPECT_EQ(raw.vertex_count(), sphere.vertex_count());
  EXPECT_GT(report.welded_exact, 0);
  EXPECT_EQ(report.open_edges, 0);
  expect_closed(load(path), signed_volume(sphere), 1e-9);
}

TEST_F(MessyMeshes, WeldingWithinTheToleranceOnly) {
  const TriangleMesh sphere = make_sphere(0.05, 2);
  MeshCleanReport near_report, far_report;
  // 1e-9 m on a 0.17 m diagonal is below kWeldTolerance (1e-6 of it); 1e-5 m is not.
  load_mesh(write("near.obj", seamed_obj(sphere, 1e-9)), &near_report);
  EXPECT_GT(near_report.welded_near, 0);
  EXPECT_EQ(near_report.open_edges, 0);
  load_mesh(write("far.obj", seamed_obj(sphere, 1e-5)), &far_report);
  EXPECT_EQ(far_report.welded_near, 0);
  EXPECT_GT(far_report.open_edges, 0);
}

TEST_F(MessyMeshes, PerCornerPlyAsciiAndBinaryLoadClosed) {
  const TriangleMesh mug = testing::make_mug(0.04, 0.1, 0.004, 32, 4);
  const double volume = signed_volume(mug);
  for (const bool binary : {false, true}) {
    const TriangleMesh mesh = load(write(binary ? "binary.ply" : "ascii.ply", per_corner_ply(mug, binary)));
    EXPECT_EQ(mesh.vertex_count(), mug.vertex_count()) << binary;
    expect_closed(mesh, volume, 1e-6 * volume);
  }
}

TEST_F(MessyMeshes, AnOpenScanIsClosedByRepairAndRefusedWithoutIt) {
  // A scanned bowl-side-up object: the top cap and two single triangles missing.
  const TriangleMesh sphere = make_sphere(0.05, 3);
  const TriangleMesh open = filtered(sphere, [&](std::int64_t t) {
    const std::int32_t* c = &sphere.triangles[3 * t];
    const double z = (sphere.vertices[3 * c[0] + 2] + sphere.vertices[3 * c[1] + 2] + sphere.vertices[3 * c[2] + 2]) / 3;
    return z < 0.045 && t != 100 && t != 700;
  });
  const std::string path = write("scan.obj", plain_obj(open));
  const TriangleMesh closed = load(path);
  EXPECT_EQ(count_open_edges(closed), 0);
  // The cap's patch is flat: the volume lies between the cut sphere's and the sphere's.
  EXPECT_LT(signed_volume(closed), signed_volume(sphere));
  EXPECT_GT(signed_volume(closed), 0.97 * signed_volume(sphere));
  EXPECT_THAT([&] { load(path, {{"repair", false}}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("mesh is not watertight")));
}

TEST_F(MessyMeshes, FlippedAndDuplicateFacesAreRepaired) {
  TriangleMesh cube = make_box(0.08, 0.06, 0.05);
  subdivide_mesh(cube, 2);
  TriangleMesh messy = cube;
  for (std::int64_t t = 0; t < cube.triangle_count(); t += 7) std::swap(messy.triangles[3 * t + 1], messy.triangles[3 * t + 2]);
  for (std::int64_t t = 0; t < cube.triangle_count(); t += 5) {
    messy.triangles.insert(messy.triangles.end(), cube.triangles.begin() + 3 * t, cube.triangles.begin() + 3 * t + 3);
    // and a copy wound the other way
    messy.triangles.insert(messy.triangles.end(), {cube.triangles[3 * t], cube.triangles[3 * t + 2], cube.triangles[3 * t + 1]});
  }
  MeshCleanReport report;
  const std::string path = write("messy.obj", plain_obj(messy));
  load_mesh(path, &report);
  EXPECT_EQ(report.duplicates, 2 * ((cube.triangle_count() + 4) / 5));
  EXPECT_EQ(report.flipped, (cube.triangle_count() + 6) / 7);
  const TriangleMesh mesh = load(path);
  EXPECT_EQ(mesh.triangle_count(), cube.triangle_count());
  expect_closed(mesh, 0.08 * 0.06 * 0.05, 1e-12);
}

TEST_F(MessyMeshes, SeveralPiecesAndACavityLoadAsOneSolid) {
  TriangleMesh a = make_sphere(0.03, 2), b = make_sphere(0.02, 2);
  translate_mesh(b, 0.07, 0, 0);
  const double two = signed_volume(a) + signed_volume(b);
  expect_closed(load(write("two.obj", plain_obj(testing::join(a, b)))), two, 1e-12);
  // A hollow ball written with both shells outward: the inner one becomes the cavity.
  TriangleMesh inner = make_sphere(0.02, 2);
  MeshCleanReport report;
  const TriangleMesh hollow = load_mesh(write("hollow.obj", plain_obj(testing::join(a, inner))), &report);
  EXPECT_EQ(report.components, 2);
  EXPECT_NEAR(signed_volume(hollow), signed_volume(a) - signed_volume(inner), 1e-12);
}

TEST_F(MessyMeshes, AMugWithACavityAndAHandleLoads) {
  const TriangleMesh mug = testing::make_mug();
  const TriangleMesh mesh = load(write("mug.obj", seamed_obj(mug)));
  expect_closed(mesh, signed_volume(mug), 1e-9);
}

TEST_F(MessyMeshes, MillimetreUnitsWarnAndSizeNormalizes) {
  TriangleMesh mug = testing::make_mug(0.04, 0.1, 0.004, 32, 4);
  scale_mesh(mug, 1000, 1000, 1000);  // written in millimetres
  const std::string path = write("mug_mm.obj", plain_obj(mug));
  EXPECT_THAT(size_warning(largest_side(load(path))), HasSubstr("millimetres? scale 0.001"));
  EXPECT_THAT(size_warning(12.0), HasSubstr("centimetres? scale 0.01"));
  EXPECT_THAT(size_warning(0.002), HasSubstr("too small"));
  EXPECT_EQ(size_warning(largest_side(load(path, {{"scale", 0.001}}))), "");
  EXPECT_NEAR(largest_side(load(path, {{"size", 0.12}})), 0.12, 1e-12);
}

TEST_F(MessyMeshes, Utf16ObjIsNamedAsSuch) {
  const std::string text = plain_obj(make_box(0.05, 0.05, 0.05));
  std::string with_mark = "\xFF\xFE", without_mark;
  for (char c : text) {
    with_mark += c, with_mark += '\0';
    without_mark += c, without_mark += '\0';
  }
  for (const auto& [name, data] : {std::pair{"marked.obj", with_mark}, std::pair{"unmarked.obj", without_mark}}) {
    const std::string path = write(name, data);
    EXPECT_THAT([&] { load_mesh(path); },
                ::testing::ThrowsMessage<Error>(::testing::AllOf(HasSubstr(path + ": the file is UTF-16"), HasSubstr("iconv"))));
  }
  // A UTF-8 byte-order mark is fine.
  expect_closed(load(write("bom.obj", "\xEF\xBB\xBF" + text)), 0.05 * 0.05 * 0.05, 1e-12);
}

TEST_F(MessyMeshes, APointCloudObjSaysItHasNoFaces) {
  const std::string path = write("cloud.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_THAT([&] { load_mesh(path); }, ::testing::ThrowsMessage<Error>(HasSubstr("no faces ('f' lines)")));
}

class MeshSets : public MessyMeshes {};

TEST_F(MeshSets, AFolderAManifestAndSizes) {
  write("set/b_box.obj", plain_obj(make_box(5, 4, 3)));  // centimetres
  write("set/a_ball.ply", per_corner_ply(make_sphere(3, 2), true));
  write("set/notes.txt", "not a mesh");
  const auto folder = registry_.create<ObjectSource>(
      nlohmann::json{{"type", "object.set"}, {"path", dir_ + "/set"}, {"scale", 0.01}, {"quiet", true},
                     {"decomposition", false}},
      "pipeline.json: object")->meshes();
  ASSERT_EQ(folder.size(), 2u);
  EXPECT_EQ(folder[0].name, "a_ball");
  EXPECT_NEAR(largest_side(folder[1]), 0.05, 1e-12);

  write("set.json", R"({"meshes": [{"path": "set/b_box.obj", "size": 0.1, "name": "crate"},
                                   {"path": "set/a_ball.ply", "scale": 0.02}]})");
  const auto listed = registry_.create<ObjectSource>(
      nlohmann::json{{"type", "object.set"}, {"path", dir_ + "/set.json"}, {"quiet", true}, {"decomposition", false}},
      "pipeline.json: object")->meshes();
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0].name, "crate");
  EXPECT_NEAR(largest_side(listed[0]), 0.1, 1e-12);
  EXPECT_NEAR(largest_side(listed[1]), 0.02 * largest_side(make_sphere(3, 2)), 1e-6);

  const auto sized = registry_.create<ObjectSource>(
      nlohmann::json{{"type", "object.set"}, {"path", dir_ + "/set"}, {"sizes", {0.06, 0.15}}, {"quiet", true},
                     {"decomposition", false}},
      "pipeline.json: object")->meshes();
  ASSERT_EQ(sized.size(), 4u);
  EXPECT_EQ(sized[1].name, "a_ball@0.15");
  EXPECT_NEAR(largest_side(sized[2]), 0.06, 1e-12);

  write("bad.json", R"({"meshes": [{"path": "set/b_box.obj", "scael": 2}]})");
  EXPECT_THAT([&] {
    registry_.create<ObjectSource>(nlohmann::json{{"type", "object.set"}, {"path", dir_ + "/bad.json"}}, "p: object");
  }, ::testing::ThrowsMessage<Error>(HasSubstr("bad.json: meshes[0]: unknown key 'scael'")));
}

}  // namespace
}  // namespace dexwrench::objects
