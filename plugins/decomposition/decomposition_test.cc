#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dexwrench/decomposition.h"
#include "dexwrench/error.h"
#include "dexwrench/geometry.h"
#include "dexwrench/registry.h"
#include "plane_split.h"
#include "test_shapes.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_decomposition(Registry& registry);
void register_geometry_bvh(Registry& registry);
}  // namespace dexwrench::plugins

namespace dexwrench::decomposition {
namespace {

using namespace dexwrench::objects;

class Decomposition : public ::testing::Test {
 protected:
  Decomposition() {
    plugins::register_geometry_bvh(registry_);
    plugins::register_decomposition(registry_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::unique_ptr<ConvexDecomposer> make(nlohmann::json block = nlohmann::json::object()) const {
    block["type"] = "decomposition.planes";
    if (!block.contains("cache")) block["cache"] = "";
    return registry_.create<ConvexDecomposer>(block, "test: decomposition");
  }
  // The exact concavity of pieces against the mesh, finer than the plugin's own figure.
  double exact_concavity(const TriangleMesh& mesh, const std::vector<ConvexPiece>& pieces) const {
    const auto builder = registry_.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}}, "test");
    return measure_concavity(pieces, *builder->build(mesh), 3e-3 * bounding_diagonal(mesh));
  }
  Registry registry_;
  std::string dir_ = testing::make_temp_dir("dexwrench-decomposition");
};

// Every piece is a closed convex solid whose vertices lie in the mesh's solid.
void expect_valid_pieces(const TriangleMesh& mesh, const std::vector<ConvexPiece>& pieces,
                         const ObjectGeometry& geometry) {
  for (const ConvexPiece& p : pieces) {
    TriangleMesh hull;
    hull.vertices = p.vertices;
    hull.triangles = p.triangles;
    EXPECT_TRUE(is_watertight(hull));
    EXPECT_GT(signed_volume(hull), 0);
    std::vector<SurfacePoint> hits(hull.vertex_count());
    geometry.query(hull.vertices.data(), hull.vertex_count(), hits.data(), false);
    for (const SurfacePoint& h : hits) EXPECT_LE(h.distance, 1e-6 * bounding_diagonal(mesh));
  }
}

TEST_F(Decomposition, AConvexMeshIsOnePiece) {
  for (const TriangleMesh& mesh : {make_box(0.1, 0.06, 0.04), testing::make_thin_plate(), make_sphere(0.05, 3)}) {
    const DecompositionResult r = make()->decompose(mesh);
    EXPECT_EQ(r.pieces.size(), 1u) << mesh.name;
    EXPECT_LE(r.concavity, 0.02 * r.diagonal) << mesh.name;
  }
}

TEST_F(Decomposition, NonConvexShapesMeetTheTargets) {
  // Targets of issue 14: concavity <= 2 % of the diagonal with <= 32 pieces for 10-15 cm objects.
  const auto bvh = registry_.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}}, "test");
  for (const TriangleMesh& mesh : {testing::make_l_shape(), testing::make_test_torus(), testing::make_handle()}) {
    const DecompositionResult r = make()->decompose(mesh);
    SCOPED_TRACE(mesh.name);
    EXPECT_GE(r.pieces.size(), 2u);
    EXPECT_LE(r.pieces.size(), 32u);
    const double exact = exact_concavity(mesh, r.pieces);
    EXPECT_LE(exact, 0.02 * bounding_diagonal(mesh));
    // The plugin's own figure is the same measurement, coarser.
    EXPECT_NEAR(r.concavity, exact, 0.005 * bounding_diagonal(mesh));
    expect_valid_pieces(mesh, r.pieces, *bvh->build(mesh));
  }
}

TEST_F(Decomposition, TheMugsCavityAndHandleHoleStayOpen) {
  const TriangleMesh mug = testing::make_mug();
  const DecompositionResult r = make()->decompose(mug);
  EXPECT_LE(r.pieces.size(), 32u);
  EXPECT_LE(exact_concavity(mug, r.pieces), 0.02 * bounding_diagonal(mug));
  expect_valid_pieces(mug, r.pieces, *registry_.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}}, "t")->build(mug));
  // Points in the cavity (on the axis, half way up) and in the handle's hole are in no piece.
  for (const std::array<double, 3> p : {std::array<double, 3>{0, 0, 0.05}, {0.0715, 0, 0.05}}) {
    for (const ConvexPiece& piece : r.pieces) {
      bool inside = true;
      for (std::size_t t = 0; t < piece.triangles.size(); t += 3) {
        const double* a = &piece.vertices[3 * piece.triangles[t]];
        const double* b = &piece.vertices[3 * piece.triangles[t + 1]];
        const double* c = &piece.vertices[3 * piece.triangles[t + 2]];
        const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        inside = inside && n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2]) <= 0;
      }
      EXPECT_FALSE(inside) << "point " << p[0] << " " << p[1] << " " << p[2];
    }
  }
}

