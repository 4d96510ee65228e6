// Formats read through assimp (mesh_import.h), from small files the tests write: an ASCII
// glTF with an embedded base64 buffer, a COLLADA file in centimetres, bad files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/object_source.h"
#include "dexwrench/registry.h"
#include "mesh_import.h"
#include "object_mesh.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_objects(Registry& registry);
}

namespace dexwrench::objects {
namespace {

using ::testing::HasSubstr;

std::string base64(const std::string& bytes) {
  static const char* const kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

// A box of sides `size` centred at the origin as exporters write it: four vertices per face
// (each face its own normals), two triangles per face, wound outward.
void box_faces(const std::array<double, 3>& size, std::vector<float>& positions, std::vector<std::uint16_t>& indices) {
  for (int k = 0; k < 3; ++k)
    for (const double sign : {1.0, -1.0}) {
      const int u = (k + 1) % 3, w = (k + 2) % 3;
      const auto base = static_cast<std::uint16_t>(positions.size() / 3);
      for (const auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        std::array<double, 3> p{};
        p[k] = sign * size[k] / 2, p[u] = a * size[u] / 2, p[w] = b * size[w] / 2;
        positions.insert(positions.end(), {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])});
      }
      // (u, w) counter-clockwise about +k: reversed on the face that looks along -k.
      const std::array<int, 6> order = sign > 0 ? std::array<int, 6>{0, 1, 2, 0, 2, 3} : std::array<int, 6>{0, 2, 1, 0, 3, 2};
      for (const int i : order) indices.push_back(static_cast<std::uint16_t>(base + i));
    }
}

// The box as an ASCII glTF 2.0 with its buffer embedded (base64), placed by its node at
// `translation`.
std::string box_gltf(const std::array<double, 3>& size, const std::array<double, 3>& translation) {
  std::vector<float> positions;
  std::vector<std::uint16_t> indices;
  box_faces(size, positions, indices);
  std::string bytes(reinterpret_cast<const char*>(positions.data()), positions.size() * sizeof(float));
  bytes.append(reinterpret_cast<const char*>(indices.data()), indices.size() * sizeof(std::uint16_t));
  const std::size_t position_bytes = positions.size() * sizeof(float);
  const nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"translation", translation}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}}}}}},
      {"buffers", {{{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(bytes)}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", position_bytes}, {"target", 34962}},
        {{"buffer", 0}, {"byteOffset", position_bytes}, {"byteLength", bytes.size() - position_bytes}, {"target", 34963}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", positions.size() / 3}, {"type", "VEC3"},
         {"min", {-size[0] / 2, -size[1] / 2, -size[2] / 2}}, {"max", {size[0] / 2, size[1] / 2, size[2] / 2}}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", indices.size()}, {"type", "SCALAR"}}}}};
  return gltf.dump(1);
}

// The box as COLLADA text in centimetres (<unit meter="0.01">), Z up, one vertex per face corner.
std::string box_dae_cm(const std::array<double, 3>& size_cm) {
  std::vector<float> positions;
  std::vector<std::uint16_t> indices;
  box_faces(size_cm, positions, indices);
  std::string floats, p;
  for (const float x : positions) floats += std::to_string(x) + " ";
  for (const std::uint16_t i : indices) p += std::to_string(i) + " ";
  const std::string n = std::to_string(positions.size() / 3);
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="box" name="box"><mesh>
      <source id="box-positions">
        <float_array id="box-positions-array" count=")" + std::to_string(positions.size()) + R"(">)" + floats +
         R"(</float_array>
        <technique_common><accessor source="#box-positions-array" count=")" + n + R"(" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="box-vertices"><input semantic="POSITION" source="#box-positions"/></vertices>
      <triangles count=")" + std::to_string(indices.size() / 3) + R"("><input semantic="VERTEX" source="#box-vertices" offset="0"/><p>)" +
         p + R"(</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="box-node"><instance_geometry url="#box"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

class MeshImport : public ::testing::Test {
 protected:
  MeshImport() { plugins::register_objects(registry_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) const {
    testing::write_text(dir_ + "/" + name, content);
    return dir_ + "/" + name;
  }
  std::vector<TriangleMesh> load(const std::string& type, const std::string& path) const {
    const nlohmann::json keys = {{"type", type}, {"path", path}, {"decomposition", false}, {"quiet", true}};
    return registry_.create<ObjectSource>(keys, "pipeline.json: object")->meshes();
  }
  static std::array<double, 6> bounds(const TriangleMesh& mesh) {
    std::array<double, 6> b = {1e9, 1e9, 1e9, -1e9, -1e9, -1e9};
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      b[i % 3] = std::min(b[i % 3], mesh.vertices[i]);
      b[3 + i % 3] = std::max(b[3 + i % 3], mesh.vertices[i]);
    }
    return b;
  }
  Registry registry_;
  std::string dir_ = testing::make_temp_dir("dexwrench-import");
};

TEST_F(MeshImport, AGltfWithAnEmbeddedBufferLoadsWeldedAndClosed) {
  if (!assimp_available()) GTEST_SKIP() << "this build has no assimp";
  const std::string path = write("box.gltf", box_gltf({0.1, 0.06, 0.04}, {0.5, 0, 0}));
  // The reader: 24 vertices (4 per face) welded to the box's 8 corners.
  MeshCleanReport report;
  const TriangleMesh raw = read_mesh_file(path, &report);
  EXPECT_EQ(raw.name, "box");
  EXPECT_EQ(raw.vertex_count(), 8);
  EXPECT_EQ(raw.triangle_count(), 12);
  EXPECT_EQ(report.welded_exact, 16);
  EXPECT_EQ(report.open_edges, 0);
  // object.mesh: closed, outward, placed by the node's translation.
  const TriangleMesh mesh = load("object.mesh", path).at(0);
  EXPECT_EQ(count_open_edges(mesh), 0);
  EXPECT_NEAR(signed_volume(mesh), 0.1 * 0.06 * 0.04, 1e-9);
  const auto b = bounds(mesh);
  EXPECT_NEAR(b[0], 0.45, 1e-6);
  EXPECT_NEAR(b[3], 0.55, 1e-6);
  EXPECT_NEAR(b[5] - b[2], 0.04, 1e-6);
}

TEST_F(MeshImport, ACOLLADAFileInCentimetresComesInMetresOnItsOwnAxes) {
  if (!assimp_available()) GTEST_SKIP() << "this build has no assimp";
  const TriangleMesh mesh = load("object.mesh", write("box.dae", box_dae_cm({10, 6, 4}))).at(0);
  EXPECT_EQ(count_open_edges(mesh), 0);
  EXPECT_NEAR(signed_volume(mesh), 0.1 * 0.06 * 0.04, 1e-8);
  const auto b = bounds(mesh);
  EXPECT_NEAR(b[3] - b[0], 0.10, 1e-6);
  EXPECT_NEAR(b[4] - b[1], 0.06, 1e-6);  // z stays z: the up axis is not applied
  EXPECT_NEAR(b[5] - b[2], 0.04, 1e-6);
}

TEST_F(MeshImport, AFolderSetTakesTheCommonFormats) {
  if (!assimp_available()) GTEST_SKIP() << "this build has no assimp";
  write("a.gltf", box_gltf({0.1, 0.06, 0.04}, {0, 0, 0}));
  write("b.dae", box_dae_cm({8, 8, 8}));
  write("notes.txt", "not a mesh");
  const auto meshes = load("object.set", dir_);
  ASSERT_EQ(meshes.size(), 2u);
  EXPECT_EQ(meshes[0].name, "a");
  EXPECT_EQ(meshes[1].name, "b");
}

TEST_F(MeshImport, ImportedMeshesTakeTheSameRepairAndScale) {
  if (!assimp_available()) GTEST_SKIP() << "this build has no assimp";
  // The box without its last face (a hole) and at twice the size: closed by the repair.
  std::string text = box_gltf({0.1, 0.06, 0.04}, {0, 0, 0});
  nlohmann::json gltf = nlohmann::json::parse(text);
  gltf["accessors"][1]["count"] = 30;
  const std::string path = write("open.gltf", gltf.dump());
  const nlohmann::json keys = {{"type", "object.mesh"}, {"path", path}, {"scale", 2}, {"decomposition", false}, {"quiet", true}};
  const TriangleMesh mesh = registry_.create<ObjectSource>(keys, "pipeline.json: object")->meshes().at(0);
  EXPECT_EQ(count_open_edges(mesh), 0);
  EXPECT_NEAR(signed_volume(mesh), 8 * 0.1 * 0.06 * 0.04, 1e-8);
  // repair: false refuses it, as it refuses an open OBJ.
  nlohmann::json strict = keys;
  strict["repair"] = false;
  EXPECT_THAT([&] { registry_.create<ObjectSource>(strict, "pipeline.json: object"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr(path), HasSubstr("not watertight"))));
}

TEST_F(MeshImport, BadFilesNameThemselves) {
  const std::string broken = write("broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ {");
  if (!assimp_available()) {
    // Without assimp the message says what the build lacks.
    EXPECT_THAT([&] { load("object.mesh", broken); },
                ::testing::ThrowsMessage<Error>(AllOf(HasSubstr(broken), HasSubstr("lacks"), HasSubstr("assimp"))));
    return;
  }
  EXPECT_THAT([&] { load("object.mesh", broken); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr(broken), HasSubstr("cannot read it (assimp:"))));
  const std::string unknown = write("shape.xyzw", "1 2 3\n");
  EXPECT_THAT([&] { load("object.mesh", unknown); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr(unknown), HasSubstr("unsupported extension '.xyzw'"))));
  EXPECT_THAT([&] { load("object.mesh", dir_ + "/missing.glb"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("missing.glb: no such file")));
}

}  // namespace
}  // namespace dexwrench::objects
