// Procedural objects: closed, outward-wound triangle meshes of simple shapes, and a
// seeded, varied set of them that stands in for the 49 YCB objects of the paper's
// experiments (Table I) where the real meshes are not at hand.
//
// Every maker returns a watertight mesh centred at the origin (the shape's own
// centre), wound counter-clockwise seen from outside; sizes are in metres.
//
//   TriangleMesh mug_handle = make_torus(0.03, 0.008, 32, 12);
//   scale_mesh(mug_handle, 1.0, 0.7, 1.0);   // a D-shaped ring
//   auto set = make_procedural_objects(49, /*seed=*/0, 0.03, 0.15);
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dexwrench/mesh.h"

namespace dexwrench::objects {

// The shape families of the procedural set, in the order they are cycled.
inline constexpr const char* kShapeFamilies[] = {"box",          "cylinder", "sphere",  "capsule",
                                                 "superquadric", "torus",    "polytope"};
inline constexpr int kShapeFamilyCount = 7;

// `count` objects (family = index mod 7, named "<family>_<index>" such as "box_07"),
// each with its largest bounding-box dimension uniform in [min_size, max_size], random
// aspect ratios, centred at its volume centroid. Object i depends only on (seed, i),
// so a longer set starts with the shorter one. Throws Error on bad arguments.
std::vector<TriangleMesh> make_procedural_objects(int count, std::uint64_t seed, double min_size,
                                                  double max_size);
// Object `index` of that set alone (the same mesh and name).
TriangleMesh make_procedural_object(int index, int count, std::uint64_t seed, double min_size, double max_size);

// ---- shape makers ----------------------------------------------------------------

// A box with full side lengths sx, sy, sz (12 triangles; see subdivide_mesh).
TriangleMesh make_box(double sx, double sy, double sz);

// A cylinder along z: radius r, full height h, `segments` around; caps and sides get
// extra rings so that triangles are roughly as long as they are wide.
TriangleMesh make_cylinder(double r, double h, int segments);

// An icosphere: 20 * 4^subdivisions triangles.
TriangleMesh make_sphere(double r, int subdivisions);

// A capsule along z: a cylinder of radius r and length `cylinder_length` between two
// hemispheres (total length cylinder_length + 2r).
TriangleMesh make_capsule(double r, double cylinder_length, int segments);

// A superquadric with semi-axes (ax, ay, az) and exponents e1 (north-south) and e2
// (around z): exponents < 1 give rounded boxes, 1 an ellipsoid, 2 a diamond
// (octahedron-like), > 2 pinched stars. `segments` around, segments / 2 from pole to pole.
TriangleMesh make_superquadric(double ax, double ay, double az, double e1, double e2, int segments);

// A torus around z: ring radius `major_radius`, tube radius `minor_radius` (< major).
TriangleMesh make_torus(double major_radius, double minor_radius, int major_segments,
                        int minor_segments);

// A surface of revolution around z. `profile` runs from the bottom pole to the top
// pole as (radius, z) pairs; the first and last radius must be 0 and the others > 0.
TriangleMesh make_revolution(const std::vector<std::array<double, 2>>& profile, int segments);

// The convex hull of points [N][3] (incremental; no external library). Points inside
// or within a tiny tolerance of the hull are dropped. Throws Error if the points do
// not span a volume. Unlike the other makers, keeps the points' own frame.
TriangleMesh make_convex_hull(const std::vector<double>& points);

// ---- mesh utilities used by the makers -------------------------------------------

// Splits every triangle into 4 (edge midpoints shared), `levels` times; the shape is
// unchanged and stays watertight.
void subdivide_mesh(TriangleMesh& mesh, int levels);

// Multiplies coordinates per axis (factors > 0 keep the winding outward).
void scale_mesh(TriangleMesh& mesh, double sx, double sy, double sz);
void translate_mesh(TriangleMesh& mesh, double dx, double dy, double dz);

// Centre of mass of the enclosed solid at uniform density (closed meshes).
std::array<double, 3> volume_centroid(const TriangleMesh& mesh);

// Side lengths of the axis-aligned bounding box.
std::array<double, 3> bounding_box_size(const TriangleMesh& mesh);

}  // namespace dexwrench::objects