TEST_F(Decomposition, ResultsAreCachedByContent) {
  const std::string cache = dir_ + "/cache";
  const auto decomposer = make({{"cache", cache}});
  const TriangleMesh l = testing::make_l_shape();
  const DecompositionResult first = decomposer->decompose(l);
  EXPECT_FALSE(first.from_cache);
  const DecompositionResult second = decomposer->decompose(l);
  EXPECT_TRUE(second.from_cache);
  ASSERT_EQ(second.pieces.size(), first.pieces.size());
  for (std::size_t i = 0; i < first.pieces.size(); ++i) EXPECT_EQ(second.pieces[i].vertices, first.pieces[i].vertices);
  EXPECT_EQ(second.concavity, first.concavity);
  // Another mesh, or other keys, are other entries.
  TriangleMesh moved = l;
  moved.vertices[0] += 1e-4;
  EXPECT_FALSE(decomposer->decompose(moved).from_cache);
  EXPECT_FALSE(make({{"cache", cache}, {"max_pieces", 5}})->decompose(l).from_cache);
  EXPECT_FALSE(make({{"cache", cache}, {"search", 4}})->decompose(l).from_cache);
  // A damaged entry is computed again, not trusted.
  for (const auto& entry : std::filesystem::directory_iterator(cache)) testing::write_text(entry.path().string(), "{");
  EXPECT_FALSE(decomposer->decompose(l).from_cache);
  // Entries written before the clustering (no "clusters" field) stay valid within the target;
  // over it, the clustering may now do better, so they are computed again.
  const std::string fresh = dir_ + "/fresh";
  const auto cached = make({{"cache", fresh}});
  EXPECT_FALSE(cached->decompose(l).from_cache);
  const auto rewrite = [&](double concavity) {
    for (const auto& entry : std::filesystem::directory_iterator(fresh)) {
      std::ifstream in(entry.path());
      nlohmann::json j = nlohmann::json::parse(in);
      in.close();
      j.erase("clusters");
      j["concavity"] = concavity * j["diagonal"].get<double>();
      testing::write_text(entry.path().string(), j.dump());
    }
  };
  rewrite(0.01);
  EXPECT_TRUE(cached->decompose(l).from_cache);
  rewrite(0.03);
  EXPECT_FALSE(cached->decompose(l).from_cache);
}

TEST_F(Decomposition, MaxPiecesIsHonoured) {
  const DecompositionResult r = make({{"max_pieces", 3}})->decompose(testing::make_test_torus());
  EXPECT_LE(r.pieces.size(), 3u);
  EXPECT_GT(r.concavity, 0.02 * r.diagonal);  // too few pieces for the torus: the figure says so
  // Four rings far apart, two pieces allowed: pieces that are no neighbours merge too.
  TriangleMesh rings = make_torus(0.02, 0.005, 24, 8);
  for (int k = 1; k < 4; ++k) {
    TriangleMesh ring = make_torus(0.02, 0.005, 24, 8);
    translate_mesh(ring, 0.1 * k, 0, 0);
    rings = testing::join(rings, ring);
  }
  EXPECT_LE(make({{"max_pieces", 2}})->decompose(rings).pieces.size(), 2u);
}

// A coarse bowl and coarse keys: seconds, where the figures' bowl takes minutes.
TriangleMesh coarse_bowl() { return testing::make_bowl(0.065, 0.004, 24, 6); }
const nlohmann::json kCoarseShellKeys = {
    {"concavity", 0.03}, {"max_pieces", 64}, {"resolution", 24}, {"surface_samples", 2000}, {"cuts_per_axis", 4}};

TEST_F(Decomposition, TheSearchLeavesFewerPiecesOnAShell) {
  // A coarse bowl, a coarse target: greedy cuts halve pieces just above the target; the
  // search finds cuts that leave fewer pieces, all within the target.
  const TriangleMesh bowl = coarse_bowl();
  const nlohmann::json keys = kCoarseShellKeys;
  nlohmann::json searching = keys;
  searching["search"] = 6;
  const DecompositionResult greedy = make(keys)->decompose(bowl), searched = make(searching)->decompose(bowl);
  EXPECT_LE(exact_concavity(bowl, greedy.pieces), 0.032 * bounding_diagonal(bowl));
  EXPECT_LE(exact_concavity(bowl, searched.pieces), 0.032 * bounding_diagonal(bowl));
  EXPECT_LT(searched.pieces.size(), greedy.pieces.size());  // 21 against 27 when written
}

// Whether the convex piece holds the point (within `tolerance` of each face's plane).
bool piece_holds(const ConvexPiece& piece, const double* p, double tolerance) {
  for (std::size_t t = 0; t < piece.triangles.size(); t += 3) {
    const double* a = &piece.vertices[3 * piece.triangles[t]];
    const double* b = &piece.vertices[3 * piece.triangles[t + 1]];
    const double* c = &piece.vertices[3 * piece.triangles[t + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length == 0) continue;
    if ((n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2])) / length > tolerance) return false;
  }
  return true;
}

