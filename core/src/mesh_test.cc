#include "dexwrench/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "dexwrench/error.h"
#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

// ---- meshes built by hand ------------------------------------------------------

// An axis-aligned box centred at the origin, 12 outward triangles.
TriangleMesh box(double sx, double sy, double sz) {
  TriangleMesh mesh;
  mesh.name = "box";
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.insert(mesh.vertices.end(), {(i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy,
                                               (i & 4 ? 0.5 : -0.5) * sz});
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads)
    mesh.triangles.insert(mesh.triangles.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  return mesh;
}

TriangleMesh unit_cube() { return box(1, 1, 1); }

// A UV sphere: poles plus `rings` latitude rings of `segments` points.
TriangleMesh uv_sphere(double r, int rings, int segments) {
  TriangleMesh mesh;
  mesh.vertices = {0, 0, -r};
  for (int k = 1; k <= rings; ++k) {
    const double theta = -kPi / 2 + kPi * k / (rings + 1);
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      mesh.vertices.insert(mesh.vertices.end(),
                           {r * std::cos(theta) * std::cos(phi),
                            r * std::cos(theta) * std::sin(phi), r * std::sin(theta)});
    }
  }
  mesh.vertices.insert(mesh.vertices.end(), {0, 0, r});
  const int top = rings * segments + 1;
  auto at = [&](int k, int j) { return 1 + k * segments + j % segments; };
  for (int j = 0; j < segments; ++j) {
    mesh.triangles.insert(mesh.triangles.end(), {0, at(0, j + 1), at(0, j)});
    mesh.triangles.insert(mesh.triangles.end(), {at(rings - 1, j), at(rings - 1, j + 1), top});
    for (int k = 0; k + 1 < rings; ++k) {
      mesh.triangles.insert(mesh.triangles.end(), {at(k, j), at(k, j + 1), at(k + 1, j + 1),
                                                   at(k, j), at(k + 1, j + 1), at(k + 1, j)});
    }
  }
  return mesh;
}

TriangleMesh flipped(TriangleMesh mesh) {
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
    std::swap(mesh.triangles[t + 1], mesh.triangles[t + 2]);
  }
  return mesh;
}

// ---- geometry --------------------------------------------------------------------

TEST(MeshGeometry, UnitCubeAreaVolumeAndDiagonal) {
  const TriangleMesh cube = unit_cube();
  EXPECT_NEAR(surface_area(cube), 6.0, 1e-12);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  EXPECT_NEAR(bounding_diagonal(cube), std::sqrt(3.0), 1e-12);
}

TEST(MeshGeometry, VolumeDoesNotDependOnTheOrigin) {
  TriangleMesh cube = unit_cube();
  for (std::size_t i = 0; i < cube.vertices.size(); ++i) cube.vertices[i] += 10.0 + i % 3;
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-9);
  EXPECT_NEAR(surface_area(cube), 6.0, 1e-9);
}

TEST(MeshGeometry, SphereApproximationApproachesAnalyticValues) {
  const double r = 0.05;
  const TriangleMesh sphere = uv_sphere(r, 63, 128);
  EXPECT_NEAR(surface_area(sphere) / (4 * kPi * r * r), 1.0, 2e-3);
  EXPECT_NEAR(signed_volume(sphere) / (4.0 / 3.0 * kPi * r * r * r), 1.0, 2e-3);
  EXPECT_NEAR(bounding_diagonal(sphere), 2 * r * std::sqrt(3.0), 1e-3 * r);
}

TEST(MeshGeometry, InvertedMeshHasNegativeVolume) {
  EXPECT_NEAR(signed_volume(flipped(unit_cube())), -1.0, 1e-12);
}

// ---- watertightness and orientation ---------------------------------------------

TEST(MeshWatertight, ClosedMeshesAreWatertight) {
  EXPECT_TRUE(is_watertight(unit_cube()));
  EXPECT_TRUE(is_watertight(uv_sphere(1, 5, 8)));
  EXPECT_TRUE(is_watertight(flipped(unit_cube())));
}

