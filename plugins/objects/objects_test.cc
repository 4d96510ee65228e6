#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/object_source.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "procedural_objects.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_objects(Registry& registry);
}

namespace dexwrench::objects {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

double largest_side(const TriangleMesh& mesh) {
  const auto size = bounding_box_size(mesh);
  return std::max({size[0], size[1], size[2]});
}

std::string family_of(const TriangleMesh& mesh) {
  return mesh.name.substr(0, mesh.name.rfind('_'));
}

// Closed, outward and sensible, whatever the shape.
void expect_closed_outward(const TriangleMesh& mesh) {
  SCOPED_TRACE(mesh.name);
  EXPECT_NO_THROW(check_mesh(mesh, mesh.name));
  EXPECT_TRUE(is_watertight(mesh));
  EXPECT_GT(signed_volume(mesh), 0.0);
}

// ---- the procedural set ---------------------------------------------------------

TEST(ProceduralObjects, DefaultSetIsClosedOutwardCentredAndInTheSizeRange) {
  const auto objects = make_procedural_objects(49, 0, 0.03, 0.15);
  ASSERT_EQ(objects.size(), 49u);
  std::set<std::string> names;
  for (const TriangleMesh& mesh : objects) {
    SCOPED_TRACE(mesh.name);
    expect_closed_outward(mesh);
    EXPECT_GE(largest_side(mesh), 0.03 - 1e-12);
    EXPECT_LE(largest_side(mesh), 0.15 + 1e-12);
    EXPECT_GE(mesh.triangle_count(), 200);
    EXPECT_LE(mesh.triangle_count(), 2500);
    const auto centroid = volume_centroid(mesh);
    EXPECT_LT(std::hypot(centroid[0], centroid[1], centroid[2]), 1e-9);
    names.insert(mesh.name);
  }
  EXPECT_EQ(names.size(), 49u);
  EXPECT_EQ(objects[0].name, "box_00");
  EXPECT_EQ(objects[48].name, "polytope_48");
}

TEST(ProceduralObjects, EveryFamilyIsInTheDefaultSetAndInAnySetOfSeven) {
  const std::set<std::string> all(std::begin(kShapeFamilies), std::end(kShapeFamilies));
  ASSERT_EQ(all.size(), 7u);
  for (const int count : {7, 49}) {
    std::set<std::string> seen;
    for (const TriangleMesh& mesh : make_procedural_objects(count, 5, 0.03, 0.15)) {
      seen.insert(family_of(mesh));
    }
    EXPECT_EQ(seen, all) << count;
  }
}

TEST(ProceduralObjects, SizesSpreadOverTheRange) {
  const auto objects = make_procedural_objects(200, 1, 0.05, 0.10);
  double smallest = 1, largest = 0;
  for (const TriangleMesh& mesh : objects) {
    smallest = std::min(smallest, largest_side(mesh));
    largest = std::max(largest, largest_side(mesh));
  }
  EXPECT_LT(smallest, 0.055);
  EXPECT_GT(largest, 0.095);
  EXPECT_EQ(objects[100].name, "sphere_100");  // names widen with the count
}

TEST(ProceduralObjects, SameSeedSameMeshesOtherSeedOtherMeshes) {
  const auto a = make_procedural_objects(14, 9, 0.03, 0.15);
  const auto b = make_procedural_objects(14, 9, 0.03, 0.15);
  const auto c = make_procedural_objects(14, 10, 0.03, 0.15);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].vertices, b[i].vertices);
    EXPECT_EQ(a[i].triangles, b[i].triangles);
    EXPECT_NE(a[i].vertices, c[i].vertices) << a[i].name;
  }
}

TEST(ProceduralObjects, ObjectsDoNotDependOnTheCount) {
  const auto few = make_procedural_objects(7, 3, 0.03, 0.15);
  const auto many = make_procedural_objects(49, 3, 0.03, 0.15);
  for (std::size_t i = 0; i < few.size(); ++i) EXPECT_EQ(few[i].vertices, many[i].vertices);
}

