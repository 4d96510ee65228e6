#include "fcl_penetration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/geometry.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "procedural_objects.h"
#include "test_meshes.h"

namespace dexwrench::plugins {
void register_geometry_fcl(Registry& registry);
void register_geometry_embree(Registry& registry);
}  // namespace dexwrench::plugins

namespace dexwrench::geometry {
namespace {

using ::testing::HasSubstr;
using objects::make_box;
using objects::make_torus;
using testing::Depths;
using testing::depths;

TEST(FclPenetration, SpheresAtKnownDepthsInABox) {
  // A 0.2 m cube; spheres of radius 1 cm near the middle of its +z face (z = 0.1).
  const auto object = FclPenetrationMeter().build(make_box(0.2, 0.2, 0.2));
  testing::expect_known_depths_in_cube(*object);
  // None touching: 0.
  EXPECT_EQ(depths(*object, {0.3, 0, 0}, {0.05}).max, 0.0);
}

TEST(FclPenetration, InsideTheHoleOfATorusIsOutside) {
  const auto object = FclPenetrationMeter().build(make_torus(0.04, 0.01, 32, 16));
  // In the hole, 3 cm from the tube: a 1 cm sphere is clear, a 3.5 cm one is not.
  EXPECT_EQ(depths(*object, {0, 0, 0}, {0.01}).max, 0.0);
  EXPECT_GT(depths(*object, {0, 0, 0}, {0.035}).max, 0.004);
  // On the tube's core circle: inside by the tube radius (less the faceting, 2.4%).
  const double depth = depths(*object, {0.04, 0, 0}, {0.002}).max;
  EXPECT_GT(depth, 0.002 + 0.0097);
  EXPECT_LT(depth, 0.002 + 0.01);
}

TEST(FclPenetration, AgreesWithEmbreeSignedDistanceOnRandomSpheres) {
  Registry registry;
  plugins::register_geometry_embree(registry);
  const auto builder =
      registry.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.embree"}}, "test");
  TriangleMesh box = make_box(0.1, 0.06, 0.04);
  objects::subdivide_mesh(box, 1);
  std::vector<double> hull_points;
  Rng rng(3);
  for (int i = 0; i < 30; ++i) hull_points.push_back(0.06 * (rng.uniform() - 0.5));
  const std::vector<TriangleMesh> meshes = {box, make_torus(0.04, 0.012, 24, 10),
                                            objects::make_convex_hull(hull_points)};
  for (const TriangleMesh& mesh : meshes) {
    const auto fcl = FclPenetrationMeter().build(mesh);
    const auto embree = builder->build(mesh);
    // Spheres all over and around the object, radii 2 to 20 mm.
    const int S = 300;
    const testing::Spheres s = testing::random_spheres(rng, S);
    std::vector<double> distance(S);
    embree->signed_distance(s.centres.data(), S, distance.data(), nullptr);
    const Depths d = depths(*fcl, s.centres, s.radii);
    double expected_max = 0;
    int penetrating = 0;
    for (int i = 0; i < S; ++i) {
      const double expected = std::max(0.0, s.radii[i] - distance[i]);
      EXPECT_NEAR(d.each[i], expected, 1e-10) << i;
      expected_max = std::max(expected_max, expected);
      penetrating += expected > 0;
    }
    EXPECT_NEAR(d.max, expected_max, 1e-10);
    EXPECT_GT(penetrating, 20);
  }
}

TEST(FclPenetration, WindingNumberIsOneInsideZeroOutside) {
  const TriangleMesh torus = make_torus(0.04, 0.01, 24, 10);
  const double inside[3] = {0, 0.04, 0}, hole[3] = {0, 0, 0}, far[3] = {1, 2, 3};
  EXPECT_NEAR(winding_number(torus, inside), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(torus, hole), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(torus, far), 0.0, 1e-9);
}

TEST(FclPenetration, RejectsEmptyAndOpenMeshesAndBadRadii) {
  const FclPenetrationMeter meter;
  EXPECT_THAT([&] { meter.build(testing::empty_mesh()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("penetration.fcl: mesh 'nothing': no triangles")));
  EXPECT_THAT([&] { meter.build(testing::open_box()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("mesh 'open_box': not watertight")));
  const auto object = meter.build(make_box(0.1, 0.1, 0.1));
  EXPECT_THAT([&] { depths(*object, {0, 0, 0, 1, 1, 1}, {0.01, -0.01}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("sphere 1: radius must be >= 0")));
}

TEST(PenetrationPlugins, FclConstructsFromTheRegistryAndRefusesKeys) {
  Registry registry;
  plugins::register_geometry_fcl(registry);
  const auto meter =
      registry.create<PenetrationMeter>(nlohmann::json{{"type", "penetration.fcl"}}, "p.json: metrics");
  ASSERT_NE(meter, nullptr);
  EXPECT_NEAR(depths(*meter->build(make_box(0.1, 0.1, 0.1)), {0, 0, 0}, {0.01}).max, 0.06, 1e-12);
  EXPECT_THAT(
      [&] {
        registry.create<PenetrationMeter>(nlohmann::json{{"type", "penetration.fcl"}, {"tolerance", 1}},
                                          "p.json: metrics");
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("tolerance")));
}

// Run with --gtest_also_run_disabled_tests.
TEST(FclPenetration, DISABLED_Timing) {
  for (const TriangleMesh& mesh : {objects::make_sphere(0.05, 3), make_torus(0.04, 0.012, 32, 16)}) {
    const auto object = FclPenetrationMeter().build(mesh);
    Rng rng(5);
    const int S = 5000;
    std::vector<double> centres(3 * S), radii(S, 0.01);
    for (double& c : centres) c = 0.12 * (rng.uniform() - 0.5);
    const auto start = std::chrono::steady_clock::now();
    object->max_depth(centres.data(), radii.data(), S, nullptr);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto wstart = std::chrono::steady_clock::now();
    double total = 0;
    for (int i = 0; i < S; ++i) total += winding_number(mesh, &centres[3 * i]);
    const double wseconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wstart).count();
    std::printf("%lld triangles: %.2f us per sphere (winding number alone %.2f us; %g)\n",
                static_cast<long long>(mesh.triangle_count()), 1e6 * seconds / S, 1e6 * wseconds / S,
                total);
  }
}

}  // namespace
}  // namespace dexwrench::geometry