TEST(MeshWatertight, RemovingATriangleOpensTheMesh) {
  TriangleMesh cube = unit_cube();
  cube.triangles.resize(cube.triangles.size() - 3);
  EXPECT_FALSE(is_watertight(cube));
}

TEST(MeshWatertight, InconsistentWindingIsNotWatertight) {
  TriangleMesh cube = unit_cube();
  std::swap(cube.triangles[1], cube.triangles[2]);  // flip one triangle only
  EXPECT_FALSE(is_watertight(cube));
}

TEST(MeshWatertight, EmptyMeshIsNotWatertight) { EXPECT_FALSE(is_watertight(TriangleMesh{})); }

TEST(MeshOrient, FlipsAnInvertedMesh) {
  TriangleMesh cube = flipped(unit_cube());
  orient_outward(cube);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  EXPECT_EQ(cube.triangles, unit_cube().triangles);
}

TEST(MeshOrient, KeepsAnOutwardMesh) {
  TriangleMesh cube = unit_cube();
  orient_outward(cube);
  EXPECT_EQ(cube.triangles, unit_cube().triangles);
}

// ---- checks --------------------------------------------------------------------------

TEST(MeshCheck, AcceptsAGoodMesh) { EXPECT_NO_THROW(check_mesh(unit_cube(), "cube")); }

TEST(MeshCheck, RejectsBadMeshesNamingWhere) {
  TriangleMesh out_of_range = unit_cube();
  out_of_range.triangles[4] = 8;
  EXPECT_THAT([&] { check_mesh(out_of_range, "thing.obj"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("thing.obj: triangle 1 uses vertex 8")));

  TriangleMesh not_finite = unit_cube();
  not_finite.vertices[7] = std::nan("");
  EXPECT_THAT([&] { check_mesh(not_finite, "thing.obj"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("thing.obj: vertex 2 has a non-finite")));

  EXPECT_THAT([&] { check_mesh(TriangleMesh{}, "empty.obj"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("empty.obj: no triangles")));
}

// ---- surface sampling --------------------------------------------------------------

TEST(MeshSample, PointsLieOnTheSurfaceWithUnitInwardNormals) {
  const TriangleMesh cube = unit_cube();
  const SurfaceSamples samples = sample_surface(cube, 2000, 7);
  ASSERT_EQ(samples.points.size(), 3u * 2000);
  ASSERT_EQ(samples.normals.size(), 3u * 2000);
  for (int i = 0; i < 2000; ++i) {
    const double* p = &samples.points[3 * i];
    const double* n = &samples.normals[3 * i];
    // On the cube: inside the box and on one of its faces.
    double largest = 0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(p[k]), 0.5 + 1e-12);
      largest = std::max(largest, std::abs(p[k]));
    }
    EXPECT_NEAR(largest, 0.5, 1e-12);
    // Unit, and pointing at the centroid (the origin) for a convex mesh.
    EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-12);
    EXPECT_GT(-(n[0] * p[0] + n[1] * p[1] + n[2] * p[2]), 0.0);
  }
}

TEST(MeshSample, PointsLieOnASphereWithInwardNormals) {
  const TriangleMesh sphere = uv_sphere(0.1, 15, 32);
  const SurfaceSamples samples = sample_surface(sphere, 500, 1);
  for (int i = 0; i < 500; ++i) {
    const double* p = &samples.points[3 * i];
    const double* n = &samples.normals[3 * i];
    const double radius = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    EXPECT_LE(radius, 0.1 + 1e-12);
    EXPECT_GE(radius, 0.1 * std::cos(kPi / 16));  // not deeper than the flattest facet
    EXPECT_LT(n[0] * p[0] + n[1] * p[1] + n[2] * p[2], 0.0);
  }
}