TEST_F(Decomposition, TheClusteringMeetsTheTargetWhereTheCutsCannot) {
  // The coarse bowl of the test above: the cuts need 27 pieces within the target;
  // with max_pieces 24 they miss it (3.3 %), and clustering the triangles into near-equal caps meets it.
  const TriangleMesh bowl = coarse_bowl();
  const nlohmann::json keys = kCoarseShellKeys;
  nlohmann::json few = keys;
  few["max_pieces"] = 24;
  const DecompositionResult cuts = make(keys)->decompose(bowl), clustered = make(few)->decompose(bowl);
  EXPECT_GT(cuts.pieces.size(), 24u);
  EXPECT_LE(clustered.pieces.size(), 24u);  // 23 when written
  EXPECT_LE(exact_concavity(bowl, clustered.pieces), 0.032 * bounding_diagonal(bowl));
  const auto builder = registry_.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}}, "test");
  expect_valid_pieces(bowl, clustered.pieces, *builder->build(bowl));
  // The pieces cover the surface: each triangle lies in one piece.
  int uncovered = 0;
  for (std::int64_t t = 0; t < bowl.triangle_count(); ++t) {
    bool held = false;
    for (const ConvexPiece& p : clustered.pieces) {
      bool all = true;
      for (int k = 0; k < 3; ++k) all = all && piece_holds(p, &bowl.vertices[3 * bowl.triangles[3 * t + k]], 1e-9);
      held = held || all;
    }
    uncovered += held ? 0 : 1;
  }
  EXPECT_EQ(uncovered, 0);
  std::printf("cuts: %zu pieces within the target; clustered: %zu pieces, %.2f %% of the diagonal\n",
              cuts.pieces.size(), clustered.pieces.size(), 100 * clustered.concavity / clustered.diagonal);
}

TEST_F(Decomposition, BadKeysNameThemselves) {
  EXPECT_THAT([&] { make({{"concavity", 0}}); }, ::testing::ThrowsMessage<Error>(::testing::HasSubstr("concavity")));
  EXPECT_THAT([&] { make({{"max_piece", 3}}); }, ::testing::ThrowsMessage<Error>(::testing::HasSubstr("max_piece")));
}

// The figures of docs/benchmarks.md (not a timed test: run it by name, see the docs).
TEST_F(Decomposition, DISABLED_Figures) {
  std::printf("| object | triangles | diagonal (cm) | pieces | concavity (mm) | %% of diagonal | wall s | CPU s |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  // DEXWRENCH_FIGURE_SHAPES="bowl,mug": only these; DEXWRENCH_FIGURE_KEYS='{"search": 6}': other keys.
  const char* only = std::getenv("DEXWRENCH_FIGURE_SHAPES");
  const char* keys = std::getenv("DEXWRENCH_FIGURE_KEYS");
  const nlohmann::json block = keys ? nlohmann::json::parse(keys) : nlohmann::json::object();
  for (const TriangleMesh& mesh : testing::non_convex_shapes()) {
    if (only && ("," + std::string(only) + ",").find("," + mesh.name + ",") == std::string::npos) continue;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();  // the process's CPU time, all threads
    const DecompositionResult r = make(block)->decompose(mesh);
    const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double exact = exact_concavity(mesh, r.pieces);
    std::printf("| %s | %lld | %.1f | %zu | %.2f | %.2f | %.2f | %.2f |\n", mesh.name.c_str(),
                static_cast<long long>(mesh.triangle_count()), 100 * bounding_diagonal(mesh), r.pieces.size(),
                1e3 * exact, 100 * exact / bounding_diagonal(mesh), seconds, cpu);
  }
}

}  // namespace
}  // namespace dexwrench::decomposition

namespace dexwrench::decomposition {
namespace {

using namespace dexwrench::objects;

// Writes the figure shapes as OBJ files into $DEXWRENCH_SHAPES_OUT, for the physics benchmark
// (tools/bench/decomposition_physics.py). Not a test: run by name.
TEST(DecompositionShapes, DISABLED_Write) {
  const char* out = std::getenv("DEXWRENCH_SHAPES_OUT");
  ASSERT_NE(out, nullptr) << "set DEXWRENCH_SHAPES_OUT to a folder";
  std::vector<TriangleMesh> shapes = testing::non_convex_shapes();
  // Convex objects of similar size, for the success comparison.
  for (auto [name, mesh] : {std::pair{"box", make_box(0.08, 0.07, 0.1)}, std::pair{"cylinder", make_cylinder(0.04, 0.1, 48)},
                            std::pair{"sphere", make_sphere(0.05, 3)}, std::pair{"flat_box", make_box(0.12, 0.08, 0.03)}}) {
    mesh.name = name;
    shapes.push_back(mesh);
  }
  for (const TriangleMesh& mesh : shapes) {
    testing::write_text(std::string(out) + "/" + mesh.name + ".obj", testing::obj_text(mesh));
  }
}

}  // namespace
}  // namespace dexwrench::decomposition
