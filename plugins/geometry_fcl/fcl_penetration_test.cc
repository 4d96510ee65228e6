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

namespace dexwrench::plugins {
void register_geometry_fcl(Registry& registry);
void register_geometry_embree(Registry& registry);
}  // namespace dexwrench::plugins

namespace dexwrench::geometry {
namespace {

using ::testing::HasSubstr;
using objects::make_box;
using objects::make_torus;

// Depth of each sphere (centres [S][3], radii [S]) and the pose maximum.
struct Depths {
  double max;
  std::vector<double> each;
};
Depths depths(const ObjectPenetration& object, const std::vector<double>& centres,
              const std::vector<double>& radii) {
  Depths out{0, std::vector<double>(radii.size())};
  out.max = object.max_depth(centres.data(), radii.data(), static_cast<std::int64_t>(radii.size()),
                             out.each.data());
  return out;
}

TEST(FclPenetration, SpheresAtKnownDepthsInABox) {
  // A 0.2 m cube; spheres of radius 1 cm near the middle of its +z face (z = 0.1).
  const auto object = FclPenetrationMeter().build(make_box(0.2, 0.2, 0.2));
  const double r = 0.01;
  const std::vector<double> centres = {
      0.01, 0.02, 0.1 + 0.02,   // clear of the face by 1 cm: 0
      0.01, 0.02, 0.1 + 0.004,  // centre outside, 4 mm above: r - 4 mm
      0.01, 0.02, 0.1,          // centre on the face: r
      0.01, 0.02, 0.1 - 0.003,  // centre 3 mm inside: r + 3 mm (not r - 3 mm)
      0.01, 0.02, 0.1 - 0.03,   // wholly inside, 3 cm deep (FCL alone sees no contact): r + 3 cm
      0.0,  0.0,  0.0,          // at the centre of the cube: r + 10 cm
  };
  const std::vector<double> radii(6, r);
  const Depths d = depths(*object, centres, radii);
  EXPECT_EQ(d.each[0], 0.0);
  EXPECT_NEAR(d.each[1], r - 0.004, 1e-12);
  EXPECT_NEAR(d.each[2], r, 1e-12);
  EXPECT_NEAR(d.each[3], r + 0.003, 1e-12);
  EXPECT_NEAR(d.each[4], r + 0.03, 1e-12);
  EXPECT_NEAR(d.each[5], r + 0.1, 1e-12);
  EXPECT_NEAR(d.max, r + 0.1, 1e-12);

  // Near a corner from outside: the distance is to the corner point.
  const std::vector<double> corner = {0.1 + 0.003, 0.1 + 0.004, 0.1};
  EXPECT_NEAR(depths(*object, corner, {r}).max, r - 0.005, 1e-12);
  // No spheres, or none touching: 0.
  EXPECT_EQ(object->max_depth(nullptr, nullptr, 0, nullptr), 0.0);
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
    std::vector<double> centres(3 * S), radii(S), distance(S);
    for (int i = 0; i < S; ++i) {
      for (int k = 0; k < 3; ++k) centres[3 * i + k] = 0.12 * (rng.uniform() - 0.5);
      radii[i] = 0.002 + 0.018 * rng.uniform();
    }
    embree->signed_distance(centres.data(), S, distance.data(), nullptr);
    const Depths d = depths(*fcl, centres, radii);
    double expected_max = 0;
    int penetrating = 0;
    for (int i = 0; i < S; ++i) {
      const double expected = std::max(0.0, radii[i] - distance[i]);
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
  TriangleMesh empty;
  empty.name = "nothing";
  EXPECT_THAT([&] { meter.build(empty); },
              ::testing::ThrowsMessage<Error>(HasSubstr("penetration.fcl: mesh 'nothing': no triangles")));
  TriangleMesh open = make_box(0.1, 0.1, 0.1);
  open.name = "open_box";
  open.triangles.resize(open.triangles.size() - 3);
  EXPECT_THAT([&] { meter.build(open); },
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