TEST(MeshSample, TrianglesAreChosenByArea) {
  // A 1 x 1 x 10 box: the four long faces hold 40 of the 42 square units.
  const TriangleMesh bar = box(1, 1, 10);
  const int count = 20000;
  const SurfaceSamples samples = sample_surface(bar, count, 3);
  int on_long_faces = 0, on_plus_x = 0;
  for (int i = 0; i < count; ++i) {
    const double* p = &samples.points[3 * i];
    if (std::abs(std::abs(p[2]) - 5.0) > 1e-9) ++on_long_faces;
    if (std::abs(p[0] - 0.5) < 1e-12) ++on_plus_x;
  }
  EXPECT_NEAR(on_long_faces / double(count), 40.0 / 42.0, 0.01);
  EXPECT_NEAR(on_plus_x / double(count), 10.0 / 42.0, 0.01);
}

TEST(MeshSample, SameSeedSameSamplesOtherSeedOtherSamples) {
  const TriangleMesh cube = unit_cube();
  const SurfaceSamples a = sample_surface(cube, 100, 42);
  const SurfaceSamples b = sample_surface(cube, 100, 42);
  const SurfaceSamples c = sample_surface(cube, 100, 43);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_NE(a.points, c.points);
}

TEST(MeshSample, SkipsZeroAreaTrianglesAndHandlesZeroCount) {
  TriangleMesh cube = unit_cube();
  cube.triangles.insert(cube.triangles.end(), {0, 1, 1});  // degenerate: never sampled
  const SurfaceSamples samples = sample_surface(cube, 1000, 5);
  for (double x : samples.normals) EXPECT_TRUE(std::isfinite(x));
  EXPECT_TRUE(sample_surface(cube, 0, 5).points.empty());
  EXPECT_THROW(sample_surface(cube, -1, 5), Error);
}

// ---- loaders ---------------------------------------------------------------------------

// Little-endian bytes of a value, for writing binary files.
template <class T>
std::string bytes_of(T value) {
  std::string out(sizeof(T), '\0');
  std::memcpy(out.data(), &value, sizeof(T));  // the test machines are little-endian
  return out;
}

void expect_unit_cube(const TriangleMesh& mesh) {
  EXPECT_EQ(mesh.vertex_count(), 8);
  EXPECT_EQ(mesh.triangle_count(), 12);
  EXPECT_TRUE(is_watertight(mesh));
  EXPECT_NEAR(signed_volume(mesh), 1.0, 1e-6);
  EXPECT_NEAR(surface_area(mesh), 6.0, 1e-6);
}

class MeshIo : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string write(const std::string& name, const std::string& content) const {
    testing::write_text(path(name), content);
    return path(name);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_ = testing::make_temp_dir("dexwrench-mesh-io");
};

// The unit cube's vertices as "PREFIX x y z SUFFIX" lines.
std::string cube_vertex_lines(const std::string& prefix, const std::string& suffix = "") {
  const TriangleMesh cube = unit_cube();
  std::string text;
  for (int v = 0; v < 8; ++v) {
    text += prefix + std::to_string(cube.vertices[3 * v]) + " " +
            std::to_string(cube.vertices[3 * v + 1]) + " " +
            std::to_string(cube.vertices[3 * v + 2]) + suffix + "\n";
  }
  return text;
}

TEST_F(MeshIo, ReadsObjWithCommentsSlashFormsNegativeIndicesAndPolygons) {
  const std::string text = "# a cube\r\nmtllib cube.mtl\no cube\n" + cube_vertex_lines("v ") +
                           "vn 0 0 1\nvt 0 0\n"
                           "f 1 3 4 2   # -z as one quad\n"
                           "f 5/1 6/1 8/1 7/1\n"                      // +z with texture indices
                           "f 1//1 2//1 6//1\nf 1/1/1 6/1/1 5/1/1\n"  // -y as triangles
                           "f -6 -2 -1 -5\n"                          // +y with negative indices
                           "f 1 5 7 3\n"
                           "f 2 4 8 6\n";
  const TriangleMesh mesh = load_mesh(write("cube.obj", text));
  EXPECT_EQ(mesh.name, "cube");
  expect_unit_cube(mesh);
}