TEST(ProceduralObjects, SuperquadricsAreRoundedAndPinchedInTurn) {
  // A rounded box fills more of its bounding box than an ellipsoid (pi/6); a diamond less.
  const auto objects = make_procedural_objects(14, 0, 0.03, 0.15);
  auto fill = [](const TriangleMesh& mesh) {
    const auto size = bounding_box_size(mesh);
    return signed_volume(mesh) / (size[0] * size[1] * size[2]);
  };
  ASSERT_EQ(family_of(objects[4]), "superquadric");
  EXPECT_GT(fill(objects[4]), kPi / 6);
  EXPECT_LT(fill(objects[11]), kPi / 6);
}

TEST(ProceduralObjects, RejectsBadArguments) {
  EXPECT_THAT([] { make_procedural_objects(3, 0, 0.2, 0.1); },
              ::testing::ThrowsMessage<Error>(HasSubstr("max_size")));
  EXPECT_THAT([] { make_procedural_objects(3, 0, 0.0, 0.1); },
              ::testing::ThrowsMessage<Error>(HasSubstr("min_size")));
}

// ---- the shape makers ------------------------------------------------------------

TEST(ProceduralShapes, BoxIsExact) {
  TriangleMesh box = make_box(0.1, 0.2, 0.3);
  expect_closed_outward(box);
  EXPECT_NEAR(signed_volume(box), 0.006, 1e-15);
  EXPECT_NEAR(surface_area(box), 2 * (0.02 + 0.03 + 0.06), 1e-15);
  subdivide_mesh(box, 2);
  expect_closed_outward(box);
  EXPECT_EQ(box.triangle_count(), 12 * 16);
  EXPECT_NEAR(signed_volume(box), 0.006, 1e-15);
}

TEST(ProceduralShapes, CylinderMatchesItsInscribedPrism) {
  const int segments = 24;
  const TriangleMesh cylinder = make_cylinder(0.02, 0.1, segments);
  expect_closed_outward(cylinder);
  const double prism = 0.5 * segments * 0.02 * 0.02 * std::sin(2 * kPi / segments) * 0.1;
  EXPECT_NEAR(signed_volume(cylinder), prism, 1e-12);
  const auto size = bounding_box_size(cylinder);
  EXPECT_NEAR(size[2], 0.1, 1e-15);
}

TEST(ProceduralShapes, SphereCapsuleAndTorusApproachAnalyticVolumes) {
  const TriangleMesh sphere = make_sphere(0.05, 3);
  expect_closed_outward(sphere);
  EXPECT_EQ(sphere.triangle_count(), 1280);
  EXPECT_NEAR(signed_volume(sphere) / (4.0 / 3 * kPi * std::pow(0.05, 3)), 1.0, 0.02);

  const TriangleMesh capsule = make_capsule(0.02, 0.06, 32);
  expect_closed_outward(capsule);
  const double capsule_volume = kPi * 0.02 * 0.02 * 0.06 + 4.0 / 3 * kPi * std::pow(0.02, 3);
  EXPECT_NEAR(signed_volume(capsule) / capsule_volume, 1.0, 0.02);
  EXPECT_NEAR(bounding_box_size(capsule)[2], 0.1, 1e-12);
  expect_closed_outward(make_capsule(0.02, 0.0, 8));  // a sphere made of two halves

  const TriangleMesh torus = make_torus(0.04, 0.01, 48, 24);
  expect_closed_outward(torus);
  EXPECT_NEAR(signed_volume(torus) / (2 * kPi * kPi * 0.04 * 0.01 * 0.01), 1.0, 0.02);
}

TEST(ProceduralShapes, SuperquadricWithUnitExponentsIsAnEllipsoid) {
  const TriangleMesh ellipsoid = make_superquadric(0.03, 0.02, 0.01, 1.0, 1.0, 64);
  expect_closed_outward(ellipsoid);
  EXPECT_NEAR(signed_volume(ellipsoid) / (4.0 / 3 * kPi * 0.03 * 0.02 * 0.01), 1.0, 0.01);
  for (const double e : {0.1, 0.5, 2.0, 3.0})
    expect_closed_outward(make_superquadric(1, 2, 3, e, e, 16));
}

TEST(ProceduralShapes, RevolutionRejectsAProfileOffTheAxis) {
  EXPECT_THAT(
      [] {
        make_revolution({{0.1, 0}, {0.1, 1}, {0, 1}}, 8);
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("radius 0")));
}

TEST(ProceduralShapes, ConvexHullOfACubeWithInnerPointsIsTheCube) {
  std::vector<double> points = {0.1, 0.2, 0.3, 0.5, 0.5, 0.5, 0.5, 0.5, 0.0};  // inside, on a face
  for (int i = 0; i < 8; ++i)
    points.insert(points.end(), {double(i & 1), double(i >> 1 & 1), double(i >> 2 & 1)});
  const TriangleMesh hull = make_convex_hull(points);
  expect_closed_outward(hull);
  EXPECT_EQ(hull.vertex_count(), 8);
  EXPECT_EQ(hull.triangle_count(), 12);
  EXPECT_NEAR(signed_volume(hull), 1.0, 1e-12);
}