TEST_F(MeshIo, RoundTripsBinaryStl) {
  const TriangleMesh cube = unit_cube();
  std::string data(80, ' ');
  data.replace(0, 5, "solid");  // some writers do this; the size test must still win
  data += bytes_of<std::uint32_t>(12);
  for (int t = 0; t < 12; ++t) {
    for (int k = 0; k < 3; ++k) data += bytes_of<float>(0);  // normal, unused
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        data +=
            bytes_of<float>(static_cast<float>(cube.vertices[3 * cube.triangles[3 * t + c] + k]));
      }
    }
    data += bytes_of<std::uint16_t>(0);
  }
  const TriangleMesh mesh = load_mesh(write("cube.stl", data));
  EXPECT_EQ(mesh.name, "cube");
  expect_unit_cube(mesh);
}

TEST_F(MeshIo, RoundTripsAsciiStlMergingVertices) {
  const TriangleMesh cube = unit_cube();
  std::string text = "solid cube\n";
  for (int t = 0; t < 12; ++t) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (int c = 0; c < 3; ++c) {
      const double* p = &cube.vertices[3 * cube.triangles[3 * t + c]];
      text += "      vertex " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
              std::to_string(p[2]) + "\n";
    }
    text += "    endloop\n  endfacet\n";
  }
  text += "endsolid cube\n";
  expect_unit_cube(load_mesh(write("cube.STL", text)));
}

TEST_F(MeshIo, RoundTripsAsciiPly) {
  // A colour after each position (skipped), quads as faces.
  const std::string text =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 8\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "element face 6\nproperty list uchar int vertex_indices\nend_header\n" +
      cube_vertex_lines("", " 255") +
      "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
  expect_unit_cube(load_mesh(write("cube.ply", text)));
}

TEST_F(MeshIo, RoundTripsBinaryPlyWithFloatsAndDoubles) {
  const TriangleMesh cube = unit_cube();
  for (const bool use_double : {false, true}) {
    const std::string type = use_double ? "double" : "float";
    std::string data =
        "ply\nformat binary_little_endian 1.0\nelement vertex 8\n"
        "property " +
        type + " x\nproperty " + type + " y\nproperty " + type +
        " z\nproperty float confidence\n"
        "element face 12\nproperty uchar flags\n"
        "property list uchar " +
        std::string(use_double ? "uint" : "int") +
        " vertex_indices\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    for (int v = 0; v < 8; ++v) {
      for (int k = 0; k < 3; ++k) {
        const double x = cube.vertices[3 * v + k];
        data += use_double ? bytes_of<double>(x) : bytes_of<float>(static_cast<float>(x));
      }
      data += bytes_of<float>(0.5f);
    }
    for (int t = 0; t < 12; ++t) {
      data += bytes_of<std::uint8_t>(7) + bytes_of<std::uint8_t>(3);
      for (int c = 0; c < 3; ++c) data += bytes_of<std::int32_t>(cube.triangles[3 * t + c]);
    }
    data += bytes_of<std::int32_t>(0) + bytes_of<std::int32_t>(1);
    expect_unit_cube(load_mesh(write("cube_" + type + ".ply", data)));
  }
}

TEST_F(MeshIo, MissingFileNamesIt) {
  EXPECT_THAT([&] { load_mesh(path("nope.obj")); },
              ::testing::ThrowsMessage<Error>(HasSubstr(path("nope.obj") + ": no such file")));
}