TEST(ProceduralShapes, ConvexHullOfRandomPointsContainsThemAll) {
  Rng rng(11);
  std::vector<double> points;
  for (int i = 0; i < 300; ++i)
    points.insert(points.end(), {rng.normal(), rng.normal(), 0.3 * rng.normal()});
  const TriangleMesh hull = make_convex_hull(points);
  expect_closed_outward(hull);
  // Every input point is behind (or on) every face.
  for (std::int64_t t = 0; t < hull.triangle_count(); ++t) {
    const double* a = &hull.vertices[3 * hull.triangles[3 * t]];
    const double* b = &hull.vertices[3 * hull.triangles[3 * t + 1]];
    const double* c = &hull.vertices[3 * hull.triangles[3 * t + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    for (std::size_t i = 0; i < points.size(); i += 3) {
      const double d =
          n[0] * (points[i] - a[0]) + n[1] * (points[i + 1] - a[1]) + n[2] * (points[i + 2] - a[2]);
      ASSERT_LE(d, 1e-9);
    }
  }
}

TEST(ProceduralShapes, ConvexHullRejectsFlatPointSets) {
  EXPECT_THAT(
      [] {
        make_convex_hull({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0.5, 0.2, 0});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("do not span a volume")));
  EXPECT_THAT(
      [] {
        make_convex_hull({0, 0, 0, 1, 0, 0, 0, 1, 0});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("at least 4 points")));
}

TEST(ProceduralShapes, MirroringKeepsTheWindingOutward) {
  TriangleMesh box = make_box(1, 2, 3);
  scale_mesh(box, -1, 1, 1);
  expect_closed_outward(box);
}

// ---- the plugins, through the registry ----------------------------------------------

class ObjectPlugins : public ::testing::Test {
 protected:
  ObjectPlugins() { plugins::register_objects(registry_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<TriangleMesh> create(const nlohmann::json& block) const {
    return registry_.create<ObjectSource>(block, "pipeline.json: object")->meshes();
  }
  // A unit cube from 0 to 1 as an OBJ file, with faces left out or flipped on request.
  std::string write_cube(const std::string& name, int faces = 6, bool inverted = false) const {
    std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n";
    const char* quads[6] = {"1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6"};
    const char* inverted_quads[6] = {"2 4 3 1", "7 8 6 5", "5 6 2 1",
                                     "4 8 7 3", "3 7 5 1", "6 8 4 2"};
    for (int f = 0; f < faces; ++f)
      text += std::string("f ") + (inverted ? inverted_quads[f] : quads[f]) + "\n";
    const std::string path = dir_ + "/" + name;
    testing::write_text(path, text);
    return path;
  }

  Registry registry_;
  std::string dir_ = testing::make_temp_dir("dexwrench-objects");
};

TEST_F(ObjectPlugins, BothPluginsAreListedWithTheirKeys) {
  const PluginInfo* mesh = registry_.find("object.mesh");
  const PluginInfo* procedural = registry_.find("object.procedural");
  ASSERT_NE(mesh, nullptr);
  ASSERT_NE(procedural, nullptr);
  EXPECT_EQ(mesh->kind, "object");
  std::set<std::string> keys;
  for (const ConfigKey& key : procedural->keys) keys.insert(key.name);
  EXPECT_EQ(keys, (std::set<std::string>{"count", "seed", "min_size", "max_size", "decomposition"}));
}

TEST_F(ObjectPlugins, ProceduralBuildsTheDefaultSetAndHonoursItsKeys) {
  EXPECT_EQ(create({{"type", "object.procedural"}}).size(), 49u);
  const auto objects = create({{"type", "object.procedural"},
                               {"count", 8},
                               {"seed", 4},
                               {"min_size", 0.05},
                               {"max_size", 0.06}});
  ASSERT_EQ(objects.size(), 8u);
  EXPECT_EQ(objects[7].name, "box_07");
  for (const TriangleMesh& mesh : objects) {
    EXPECT_GE(largest_side(mesh), 0.05 - 1e-12);
    EXPECT_LE(largest_side(mesh), 0.06 + 1e-12);
  }
  EXPECT_EQ(objects[3].vertices, make_procedural_objects(8, 4, 0.05, 0.06)[3].vertices);
}

TEST_F(ObjectPlugins, ProceduralRejectsBadKeys) {
  EXPECT_THAT(
      [&] {
        create({{"type", "object.procedural"}, {"count", 0}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("count")));
  EXPECT_THAT(
      [&] {
        create({{"type", "object.procedural"}, {"min_size", 0.2}, {"max_size", 0.1}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("pipeline.json: object.max_size")));
}

TEST_F(ObjectPlugins, MeshLoadsScalesAndCentresAFile) {
  const std::string path = write_cube("crate.obj");
  const auto plain = create({{"type", "object.mesh"}, {"path", path}});
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_EQ(plain[0].name, "crate");
  EXPECT_NEAR(signed_volume(plain[0]), 1.0, 1e-12);
  EXPECT_NEAR(plain[0].vertices[21], 1.0, 1e-12);  // vertex 8 stays at (1, 1, 1)

  const auto scaled =
      create({{"type", "object.mesh"}, {"path", path}, {"scale", 0.01}, {"center", true}});
  EXPECT_NEAR(signed_volume(scaled[0]), 1e-6, 1e-18);
  EXPECT_NEAR(scaled[0].vertices[21], 0.005, 1e-15);
  EXPECT_NEAR(scaled[0].vertices[0], -0.005, 1e-15);
}

TEST_F(ObjectPlugins, MeshOrientsAnInsideOutFileOutward) {
  const auto meshes =
      create({{"type", "object.mesh"}, {"path", write_cube("inside_out.obj", 6, true)}});
  EXPECT_NEAR(signed_volume(meshes[0]), 1.0, 1e-12);
}

TEST_F(ObjectPlugins, MeshErrorsNameTheFileOrTheKey) {
  const std::string missing = dir_ + "/missing.stl";
  EXPECT_THAT(
      [&] {
        create({{"type", "object.mesh"}, {"path", missing}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr(missing + ": no such file")));

  // An open box is closed by the default repair, refused without it.
  const std::string open = write_cube("open_box.obj", 5);
  EXPECT_NEAR(signed_volume(create({{"type", "object.mesh"}, {"path", open}, {"quiet", true}})[0]), 1.0, 1e-12);
  EXPECT_THAT(
      [&] {
        create({{"type", "object.mesh"}, {"path", open}, {"repair", false}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr(open + ": mesh is not watertight (4 open edges)")));

  const std::string good = write_cube("good.obj");
  EXPECT_THAT(
      [&] {
        create({{"type", "object.mesh"}, {"path", good}, {"scael", 2}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("scael")));
  EXPECT_THAT(
      [&] {
        create({{"type", "object.mesh"}, {"path", good}, {"scale", 0}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("object.scale")));
  EXPECT_THAT(
      [&] {
        create({{"type", "object.mesh"}});
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("path")));
}

}  // namespace
}  // namespace dexwrench::objects

namespace dexwrench::objects {
namespace {

class PartsObjects : public ::testing::Test {
 protected:
  PartsObjects() { plugins::register_objects(registry_); }
  TriangleMesh create(const nlohmann::json& parts) const {
    return registry_.create<ObjectSource>({{"type", "object.parts"}, {"name", "button"}, {"parts", parts}},
                                          "pipeline.json: object")->meshes()[0];
  }
  Registry registry_;
};

TEST_F(PartsObjects, PartsArePosedClosedPiecesAndFixedOnesAreLeftOutOfTheMovingPart) {
  const TriangleMesh mesh = create(nlohmann::json::parse(R"([
      {"shape": "cylinder", "radius": 0.01, "height": 0.012, "position": [0, 0, 0.006]},
      {"shape": "box", "size": [0.12, 0.12, 0.01], "position": [0, 0, -0.005], "fixed": true},
      {"shape": "capsule", "radius": 0.005, "height": 0.04, "position": [0.05, 0, 0.01], "rotation_deg": [0, 90, 0]}])"));
  EXPECT_EQ(mesh.name, "button");
  EXPECT_TRUE(is_watertight(mesh));
  ASSERT_EQ(mesh.pieces.size(), 3u);
  EXPECT_FALSE(mesh.pieces[0].fixed);
  EXPECT_TRUE(mesh.pieces[1].fixed);
  // The capsule turned about y lies along x: its extent is 0.04 + 2 * 0.005 in x.
  double lo = 1, hi = -1;
  for (std::size_t v = 0; v < mesh.pieces[2].vertices.size(); v += 3)
    lo = std::min(lo, mesh.pieces[2].vertices[v]), hi = std::max(hi, mesh.pieces[2].vertices[v]);
  EXPECT_NEAR(hi - lo, 0.05, 1e-3);
  const TriangleMesh moving = moving_part(mesh);
  EXPECT_EQ(moving.pieces.size(), 2u);
  EXPECT_TRUE(is_watertight(moving));
  EXPECT_NEAR(signed_volume(moving) + signed_volume(TriangleMesh{"", mesh.pieces[1].vertices, mesh.pieces[1].triangles, {}}),
              signed_volume(mesh), 1e-12);
  // Without fixed pieces the moving part is the whole mesh.
  const TriangleMesh free = create(nlohmann::json::parse(R"([{"shape": "sphere", "radius": 0.02}])"));
  EXPECT_EQ(moving_part(free).triangles, free.triangles);
}

TEST_F(PartsObjects, BadPartsNameTheirPath) {
  EXPECT_THAT([&] { create(nlohmann::json::array()); }, ::testing::ThrowsMessage<Error>(HasSubstr("parts")));
  EXPECT_THAT([&] { create(nlohmann::json::parse(R"([{"shape": "cone"}])")); },
              ::testing::ThrowsMessage<Error>(HasSubstr("object.parts[0].shape")));
  EXPECT_THAT([&] { create(nlohmann::json::parse(R"([{"shape": "box", "fixed": true}])")); },
              ::testing::ThrowsMessage<Error>(HasSubstr("every part is fixed")));
}

}  // namespace
}  // namespace dexwrench::objects