TEST_F(MeshIo, UnsupportedExtensionNamesItAndTheChoices) {
  EXPECT_THAT([&] { load_mesh(write("points.xyz", "1 2 3\n")); },
              ::testing::ThrowsMessage<Error>(HasSubstr(
                  "points.xyz: unsupported extension '.xyz' (expected .obj, .stl or .ply)")));
}

TEST_F(MeshIo, BadObjLinesNameFileAndLine) {
  const std::string bad_vertex = write("bad_vertex.obj", "v 0 0 0\nv 1 0 0\n\n# x\nv 1 2\n");
  EXPECT_THAT(
      [&] { load_mesh(bad_vertex); },
      ::testing::ThrowsMessage<Error>(HasSubstr(bad_vertex + ": line 5: expected 3 coordinates")));

  const std::string bad_number = write("bad_number.obj", "v 0 0 zero\n");
  EXPECT_THAT(
      [&] { load_mesh(bad_number); },
      ::testing::ThrowsMessage<Error>(HasSubstr("bad_number.obj: line 1: expected 3 coordinates")));

  // A binary file read as text: its bytes are named, not printed raw, and a long token is cut.
  const std::string binary_bytes =
      write("binary_bytes.obj", std::string("v 0 0 0\xD9\x01") + std::string(60, 'x') + "\n");
  EXPECT_THAT([&] { load_mesh(binary_bytes); },
              ::testing::ThrowsMessage<Error>(HasSubstr("binary_bytes.obj: line 1: expected 3 coordinates, got '0\\xD9\\x01" +
                                                        std::string(37, 'x') + "'...")));

  const std::string bad_index = write("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_THAT([&] { load_mesh(bad_index); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr("bad_index.obj: line 4: vertex index 4 out of range")));

  const std::string no_faces = write("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_THAT([&] { load_mesh(no_faces); },
              ::testing::ThrowsMessage<Error>(HasSubstr(no_faces + ": no faces")));
}

TEST_F(MeshIo, BadStlAndPlyFilesNameTheFile) {
  const std::string short_stl = write(
      "short.stl", std::string(80, '\0') + bytes_of<std::uint32_t>(2) + std::string(50, '\0'));
  EXPECT_THAT([&] { load_mesh(short_stl); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr(short_stl + ": binary STL header says 2 triangles")));

  const std::string open_facet = write("open.stl",
                                       "solid x\nfacet normal 0 0 1\nouter loop\n"
                                       "vertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n");
  EXPECT_THAT(
      [&] { load_mesh(open_facet); },
      ::testing::ThrowsMessage<Error>(HasSubstr("open.stl: line 6: a facet has 2 vertices")));

  const std::string truncated = write("truncated.ply",
                                      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                      "property float x\nproperty float y\nproperty float z\n"
                                      "end_header\n" +
                                          bytes_of<float>(1) + bytes_of<float>(2));
  EXPECT_THAT([&] { load_mesh(truncated); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr("truncated.ply: unexpected end of file in element 'vertex'")));

  const std::string big_endian =
      write("big.ply", "ply\nformat binary_big_endian 1.0\nend_header\n");
  EXPECT_THAT(
      [&] { load_mesh(big_endian); },
      ::testing::ThrowsMessage<Error>(HasSubstr("big.ply: line 2: unsupported PLY format")));

  const std::string short_ascii =
      write("short_ascii.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n0 0\n");
  EXPECT_THAT(
      [&] { load_mesh(short_ascii); },
      ::testing::ThrowsMessage<Error>(HasSubstr("short_ascii.ply: line 8: too few values")));

  // An element without properties: its items take no bytes, so its count must not be looped.
  const std::string empty_items =
      write("empty_items.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 0\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "element junk 4000000000000000000\nend_header\n");
  EXPECT_THAT([&] { load_mesh(empty_items); },
              ::testing::ThrowsMessage<Error>(HasSubstr(
                  "empty_items.ply: PLY element 'junk' has 4000000000000000000 items but no properties")));
}

}  // namespace
}  // namespace dexwrench
